"""python3 -m needle_regrasp.sweep: regrasp-bench's trials on a Dask cluster.

It takes regrasp-bench's trial flags (the regrasp cases, --stitch or --suture) and writes the
same --out results JSON, --ompl-log and --plot, and prints the same table or summary. Each Dask task runs a batch of trials; trial i's problem and
seed depend on i alone, so any split gives the same results, merged in trial order."""

import argparse
import sys
import time

import needle_regrasp as nr
from . import _cluster

_sweeps = {}


def _settings(args):
    mode = "stitch" if args.stitch else "suture" if args.suture else "regrasp"
    return dict(mode=mode, handoffs=args.handoffs, trials=args.trials, seed=args.seed,
                time_limit=args.time_limit, config=args.config, execute=args.execute,
                planner_threads=args.planner_threads, throws=args.throws)


def _sweep(settings, out="", ompl_log="", plot=""):
    return nr._core._Sweep(threads=1, out=out, ompl_log=ompl_log, plot=plot, **settings)


def run_batch(settings, which):
    """Trials `which` of the sweep `settings`, as plain dicts (on a worker: its own scene)."""
    key = tuple(sorted(settings.items()))
    sweep = _sweeps.get(key)
    if sweep is None:
        sweep = _sweeps[key] = _sweep(settings)
    return sweep.run(which)


def parser():
    p = argparse.ArgumentParser(prog="python3 -m needle_regrasp.sweep", description=__doc__,
                                allow_abbrev=False)
    p.add_argument("--handoffs", default="1,2,3", help="which cases, comma-separated")
    p.add_argument("--trials", type=int, default=100, help="(start, goal) pairs per case")
    p.add_argument("--seed", type=int, default=1, help="seed of the problem generator")
    p.add_argument("--time-limit", type=float, default=60.0, help="seconds per solve")
    p.add_argument("--config", default="default", choices=["paper", "default", "both"])
    p.add_argument("--execute", action="store_true", help="also execute and verify every plan")
    p.add_argument("--planner-threads", type=int, default=1, help="threads on one solve")
    p.add_argument("--out", default="", help="results JSON (regrasp-bench --out)")
    p.add_argument("--ompl-log", default="", help="OMPL benchmark log")
    p.add_argument("--plot", default="", help="SVG figure of the planning-time distributions")
    p.add_argument("--batch", type=int, default=0,
                   help="trials per Dask task (0: about a second of work each: 100 plans, 5 "
                        "sutures, 1 execution)")
    p.add_argument("--stitch", action="store_true",
                   help="random stitches on the tissue pad (regrasp-bench --stitch)")
    p.add_argument("--suture", action="store_true",
                   help="random running sutures on the tissue pad (regrasp-bench --suture)")
    p.add_argument("--throws", type=int, default=4, help="throws per suture, with --suture")
    _cluster.add_cluster_args(p)
    return p


def refuse(p, args, argv):
    """What regrasp-bench refuses, refused the same way, before any work."""
    given = {a.split("=")[0] for a in argv if a.startswith("--")}
    if args.stitch and args.suture:
        p.error("--stitch: does not apply with --suture")
    if "--throws" in given and not args.suture:
        p.error("--throws: applies only with --suture")
    if args.stitch or args.suture:
        mode = "--stitch" if args.stitch else "--suture"
        for flag, bad in (("--ompl-log", args.ompl_log), ("--plot", args.plot),
                          ("--config both", args.config == "both"),
                          ("--handoffs", "--handoffs" in given)):
            if bad:
                p.error("%s: does not apply with %s" % (flag, mode))
    if not 1 <= args.trials <= 1000000:
        p.error("--trials: must be in [1, 1000000]")
    if not 1 <= args.planner_threads <= 64:
        p.error("--planner-threads: must be in [1, 64]")
    if not 0 <= args.seed < 2 ** 32:
        p.error("--seed: must be in [0, 4294967295]")
    if not 1 <= args.throws <= 8:
        p.error("--throws: must be in [1, 8]")
    if args.batch < 0:
        p.error("--batch: must not be negative")


def main(argv=None):
    p = parser()
    args = p.parse_args(argv)
    refuse(p, args, argv if argv is not None else sys.argv[1:])
    settings = _settings(args)
    try:
        # Made here first: every flag is refused before any work, as regrasp-bench does.
        finisher = _sweep(settings, args.out, args.ompl_log, args.plot)
    except nr.InputError as e:
        print("error: %s" % e, file=sys.stderr)
        return 2
    # A plan is milliseconds, an execution seconds: batches of about a second of work.
    size = args.batch or (1 if args.execute else 5 if args.suture else 100)
    # By the module's name, not __main__'s: a Dask worker imports it so.
    from needle_regrasp import sweep as this
    with _cluster.client_for(args) as client:
        # As regrasp-bench: the start time, this machine and the cost model, then the trials.
        finisher.begin()
        t0 = time.monotonic()
        parts = _cluster.map_batches(client, this.run_batch, settings,
                                     _cluster.batches(finisher.job_count(), size))
        elapsed = time.monotonic() - t0
    results = [r for part in parts for r in part]
    sys.stdout.write(finisher.finish(results, elapsed))
    return 0


if __name__ == "__main__":
    sys.exit(main())
