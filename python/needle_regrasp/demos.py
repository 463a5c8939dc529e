"""python3 -m needle_regrasp.demos: verified demonstrations in robomimic's HDF5 layout.

Demo attempt i plans and executes problem i (regrasp-bench's trial i of the case, from --seed)
in MuJoCo; only verified executions are written, in attempt order, each with its problem, seed
and report. The file is written whole (a temporary file, then renamed), and it is the same for a
seed whatever the number of workers (but for the measured times inside each report)."""

import argparse
import json
import os
import stat
import sys

import numpy as np

import needle_regrasp as nr
from . import _cluster
from ._cluster import bad_input

CASES = ("1", "2", "3", "mixed", "stitch", "suture")
VERSION = "needle-regrasp-demos/1"
MAX_ATTEMPTS = 1000000
ENV_NAME = "NeedleRegrasp"
ROBOMIMIC_GYM_TYPE = 2  # robomimic.envs.env_base.EnvType.GYM_TYPE


def problem_for(case, seed, i):
    """Attempt i's problem: regrasp-bench's trial i (mixed: case 1 + i % 3)."""
    kind = case if case in ("stitch", "suture") else "regrasp"
    handoffs = 1 + i % 3 if case == "mixed" else (int(case) if kind == "regrasp" else 1)
    path = "scenes/suture_pad.xml" if kind != "regrasp" else "scenes/dual_psm_needle.xml"
    scene = nr.scene_of(os.path.join(_data_dir(), path))
    return nr.generate_problems(scene, handoffs=handoffs, n=1, seed=seed, kind=kind,
                                first=i)[0], scene


def _data_dir():
    return nr._core._data_dir()


def cameras_of(camera):
    """The cameras --camera names: "stereo" is the endoscope's pair."""
    return ["endoscope_left", "endoscope_right"] if camera == "stereo" else [camera]


def demo_arrays(trace, camera="endoscope"):
    """The robomimic arrays of one executed run's trace."""
    q, jaw, needle = trace["q"], trace["jaw"], trace["needle"]
    n = len(trace["t"])
    states = np.concatenate([q[:, 0], jaw[:, :1], q[:, 1], jaw[:, 1:], needle], axis=1)
    targets = np.concatenate([trace["q_target"][:, 0], trace["jaw_target"][:, :1],
                              trace["q_target"][:, 1], trace["jaw_target"][:, 1:]], axis=1)
    # The action at sample i is where the arms are driven next: the targets of sample i + 1.
    actions = np.concatenate([targets[1:], targets[-1:]], axis=0)
    obs = {"psm1_joints": q[:, 0], "psm2_joints": q[:, 1], "psm1_jaw": jaw[:, :1],
           "psm2_jaw": jaw[:, 1:], "needle_pose": needle, "holder": trace["holder"]}
    if "thread" in trace:  # a stitch's or suture's: the thread's points, tail to far end
        obs["thread_points"] = trace["thread"]
    for name in cameras_of(camera):
        key = "image_" + name if camera == "stereo" else "image"
        if key in trace:
            obs[name + "_image"] = trace[key]
    ends = np.zeros(n)
    ends[-1] = 1
    return dict(t=trace["t"], states=states, actions=actions.astype(np.float32), rewards=ends,
                dones=ends.copy(), obs=obs)


def run_batch(settings, which):
    """Attempts `which`: per attempt its arrays and attributes, or why it was not verified."""
    out = []
    for i in which:
        prob, scene = problem_for(settings["case"], settings["seed"], i)
        try:
            rep = nr.run(prob, rate=settings["rate"], images=settings["images"],
                         camera=settings["camera"], scene=scene)
        except (nr.VerificationFailed, nr.NoPlan, nr.InputError) as e:
            # InputError: a drawn stitch or suture no arm can make (the bench's "infeasible").
            out.append({"attempt": i, "failure": str(e)})
            continue
        out.append({"attempt": i, "arrays": demo_arrays(rep.trace, settings["camera"]),
                    "problem": json.dumps(prob.to_dict(), sort_keys=True), "seed": prob.seed,
                    "report": json.dumps(rep.to_dict(), sort_keys=True)})
    return out


class DemoFile:
    """The HDF5 file, written whole: demos go into a temporary file beside `path` as they come,
    and it is renamed onto `path` only when closed after the last (removed on any error)."""

    def __init__(self, path, settings):
        import h5py
        self.path, self.settings = path, settings
        self.tmp = "%s.tmp.%d" % (path, os.getpid())
        self.file = h5py.File(self.tmp, "w", track_order=True)
        self.data = self.file.create_group("data")
        self.demos = self.samples = 0

    def add(self, demo):
        try:
            self.samples += _write_demo(self.data.create_group("demo_%d" % self.demos), demo)
        except OSError as e:
            raise WriteRefused(self.path, e)
        self.demos += 1

    def commit(self):
        s = self.settings
        refuse_output(self.path)  # what was a new name at the start may not be one now
        self.data.attrs["total"] = self.samples
        # robomimic's env_meta, as its code reads it (utils/env_utils.py): "type" is its
        # integer EnvType, GYM (2), the kind whose env_name and env_kwargs make the environment.
        self.data.attrs["env_args"] = json.dumps({
            "env_name": ENV_NAME, "type": ROBOMIMIC_GYM_TYPE,
            "scene": s["scene"], "rate": s["rate"],
            "cameras": cameras_of(s["camera"]) if s["images"] else [], "version": VERSION,
            "env_kwargs": {"scene": s["scene"], "rate": s["rate"]}}, sort_keys=True)
        names = ["demo_%d" % k for k in range(self.demos)]
        mask = self.file.create_group("mask")
        mask["train"] = np.array([n for k, n in enumerate(names) if k % 10 != 9], dtype="S")
        mask["valid"] = np.array([n for k, n in enumerate(names) if k % 10 == 9], dtype="S")
        self.file.close()
        self.file = None
        os.replace(self.tmp, self.path)

    def abandon(self):
        if self.file:
            self.file.close()
        if os.path.exists(self.tmp):
            os.unlink(self.tmp)

    def refused(self, e):
        """The system refused a write (a full disk): HDF5 cannot close a file after that (it
        crashes), so the temporary goes without being closed and the process ends at once,
        exit 5 as the tools do."""
        if os.path.exists(self.tmp):
            os.unlink(self.tmp)
        print("error: %s" % e, file=sys.stderr)
        sys.stderr.flush()
        os._exit(5)


class WriteRefused(Exception):
    def __init__(self, path, e):
        reason = os.strerror(e.errno) if getattr(e, "errno", None) else str(e)
        super().__init__("could not write %s: %s" % (path, reason))


def refuse_output(path):
    """Exit 2 unless `path` is a regular file or a new name: the file is renamed into place,
    which would replace a device, a FIFO, a folder or a link."""
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        return
    except OSError as e:
        bad_input("--out: %s: %s" % (path, e.strerror))
    if stat.S_ISDIR(st.st_mode):
        bad_input("--out: %s: is a folder, not a file" % path)
    if not stat.S_ISREG(st.st_mode):
        bad_input("--out: %s: is not a regular file (a device, a FIFO or a link), which the "
                  "written file would replace; name a regular file or a new one" % path)


def _write_demo(g, d):
    a = d["arrays"]
    n = len(a["t"])
    g.attrs["num_samples"] = n
    g.attrs["problem"] = d["problem"]
    g.attrs["seed"] = d["seed"]
    g.attrs["report"] = d["report"]
    for name in ("actions", "states", "rewards", "dones"):
        g.create_dataset(name, data=a[name])
    for group, shift in (("obs", 0), ("next_obs", 1)):
        og = g.create_group(group)
        for key, value in a["obs"].items():
            v = np.concatenate([value[shift:], value[-1:]], axis=0) if shift else value
            if key.endswith("_image"):
                # One chunk per frame, compressed: a learner reads frames, not whole films.
                og.create_dataset(key, data=v, chunks=(1,) + v.shape[1:], compression="gzip")
            else:
                og.create_dataset(key, data=v)
    return n


def parse_size(text):
    try:
        w, h = (int(x) for x in text.lower().split("x"))
    except ValueError:
        bad_input("--images: must be WIDTHxHEIGHT, like 128x128, not %r" % text)
    if w <= 0 or h <= 0:
        bad_input("--images: width and height must be positive")
    return (w, h)


def parser():
    p = argparse.ArgumentParser(prog="python3 -m needle_regrasp.demos", description=__doc__,
                                allow_abbrev=False)
    p.add_argument("--n", type=int, required=True, help="demonstration attempts")
    p.add_argument("--out", required=True, help="the HDF5 file")
    p.add_argument("--case", default="mixed", choices=CASES)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--rate", type=float, default=10.0, help="samples per second (Hz)")
    p.add_argument("--images", default="", help="WIDTHxHEIGHT: a picture per sample")
    p.add_argument("--camera", default="endoscope",
                   help="camera of the pictures, or stereo: endoscope_left and endoscope_right")
    p.add_argument("--batch", type=int, default=1, help="attempts per Dask task")
    _cluster.add_cluster_args(p)
    return p


def main(argv=None):
    args = parser().parse_args(argv)
    if not 1 <= args.n <= MAX_ATTEMPTS:
        bad_input("--n: must be in [1, %d]" % MAX_ATTEMPTS)
    if not 0 <= args.seed < 2 ** 32:
        bad_input("--seed: must be in [0, 2^32)")
    if not 0 < args.rate <= 1000:
        bad_input("--rate: must be in (0, 1000] Hz")
    if args.batch < 1:
        bad_input("--batch: must be at least 1")
    folder = os.path.dirname(os.path.abspath(args.out))
    if not os.path.isdir(folder) or not os.access(folder, os.W_OK):
        bad_input("--out: %s: the folder %s is not a writable folder" % (args.out, folder))
    refuse_output(args.out)
    _cluster.stop_on_hangup_and_term()
    settings = dict(case=args.case, seed=args.seed, rate=args.rate, camera=args.camera,
                    images=parse_size(args.images) if args.images else None)
    first, scene = problem_for(args.case, args.seed, 0)
    settings["scene"] = first.scene
    # Refused here, before any work: not on the workers, try by try.
    if any(c not in scene.cameras for c in cameras_of(args.camera)):
        bad_input("--camera: the scene has no camera named %r (%s, or stereo)"
                 % (args.camera, ", ".join(scene.cameras)))
    side = nr._core._max_image_side
    if settings["images"] and max(settings["images"]) > side:
        bad_input("--images: at most %d pixels a side" % side)
    from needle_regrasp import demos as this  # by the module's name: a Dask worker imports it so
    out = DemoFile(args.out, settings)
    failures = attempts = 0

    def consume(part):
        nonlocal failures, attempts
        for a in part:
            attempts += 1
            if "arrays" in a:
                out.add(a)
                continue
            failures += 1
            print("attempt %d not written: %s" % (a["attempt"], a["failure"]), file=sys.stderr)

    try:
        with _cluster.client_for(args) as client:
            _cluster.map_batches(client, this.run_batch, settings,
                                 _cluster.batches(args.n, args.batch), consume=consume)
        try:
            out.commit()
        except OSError as e:
            raise WriteRefused(args.out, e)
    except WriteRefused as e:
        out.refused(e)
    except BaseException:
        out.abandon()
        raise
    print("%d demonstrations of %d attempts verified and written to %s (%d samples)"
          % (out.demos, attempts, args.out, out.samples))
    return 0


if __name__ == "__main__":
    sys.exit(main())
