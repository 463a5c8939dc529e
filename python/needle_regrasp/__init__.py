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
           "scene_of", "render_stereo", "estimate_grasp", "joints_of"]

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


def plan(problem, seed=None, time_limit=None, threads=1, scene=None, thread=None,
         thread_length=None):
    """Plans `problem` (its seed and time limit unless given); raises NoPlan, InputError. With
    the thread (`thread`, `thread_length` as execute's), a suture's regrasps keep the needle
    within the thread's reach and its pulls are tightened."""
    return _core._plan(problem, seed, time_limit, threads, _scene_for(problem, scene=scene),
                       thread, thread_length)


def _recording(frames, size, rate, images, camera):
    return Recording(rate=rate, images=images, camera=camera, frames=frames, size=size)


def _noise(grasp_noise, observer, camera_size, camera_noise, noise_seed, open_loop):
    if (grasp_noise is None and observer is None and camera_size is None
            and camera_noise is None and noise_seed is None and not open_loop):
        return None
    return _core._noise(None if grasp_noise is None else tuple(grasp_noise), observer,
                        None if camera_size is None else tuple(camera_size), camera_noise,
                        noise_seed, open_loop)


def execute(problem, plan, frames=False, size=(640, 480), rate=10.0, images=None,
            camera="endoscope", scene=None, grasp_noise=None, observer=None, camera_size=None,
            camera_noise=None, noise_seed=None, open_loop=False, thread=None,
            thread_length=None):
    """Re-checks `plan` against `problem` (or its own waypoints when problem is None), executes
    it in MuJoCo and verifies it. The Report's trace is recorded at `rate` Hz; `images=(W, H)`
    adds a picture of `camera` per trace sample; `frames=True` the key frames at `size`.
    `grasp_noise=(mm, deg)` executes under the grasp-error model, closed loop unless
    `open_loop`; `observer` "camera" (the default under noise: the stereo endoscope and the
    needle tracker, pictures of `camera_size=(W, H)` with `camera_noise`) or "oracle"; as the
    tools' flags of the same names. `thread=True` executes with the suture thread of
    `thread_length` m (0.10 when None; scenes with a tissue pad) and verifies it: the Report's
    "thread". `thread=None` has it for stitch and suture goals (for a plan alone, one that
    drives the needle into tissue), as the tools do; `thread=False` runs without it."""
    rec = _recording(frames, size, rate, images, camera)
    noise = _noise(grasp_noise, observer, camera_size, camera_noise, noise_seed, open_loop)
    return _core._execute(problem, plan, rec, _scene_for(problem, plan, scene), noise, thread,
                          thread_length)


def run(problem, seed=None, time_limit=None, threads=1, frames=False, size=(640, 480), rate=10.0,
        images=None, camera="endoscope", scene=None, grasp_noise=None, observer=None,
        camera_size=None, camera_noise=None, noise_seed=None, open_loop=False, thread=None,
        thread_length=None):
    """The whole pipeline as simulate-and-verify runs it: plan, re-check, execute, verify (the
    noise and thread arguments as execute's; with the thread, a suture's plan tightens it).
    Returns the Report; raises NoPlan, InputError, or VerificationFailed (with .report)."""
    rec = _recording(frames, size, rate, images, camera)
    noise = _noise(grasp_noise, observer, camera_size, camera_noise, noise_seed, open_loop)
    rep = _core._run(problem, seed, time_limit, threads, rec, _scene_for(problem, scene=scene),
                     noise, thread, thread_length)
    if not rep.verified:
        err = VerificationFailed(rep.failures[0] if rep.failures else "not verified")
        err.report = rep
        raise err
    return rep


def render(scene, state, camera="endoscope", size=(640, 480)):
    """A picture (H, W, 3) uint8 of `state` (a State) in `scene`; the other arm at home."""
    return _core._render(scene, state, camera, tuple(size))


def render_stereo(scene, state, size=(640, 480), noise=2.0, seed=0):
    """The stereo endoscope's pictures `(left, right)` of `state`, each (H, W, 3) uint8, with
    Gaussian sensor noise of sigma `noise` (0-255 scale) drawn from `seed`."""
    return _core._render_stereo(scene, state, tuple(size), float(noise), seed)


def estimate_grasp(scene, left, right, arm, joints, grasp):
    """The needle tracker's estimate from a stereo pair, with the holder `arm` at `joints` (the
    other arm at home) expected to hold grasp index `grasp`: a dict of seen (and why_not),
    slide_mm and roll_deg relative to that grasp, slide_decided and roll_decided (whether the
    pictures decide them), needle (pos3, quat_wxyz4), residual_px,
    seen_fraction and time_s."""
    return _core._estimate_grasp(scene, left, right, arm, joints, grasp)


def joints_of(scene, state):
    """The holder's six joints of `state`, (6,) float64 (with a grasp_offset, those that hold the
    needle where the state puts it with the grasp moved so)."""
    return _core._joints_of(scene, state)


def generate_problems(scene, handoffs=1, n=100, seed=1, kind="regrasp", throws=4, first=0):
    """Problems first .. first + n - 1; problem i is regrasp-bench's trial i of the case (kind
    "stitch" and "suture": of --stitch and --suture, in a scene with a tissue pad)."""
    return _core._generate_problems(scene, handoffs, n, seed, kind, throws, first)
