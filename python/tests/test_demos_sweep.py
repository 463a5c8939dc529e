"""Demonstrations (robomimic HDF5, replayable) and sweeps on Dask distributed."""
import json
import os
import signal
import subprocess
import sys
import threading
import time

import h5py
import numpy as np
import pytest

import needle_regrasp as nr
from needle_regrasp import demos, sweep
from conftest import source

ENV = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))


def module(name, *args, cwd):
    return subprocess.run([sys.executable, "-m", name, *map(str, args)], cwd=cwd, env=ENV,
                          capture_output=True, text=True, timeout=600)


def without_times(report):
    """A report without what a clock measured: the same for a seed on any worker."""
    r = json.loads(report)
    r["planning"].pop("time_s")
    return r


@pytest.fixture(scope="module")
def demo_file(tmp_path_factory):
    out = tmp_path_factory.mktemp("demos") / "demos.hdf5"
    r = module("needle_regrasp.demos", "--n", 3, "--case", "1", "--seed", 2, "--rate", 20,
               "--images", "32x32", "--out", out, cwd=out.parent)
    assert r.returncode == 0, r.stderr
    return out


def test_a_demonstration_file_has_robomimic_s_layout(demo_file):
    with h5py.File(demo_file, "r") as f:
        data = f["data"]
        names = sorted(data.keys())
        assert names == ["demo_0", "demo_1", "demo_2"]
        assert data.attrs["total"] == sum(data[n].attrs["num_samples"] for n in names)
        env = json.loads(data.attrs["env_args"])
        assert env["rate"] == 20 and env["cameras"] == ["endoscope"]
        d = data["demo_0"]
        n = d.attrs["num_samples"]
        assert d["actions"].shape == (n, 14) and d["actions"].dtype == np.float32
        assert d["states"].shape == (n, 21) and d["rewards"][-1] == 1 and d["dones"][-1] == 1
        assert d["obs/endoscope_image"].shape == (n, 32, 32, 3)
        assert d["obs/endoscope_image"].chunks == (1, 32, 32, 3)
        assert d["obs/endoscope_image"].compression == "gzip"
        assert np.array_equal(d["next_obs/psm1_joints"][:-1], d["obs/psm1_joints"][1:])
        assert json.loads(d.attrs["report"])["execution"]["verified"] is True
        assert nr.Problem.from_dict(json.loads(d.attrs["problem"])).kind == "regrasp"
        assert sorted(f["mask/train"][()].tolist() + f["mask/valid"][()].tolist()) == [
            n.encode() for n in names]
    assert not [p for p in os.listdir(demo_file.parent) if ".tmp." in p]


def test_robomimic_s_readers_take_the_file(demo_file):
    # What robomimic's code reads, as it reads it (robomimic is not a Debian package):
    # utils/file_utils.py get_env_metadata_from_dataset and get_shape_metadata_from_dataset,
    # utils/env_utils.py get_env_type / get_env_class, utils/dataset.py
    # SequenceDataset.load_demo_info.
    gym_type = 2  # robomimic.envs.env_base.EnvType.GYM_TYPE
    with h5py.File(demo_file, "r") as f:
        env_meta = json.loads(f["data"].attrs["env_args"])
        assert type(env_meta["type"]) is int and env_meta["type"] == gym_type
        assert env_meta["env_name"] == "NeedleRegrasp"
        assert isinstance(env_meta["env_kwargs"], dict)
        for filter_key in ("train", "valid"):
            demos = [e.decode("utf-8") for e in np.array(f["mask/%s" % filter_key][:])]
            for ep in demos:
                assert ep in f["data"]
        demos = list(f["data"].keys())
        inds = np.argsort([int(e[5:]) for e in demos])  # "demo_<int>"
        demos = [demos[i] for i in inds]
        for ep in demos:
            g = f["data/%s" % ep]
            n = g.attrs["num_samples"]
            assert n == len(g["actions"])
            assert len(g["actions"].shape) == 2
            assert sorted(g["obs"].keys()) == sorted(g["next_obs"].keys())
            for k in g["obs"]:
                assert g["obs/%s" % k].shape[0] == n
        action_dim = f["data/%s/actions" % demos[0]].shape[1]
        assert action_dim == 14


def test_stereo_demonstrations_record_both_endoscope_pictures(tmp_path):
    out = tmp_path / "stereo.hdf5"
    r = module("needle_regrasp.demos", "--n", 1, "--case", "1", "--seed", 2, "--rate", 5,
               "--images", "32x24", "--camera", "stereo", "--out", out, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        env = json.loads(f["data"].attrs["env_args"])
        assert env["cameras"] == ["endoscope_left", "endoscope_right"]
        d = f["data/demo_0"]
        n = d.attrs["num_samples"]
        left, right = d["obs/endoscope_left_image"][()], d["obs/endoscope_right_image"][()]
        assert left.shape == right.shape == (n, 24, 32, 3)
        assert not np.array_equal(left, right)  # two cameras 5 mm apart
        assert "obs/endoscope_image" not in d


def test_a_demonstration_s_actions_replay_to_its_states(demo_file, scene):
    with h5py.File(demo_file, "r") as f:
        d = f["data/demo_0"]
        states, actions = d["states"][()], d["actions"][()]
        holder = d["obs/holder"][()]
        rate = json.loads(f["data"].attrs["env_args"])["rate"]
    t = np.arange(len(states)) / rate
    plan = nr.Plan.from_actions(scene, t, actions.astype(np.float64), holder, states[0])
    rep = nr.execute(None, plan, rate=rate, scene=scene)
    replayed = np.concatenate([rep.trace["q"][:, 0], rep.trace["jaw"][:, :1],
                               rep.trace["q"][:, 1], rep.trace["jaw"][:, 1:],
                               rep.trace["needle"]], axis=1)
    n = min(len(replayed), len(states))
    assert n >= len(states) - 1
    # The replay commands the recorded targets at the recording rate, linearly between them,
    # where the plan had its own denser samples. At 20 Hz: arm joints within 0.01 rad (measured
    # 0.005; prismatic 0.01 m), the jaws within 0.05 rad (they close in a fifth of a second, so
    # a 50 ms sample shifts them most; measured 0.022), the needle within 1 mm (measured 0.1).
    err = np.abs(replayed[:n] - states[:n])
    arm = [c for c in range(14) if c not in (6, 13)]
    assert err[:, arm].max() < 0.01, err[:, arm].max()
    assert err[:, [6, 13]].max() < 0.05, err[:, [6, 13]].max()
    assert err[:, 14:17].max() < 0.001, err[:, 14:17].max()


def test_demonstrations_are_the_same_on_two_workers(demo_file, tmp_path):
    out = tmp_path / "two.hdf5"
    r = module("needle_regrasp.demos", "--n", 3, "--case", "1", "--seed", 2, "--rate", 20,
               "--images", "32x32", "--workers", 2, "--out", out, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    with h5py.File(demo_file, "r") as a, h5py.File(out, "r") as b:
        assert sorted(a["data"].keys()) == sorted(b["data"].keys())
        assert a["data"].attrs["total"] == b["data"].attrs["total"]
        for m in ("mask/train", "mask/valid"):
            assert a[m][()].tolist() == b[m][()].tolist()
        for name in a["data"]:
            x, y = a["data"][name], b["data"][name]
            assert x.attrs["problem"] == y.attrs["problem"] and x.attrs["seed"] == y.attrs["seed"]
            assert without_times(x.attrs["report"]) == without_times(y.attrs["report"])
            for key in ("actions", "states", "obs/endoscope_image", "obs/needle_pose"):
                assert np.array_equal(x[key][()], y[key][()]), key


def sweep_results(path):
    with open(path) as f:
        r = json.load(f)
    return [{k: v for k, v in t.items() if k != "time_s"} for t in r["trials"]]


def test_a_two_worker_sweep_equals_the_serial_run_trial_for_trial(tmp_path):
    args = ["--handoffs", "1,2", "--trials", 6, "--seed", 5, "--batch", 2]
    serial = module("needle_regrasp.sweep", *args, "--out", tmp_path / "serial.json",
                    cwd=tmp_path)
    assert serial.returncode == 0, serial.stderr
    dask = module("needle_regrasp.sweep", *args, "--workers", 2, "--out",
                  tmp_path / "dask.json", "--ompl-log", tmp_path / "dask.log", cwd=tmp_path)
    assert dask.returncode == 0, dask.stderr
    assert len(sweep_results(tmp_path / "serial.json")) == 12
    assert sweep_results(tmp_path / "serial.json") == sweep_results(tmp_path / "dask.json")
    assert (tmp_path / "dask.log").stat().st_size > 0
    assert "handoffs" in dask.stdout
    # And regrasp-bench itself, on the same trials.
    bench = subprocess.run([source("build", "bin", "regrasp-bench"), *map(str, args[:6]), "--out",
                            str(tmp_path / "bench.json")], capture_output=True, text=True)
    assert bench.returncode == 0, bench.stderr
    assert sweep_results(tmp_path / "bench.json") == sweep_results(tmp_path / "dask.json")


def test_a_worker_killed_mid_sweep_loses_nothing_and_counts_nothing_twice():
    from distributed import Client, LocalCluster
    from needle_regrasp import _cluster
    # Executed trials take a second or two each: the killed worker is mid-trial.
    settings = dict(mode="regrasp", handoffs="1", trials=6, seed=9, time_limit=60.0,
                    config="default", execute=True, planner_threads=1, throws=4)
    serial = sweep.run_batch(settings, list(range(6)))
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        pids = client.run(os.getpid)  # worker address -> pid
        killed = []

        def kill_after_first(done, total, show):
            if done != 1 or killed:
                return
            # A worker that is running a trial right now (each has one thread).
            busy = [w for w, tasks in client.processing().items() if tasks]
            assert busy, "no worker is running a trial"
            killed.append(pids[busy[0]])
            os.kill(killed[0], 9)

        original = _cluster._progress
        _cluster._progress = kill_after_first
        try:
            parts = _cluster.map_batches(client, sweep.run_batch, settings,
                                         [[i] for i in range(6)])
        finally:
            _cluster._progress = original
        client.wait_for_workers(2, timeout=60)
        after = set(client.run(os.getpid).values())
    assert killed and killed[0] not in after  # the nanny started a new worker in its place
    merged = [r for part in parts for r in part]
    assert [r["trial"] for r in merged] == list(range(6))
    strip = lambda rs: [{k: v for k, v in r.items() if k != "time_s"} for r in rs]
    assert strip(merged) == strip(serial)
    assert all(r["executed_ok"] for r in merged)


def bench_trials(path, drop):
    with open(path) as f:
        r = json.load(f)
    return [{k: v for k, v in t.items() if k not in drop} for t in r["trials"]]


@pytest.mark.parametrize("mode", [["--stitch"], ["--suture", "--throws", "2"]])
def test_stitch_and_suture_sweeps_are_regrasp_bench_s(tmp_path, mode):
    args = [*mode, "--trials", 3, "--seed", 4]
    dask = module("needle_regrasp.sweep", *args, "--workers", 2, "--batch", 1, "--out",
                  tmp_path / "dask.json", cwd=tmp_path)
    assert dask.returncode == 0, dask.stderr
    bench = subprocess.run([source("build", "bin", "regrasp-bench"), *map(str, args), "--out",
                            str(tmp_path / "bench.json")], capture_output=True, text=True)
    assert bench.returncode == 0, bench.stderr
    times = {"time_s", "choice_s", "regrasp_s", "drive_s", "pull_s", "throw_time_s"}
    assert bench_trials(tmp_path / "dask.json", times) == bench_trials(tmp_path / "bench.json",
                                                                       times)
    assert len(bench_trials(tmp_path / "dask.json", times)) == 3
    # The printed summary is the tool's, line for line, but for the times it measured.
    strip = lambda text: [l for l in text.splitlines() if " ms" not in l and "ms," not in l]
    assert strip(dask.stdout) == strip(bench.stdout)


@pytest.mark.parametrize("args, says", [
    (["--suture", "--plot", "x.svg"], "--plot: does not apply with --suture"),
    (["--stitch", "--suture"], "--stitch: does not apply with --suture"),
    (["--throws", "3"], "--throws: applies only with --suture"),
    (["--time-limit", "nan"], "--time-limit"),
    (["--config", "fast"], "--config"),
    (["--handoffs", "4"], "--handoffs"),
    (["--planner-threads", "0"], "--planner-threads"),
    (["--seed", "-1"], "--seed"),
    (["--throw", "3"], "--throw"),  # no abbreviations: regrasp-bench takes none
])
def test_the_sweep_refuses_what_regrasp_bench_refuses(tmp_path, args, says):
    r = module("needle_regrasp.sweep", *args, cwd=tmp_path)
    assert r.returncode == 2 and says in r.stderr, r.stderr


@pytest.mark.parametrize("args, says", [
    (["--n", "0"], "--n"),
    (["--rate", "0"], "--rate"),
    (["--images", "3x"], "--images"),
    (["--images", "9000x10"], "--images"),
    (["--camera", "nowhere"], "--camera"),
    (["--case", "4"], "--case"),
    (["--out", "/nonexistent/d.hdf5"], "--out"),
    (["--seed", "-1"], "--seed: must be in [0, 2^32)"),
    (["--n", str(10 ** 20)], "--n: must be in [1, 1000000]"),
    (["--out", "."], "--out: .: is a folder"),
    (["--scheduler", "tcp://127.0.0.1:1"], "--scheduler: no Dask scheduler answers"),
])
def test_demos_refuse_bad_flags_before_any_work(tmp_path, args, says):
    full = ["--n", "1", "--out", tmp_path / "d.hdf5"]
    for k in range(0, len(args), 2):
        if args[k] in full:
            full[full.index(args[k]) + 1] = args[k + 1]
        else:
            full += args[k:k + 2]
    r = module("needle_regrasp.demos", *full, cwd=tmp_path)
    assert r.returncode == 2 and says in r.stderr, r.stderr
    assert not list(tmp_path.iterdir())


def test_demos_never_replace_a_device_or_a_link(tmp_path):
    os.symlink("/dev/null", tmp_path / "null_link")
    os.symlink("/proc/self/fd/1", tmp_path / "stdout_link")
    for name in ("null_link", "stdout_link"):
        r = module("needle_regrasp.demos", "--n", "1", "--out", tmp_path / name, cwd=tmp_path)
        assert r.returncode == 2 and "is not a regular file" in r.stderr, r.stderr
        assert os.path.islink(tmp_path / name)
    assert sorted(os.listdir(tmp_path)) == ["null_link", "stdout_link"]


def test_demos_stopped_by_sigterm_leave_no_temporary(tmp_path):
    p = subprocess.Popen([sys.executable, "-m", "needle_regrasp.demos", "--n", "50", "--case",
                          "1", "--out", str(tmp_path / "d.hdf5")], cwd=tmp_path,
                         env=ENV, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while time.time() < deadline and not [n for n in os.listdir(tmp_path) if ".tmp." in n]:
        time.sleep(0.05)
    assert [n for n in os.listdir(tmp_path) if ".tmp." in n], "the demos never began writing"
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=120)
    assert p.returncode != 0, err
    assert os.listdir(tmp_path) == [], err


def test_demos_on_a_full_disk_exit_five_and_leave_nothing(tmp_path):
    # A file-size limit stands in for a full disk: HDF5's write fails as it would with ENOSPC.
    import resource
    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (50 * 1024, 50 * 1024))
    r = subprocess.run([sys.executable, "-m", "needle_regrasp.demos", "--n", "2", "--case", "1",
                        "--images", "64x64", "--out", str(tmp_path / "d.hdf5")], cwd=tmp_path,
                       env=ENV, capture_output=True, text=True, timeout=600, preexec_fn=limit)
    assert r.returncode == 5, r.stderr[-2000:]
    assert "could not write %s: File too large" % (tmp_path / "d.hdf5") in r.stderr, r.stderr
    assert os.listdir(tmp_path) == []


def test_stitch_demonstrations_record_the_thread_s_points(tmp_path):
    """A stitch has the suture thread: each sample's 51 points, from the needle's tail (12 mm
    from the needle's centre, the swage) to the far end."""
    out = tmp_path / "stitch.hdf5"
    r = module("needle_regrasp.demos", "--n", 1, "--case", "stitch", "--seed", 1, "--rate", 5,
               "--out", out, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        d = f["data/demo_0"]
        n = d.attrs["num_samples"]
        points, needle = d["obs/thread_points"][()], d["obs/needle_pose"][()]
        assert points.shape == (n, 51, 3) and np.isfinite(points).all()
        tail = np.linalg.norm(points[1:, 0] - needle[1:, :3], axis=1)  # [0]: as after a step
        assert np.allclose(tail, 0.012, atol=5e-4)
        along = np.linalg.norm(np.diff(points, axis=1), axis=2).sum(axis=1)
        # The whole 100 mm, to within what 50 chords cut off its curves and its 2% stretch limit.
        assert ((along >= 0.095) & (along <= 0.103)).all()
