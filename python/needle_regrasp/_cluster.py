"""Batches of independent jobs run in-process, on a Dask LocalCluster, or on an existing Dask
cluster; results come back in job order, each batch's once. A worker that dies loses only the
batches it was running: Dask runs them again elsewhere, and a batch's result is taken once."""

import contextlib
import signal
import sys

# A scheduler that does not answer within this is taken as not there (Dask waits 30 s).
SCHEDULER_TIMEOUT_S = 5


def bad_input(message):
    """Exit 2 with the message, as the tools do for bad input."""
    print("error: " + message, file=sys.stderr)
    raise SystemExit(2)


def stop_on_hangup_and_term():
    """SIGTERM and SIGHUP stop the run as Ctrl-C does (KeyboardInterrupt), so that what it was
    writing is removed on the way out; a second one ends it at once."""
    def stop(sig, frame):
        signal.signal(sig, signal.SIG_DFL)
        raise KeyboardInterrupt("stopped by signal %d" % sig)
    for sig in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, stop)


def add_cluster_args(parser):
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=0,
                       help="run on a Dask LocalCluster of N worker processes (0: in this one)")
    where.add_argument("--scheduler", default="",
                       help="run on an existing Dask cluster, tcp://HOST:PORT")


@contextlib.contextmanager
def client_for(args):
    """A dask.distributed Client for --workers / --scheduler, or None to run in-process."""
    if args.workers < 0:
        bad_input("--workers must not be negative")
    if not args.workers and not args.scheduler:
        yield None
        return
    from distributed import Client, LocalCluster
    if args.scheduler:
        try:
            client = Client(args.scheduler, timeout=SCHEDULER_TIMEOUT_S)
        except (OSError, TimeoutError, ValueError) as e:
            bad_input("--scheduler: no Dask scheduler answers at %s within %d s (%s)"
                      % (args.scheduler, SCHEDULER_TIMEOUT_S, e))
        with client:
            yield client
        return
    # One thread per worker: a worker's jobs hold one core; the processes hold the GIL apart.
    with LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        yield client


def batches(count, size):
    return [list(range(i, min(count, i + size))) for i in range(0, count, size)]


def map_batches(client, fn, settings, batch_list, consume=None, progress=True):
    """fn(settings, batch) for each batch; the results in batch order, as a list, or handed to
    consume(result) in that order and not kept (large results, such as demonstrations)."""
    total = len(batch_list)
    out = [] if consume is None else None
    take = out.append if consume is None else consume
    if client is None:
        for k, b in enumerate(batch_list):
            take(fn(settings, b))
            _progress(k + 1, total, progress)
        return out
    from distributed import as_completed
    # pure=False: every batch is its own task even when two carry equal arguments. No retries:
    # a task whose worker died is run again by the scheduler; one that raised would raise again.
    futures = [client.submit(fn, settings, b, pure=False) for b in batch_list]
    index = {f.key: k for k, f in enumerate(futures)}
    waiting, next_k, done = {}, 0, 0
    for future in as_completed(futures):
        waiting[index[future.key]] = future.result()
        future.release()  # the worker may drop it: the result is here now
        done += 1
        while next_k in waiting:
            take(waiting.pop(next_k))
            next_k += 1
        _progress(done, total, progress)
    return out


def _progress(done, total, show):
    if not show or not sys.stderr.isatty():
        return
    width = 40
    filled = width * done // max(1, total)
    sys.stderr.write("\r[%s%s] %d/%d batches" % ("#" * filled, " " * (width - filled), done, total))
    if done == total:
        sys.stderr.write("\n")
    sys.stderr.flush()
