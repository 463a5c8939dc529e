"""needle_regrasp: plan, execute, verify and render dual-arm needle regrasps on the da Vinci.

A thin layer over the project's C++ libraries (one implementation): the planner, the MuJoCo
execution and its verifier, the off-screen renderer and the problem generator. Arrays are numpy;
plan, execute, run and render release the GIL, so Python threads can plan at once.

    import needle_regrasp as nr
    prob = nr.Problem.load("scenes/problems/paper_example.json")
    plan = nr.plan(prob, seed=1)
    rep = nr.execute(prob, plan)
    rep.verified, rep.errors, rep.trace["q"].shape
"""

import threading

from ._core import (InputError, Motion, NoPlan, Plan, Problem, Recording, Report, Scene, State,
                    VerificationFailed)
from . import _core

__all__ = ["InputError", "NoPlan", "VerificationFailed", "Scene", "Problem", "State", "Plan",
           "Motion", "Report", "plan", "execute", "run", "render", "generate_problems",
           "scene_of"]

_scenes = {}
_scenes_lock = threading.Lock()


def scene_of(path):
    """The Scene of a scene file, loaded once per process (loading costs more than a solve)."""
    with _scenes_lock:
        scene = _scenes.get(path)
    if scene is None:
        scene = Scene(path)
        with _scenes_lock:
            scene = _scenes.setdefault(path, scene)
    return scene


def _scene_for(problem, plan=None, scene=None):
    if scene is not None:
        return scene
    if problem is not None:
        return scene_of(problem.scene)
    return None  # the plan names its scene; it is loaded for this call


def plan(problem, seed=None, time_limit=None, threads=1, scene=None):
    """Plans `problem` (its seed and time limit unless given); raises NoPlan, InputError."""
    return _core._plan(problem, seed, time_limit, threads, _scene_for(problem, scene=scene))


def _recording(frames, size, rate, images, camera):
    return Recording(rate=rate, images=images, camera=camera, frames=frames, size=size)


def execute(problem, plan, frames=False, size=(640, 480), rate=10.0, images=None,
            camera="endoscope", scene=None):
    """Re-checks `plan` against `problem` (or its own waypoints when problem is None), executes
    it in MuJoCo and verifies it. The Report's trace is recorded at `rate` Hz; `images=(W, H)`
    adds a picture of `camera` per trace sample; `frames=True` the key frames at `size`."""
    rec = _recording(frames, size, rate, images, camera)
    return _core._execute(problem, plan, rec, _scene_for(problem, plan, scene))


def run(problem, seed=None, time_limit=None, threads=1, frames=False, size=(640, 480), rate=10.0,
        images=None, camera="endoscope", scene=None):
    """The whole pipeline as simulate-and-verify runs it: plan, re-check, execute, verify.
    Returns the Report; raises NoPlan, InputError, or VerificationFailed (with .report)."""
    rec = _recording(frames, size, rate, images, camera)
    rep = _core._run(problem, seed, time_limit, threads, rec, _scene_for(problem, scene=scene))
    if not rep.verified:
        err = VerificationFailed(rep.failures[0] if rep.failures else "not verified")
        err.report = rep
        raise err
    return rep


def render(scene, state, camera="endoscope", size=(640, 480)):
    """A picture (H, W, 3) uint8 of `state` (a State) in `scene`; the other arm at home."""
    return _core._render(scene, state, camera, tuple(size))


def generate_problems(scene, handoffs=1, n=100, seed=1, kind="regrasp", throws=4, first=0):
    """Problems first .. first + n - 1; problem i is regrasp-bench's trial i of the case (kind
    "stitch" and "suture": of --stitch and --suture, in a scene with a tissue pad)."""
    return _core._generate_problems(scene, handoffs, n, seed, kind, throws, first)
