"""The module's API: problems, plans, execution, rendering, the generator, typed errors."""
import json
import os
import threading
import time

import numpy as np
import pytest

import needle_regrasp as nr
from conftest import source


def rounded(x, digits=12):
    """Floats to 12 digits: the plan file normalises quaternions again when read (1 ulp)."""
    if isinstance(x, float):
        return round(x, digits)
    if isinstance(x, list):
        return [rounded(v, digits) for v in x]
    if isinstance(x, dict):
        return {k: rounded(v, digits) for k, v in x.items()}
    return x


def test_a_plan_has_numpy_motions_and_survives_its_file(paper_plan, tmp_path):
    assert paper_plan.solved and paper_plan.handoffs == paper_plan.handoffs_needed == 3
    for m in paper_plan.motions:
        n = len(m.t)
        assert m.q.shape == (n, 2, 6) and m.jaw.shape == (n, 2)
        assert np.all(np.diff(m.t) > 0)
        assert m.type in ("transfer", "handoff") and m.arm in (1, 2)
    path = str(tmp_path / "plan.json")
    paper_plan.save(path)
    back = nr.Plan.load(path)
    assert rounded(back.to_dict()) == rounded(paper_plan.to_dict())
    assert rounded(nr.Plan.from_dict(paper_plan.to_dict()).to_dict()) == rounded(
        paper_plan.to_dict())


def test_a_problem_from_a_dict_is_the_file_s(paper):
    d = paper.to_dict()
    again = nr.Problem.from_dict(d)
    assert again.to_dict() == d and again.kind == "regrasp"


def test_execute_verifies_and_traces_at_its_rate(paper, paper_plan):
    rep = nr.execute(paper, paper_plan, rate=20.0)
    assert rep.verified, rep.failures
    tr = rep.trace
    n = len(tr["t"])
    # 20 Hz over the run: one sample per 50 ms from t = 0 to the end (settling included).
    assert abs(n - (rep.errors["sim_time_s"] * 20 + 1)) <= 1
    assert np.allclose(np.diff(tr["t"]), 0.05, atol=1e-3)
    assert tr["q"].shape == (n, 2, 6) and tr["needle"].shape == (n, 7)
    assert np.allclose(np.linalg.norm(tr["needle"][:, 3:], axis=1), 1, atol=1e-9)
    # Someone holds the needle at every instant, and the start holder is the problem's.
    assert np.all((tr["holder"] >= 0).any(axis=1))
    assert tr["holder"][0, paper.to_dict()["start"]["arm"] - 1] == 0
    # The arms follow their targets: within the 0.5 mm-scale tracking the verifier allows.
    assert np.abs(tr["q"] - tr["q_target"]).max() < 0.05
    assert rep.errors["max_tracking_error_mm"] < 1.0
    assert rep.to_dict()["execution"]["verified"] is True


def test_a_plan_that_misses_the_goal_is_not_verified(paper, paper_plan):
    d = paper_plan.to_dict()
    d["motions"] = d["motions"][:-1]
    d["waypoints"] = d["waypoints"][:-1]
    rep = nr.execute(paper, nr.Plan.from_dict(d))
    assert not rep.verified
    assert any("goal" in f for f in rep.failures), rep.failures


def test_run_is_the_tool_s_pipeline_and_refuses_a_bad_goal(paper):
    rep = nr.run(paper, rate=5.0)
    assert rep.verified and rep.to_dict()["planning"]["solved"] is True
    bad = paper.to_dict()
    bad["goal"]["joints"] = [0.0, 0.0, 0.3, 0.0, 0.0, 0.0]
    with pytest.raises(nr.InputError, match="goal"):
        nr.run(nr.Problem.from_dict(bad, base_dir=source("scenes", "problems")))


def test_render_gives_a_picture_of_the_state(scene):
    state = nr.State(arm=2, grasp=0, needle=([0.0, 0.0, 0.02], [0.7245, -0.5455, 0.4068, -0.1094]))
    img = nr.render(scene, state, camera="endoscope", size=(160, 120))
    assert img.shape == (120, 160, 3) and img.dtype == np.uint8
    assert img.std() > 5  # a picture, not a blank buffer
    with pytest.raises(nr.InputError, match="camera"):
        nr.render(scene, state, camera="nowhere")


def test_generated_problems_are_the_bench_s_and_plan(scene):
    probs = nr.generate_problems(scene, handoffs=2, n=3, seed=7)
    again = nr.generate_problems(scene, handoffs=2, n=1, seed=7, first=2)
    assert again[0].to_dict() == probs[2].to_dict()
    plan = nr.plan(probs[0], scene=scene)
    assert plan.handoffs >= 2


@pytest.mark.parametrize("edit, field", [
    (lambda d: d["start"].update(arm=3), "start.arm"),
    (lambda d: d["start"].update(grasp=148), "start.grasp"),
    (lambda d: d.update(time_limit_s=-1), "time_limit_s"),
    (lambda d: d.update(surprise=1), "surprise"),
])
def test_bad_input_is_an_input_error_naming_the_field(paper, edit, field):
    d = json.loads(json.dumps(paper.to_dict()))
    edit(d)
    with pytest.raises(nr.InputError, match=field.replace(".", r"\.")):
        nr.Problem.from_dict(d)


def test_bad_arguments_are_input_errors(paper, paper_plan):
    with pytest.raises(nr.InputError, match="time_limit"):
        nr.plan(paper, time_limit=float("nan"))
    with pytest.raises(nr.InputError, match="threads"):
        nr.plan(paper, threads=0)
    with pytest.raises(nr.InputError, match="grasp"):
        nr.State(arm=1, grasp=148, joints=[0, 0, 0.1, 0, 0, 0])
    with pytest.raises(nr.InputError):
        nr.Problem.load(source("no_such_problem.json"))
    with pytest.raises(nr.InputError, match="camera"):
        nr.execute(paper, paper_plan, images=(64, 64), camera="nowhere")
    with pytest.raises(nr.InputError, match="rate"):
        nr.execute(paper, paper_plan, rate=0)
    with pytest.raises(nr.InputError, match="images"):
        nr.execute(paper, paper_plan, images=(0, 64))
    with pytest.raises(TypeError):
        nr.render(None, nr.State(arm=1, grasp=147, joints=[0, 0, 0.1, 0, 0, 0]))
    t = np.arange(4) / 10.0
    with pytest.raises(nr.InputError, match="actions"):
        nr.Plan.from_actions(nr.scene_of(paper.scene), t, np.zeros((4, 14)),
                             np.zeros((4, 2), dtype=np.int32), np.zeros((1, 21)))
    with pytest.raises(nr.InputError, match="t: must increase"):
        nr.Plan.from_actions(nr.scene_of(paper.scene), t[::-1].copy(), np.zeros((4, 14)),
                             np.zeros((4, 2), dtype=np.int32), np.zeros(21))


def test_no_plan_is_no_plan(scene):
    # Three handoffs cannot be found in a millisecond.
    prob = nr.generate_problems(scene, handoffs=3, n=1, seed=3)[0]
    with pytest.raises(nr.NoPlan):
        nr.plan(prob, time_limit=1e-6, scene=scene)


def test_two_python_threads_plan_at_once_as_each_would_alone(scene):
    probs = nr.generate_problems(scene, handoffs=1, n=4, seed=11)
    alone = [nr.plan(p, scene=scene).to_dict() for p in probs]
    together = [None] * len(probs)

    def work(k):
        for i in range(k, len(probs), 2):
            together[i] = nr.plan(probs[i], scene=scene).to_dict()

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    # The GIL is released while they plan: this thread runs meanwhile.
    spins = 0
    while any(t.is_alive() for t in threads):
        spins += 1
        time.sleep(0.001)
    for t in threads:
        t.join()
    assert spins > 5, spins
    for a, b in zip(alone, together):
        a.pop("planning_time_s")
        b.pop("planning_time_s")
        assert a == b


def test_cmake_install_puts_an_importable_package(tmp_path):
    import subprocess
    import sys
    env = dict(os.environ, DESTDIR=str(tmp_path))
    r = subprocess.run(["cmake", "--install", source("build")], env=env, capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr
    inits = list(tmp_path.rglob("needle_regrasp/__init__.py"))
    assert len(inits) == 1 and list(inits[0].parent.glob("_core*.so"))
    site = str(inits[0].parent.parent)
    r = subprocess.run([sys.executable, "-c", "import needle_regrasp as nr; print(nr.__file__)"],
                       env=dict(os.environ, PYTHONPATH=site), capture_output=True, text=True,
                       cwd=tmp_path)
    assert r.returncode == 0 and r.stdout.startswith(site), r.stderr


def test_ctrl_c_stops_a_long_call_at_once(tmp_path):
    # Python handles Ctrl-C between bytecodes only: without the module's own handler, the
    # signal would wait until execute returned. The same execution, whole and then interrupted
    # after 0.3 s; interrupted, it ends well before the whole one's time (the whole takes
    # seconds; the stop is checked at every physics step).
    import subprocess
    import sys
    script = """
import os, signal, threading, time
import needle_regrasp as nr
p = nr.Problem.load(%r)
plan = nr.plan(p, seed=1)
t0 = time.monotonic(); nr.execute(p, plan, images=(64, 48), rate=30); whole = time.monotonic() - t0
threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
t0 = time.monotonic()
try:
    nr.execute(p, plan, images=(64, 48), rate=30)
    print("returned")
except KeyboardInterrupt:
    print("interrupted %%.3f %%.3f" %% (time.monotonic() - t0, whole))
""" % source("scenes", "problems", "paper_example.json")
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                       env=dict(os.environ), cwd=tmp_path, timeout=300)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("interrupted"), r.stdout + r.stderr
    took, whole = map(float, r.stdout.split()[1:])
    assert took < 0.5 * whole, (took, whole)


def test_files_are_named_as_given_and_never_replaced_when_special(paper_plan, scene, tmp_path):
    # A NUL would cut the name short where the system reads it: another file than the one named.
    with pytest.raises(nr.InputError, match="NUL"):
        nr.Problem.load(source("scenes", "problems", "paper_example.json") + "\0junk")
    with pytest.raises(nr.InputError, match="NUL"):
        paper_plan.save(str(tmp_path / "plan.json") + "\0x")
    # A plan is renamed into place: a link there (to /dev/null, to stdout) would be replaced.
    for name, target in (("null_link", "/dev/null"), ("stdout_link", "/proc/self/fd/1")):
        os.symlink(target, tmp_path / name)
        with pytest.raises(nr.InputError, match="renamed into place"):
            paper_plan.save(str(tmp_path / name))
        assert os.readlink(tmp_path / name) == target
    assert sorted(os.listdir(tmp_path)) == ["null_link", "stdout_link"]
    state = nr.State(arm=2, grasp=0, needle=([0.0, 0.0, 0.02], [0.7245, -0.5455, 0.4068, -0.1094]))
    with pytest.raises(nr.InputError, match="^render: size"):
        nr.render(scene, state, size=(100000, 10))


def test_key_frames_are_the_tool_s_with_the_holes_marked(tmp_path):
    """The key frames of all three cameras, named as the tool's files, the close-up among them;
    a stitch's entry and exit are blue dots on the pad, as in the tool's frames."""
    prob = nr.Problem.load(source("scenes", "problems", "stitch_example.json"))
    rep = nr.run(prob, frames=True, size=(320, 240))
    assert rep.verified, rep.failures
    names = set(rep.frames)
    assert {"000_start_endoscope", "000_start_overview", "000_start_closeup"} <= names
    pre_drive = [n for n in names if n.endswith("_pre_drive_endoscope")]
    assert len(pre_drive) == 1
    im = rep.frames[pre_drive[0]].astype(int)
    assert im.shape == (240, 320, 3)
    blue = (im[..., 2] > 150) & (im[..., 2] > im[..., 0] + 80) & (im[..., 2] > im[..., 1] + 40)
    assert blue.sum() >= 4  # two dots, each 1.2 mm across: a few pixels at this size


def test_the_running_suture_runs_with_its_thread_and_a_bad_length_is_refused():
    """A suture has the thread by default: the report's "thread" measures every hole's
    crossing. thread=False runs without it; a regrasp has none unless asked, and a length
    without the thread, or outside [0.02, 1] m, is an InputError naming thread_length."""
    prob = nr.Problem.load(source("scenes", "problems", "running_suture_example.json"))
    rep = nr.run(prob)  # VerificationFailed if not verified
    thread = rep.to_dict()["thread"]
    # The trace holds the thread's points per sample, the first at the needle's tail (the swage,
    # 12 mm from the needle's centre); the first sample's, before the thread's first step, are
    # those after it.
    points = rep.trace["thread"]
    assert points.shape == (len(rep.trace["t"]), 51, 3) and np.isfinite(points).all()
    tail = np.linalg.norm(points[1:, 0] - rep.trace["needle"][1:, :3], axis=1)
    assert np.allclose(tail, 0.012, atol=5e-4)
    assert [t["throw"] for t in thread["throws"]] == [1, 2, 3, 4]
    assert all(0 < t["entry_crossing_mm"] <= 1 and 0 < t["exit_crossing_mm"] <= 1
               for t in thread["throws"])
    assert thread["throws"][0]["snug_ratio"] is None  # no loop before the first throw
    assert all(0.9 <= t["snug_ratio"] <= 1.2 for t in thread["throws"][1:])
    assert thread["max_stretch"] <= 0.02
    plan = nr.plan(prob, thread=False)
    unthreaded = nr.execute(prob, plan, thread=False)
    assert "thread" not in unthreaded.to_dict() and "thread" not in unthreaded.trace
    assert "thread" in nr.execute(prob, plan).to_dict()
    regrasp = nr.Problem.load(source("scenes", "problems", "paper_example.json"))
    with pytest.raises(nr.InputError, match="thread_length"):
        nr.plan(regrasp, thread_length=0.2)
    with pytest.raises(nr.InputError, match="thread_length"):
        nr.run(prob, thread_length=5.0)
