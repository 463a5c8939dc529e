"""Seeing the needle from Python: a grasp offset, the stereo pair, the tracker's estimate, the
holder's joints, and execution observed by the camera."""
import numpy as np
import pytest

import needle_regrasp as nr

# The start of generate_problems(scene, 1, seed=1)'s problem 1: PSM1 holds grasp 4 at these
# joints, both ends of the needle in both views (the slide is seen only at the ends).
JOINTS = [0.04621543230594405, -0.16702511411355625, 0.13265931955470223, -2.9615787387981047,
          -1.3296535714915432, 0.8700159845376618]
GRASP = 4


def test_a_grasp_offset_in_the_pictures_is_what_the_tracker_estimates(scene):
    # Tolerances: a pixel is about 0.2 mm at the needle; the tracker's errors on --tracking are
    # 0.3 mm along the wire and 1 deg about it at the median.
    state = nr.State(arm=1, grasp=GRASP, joints=JOINTS, grasp_offset=(0.7, 3.0))
    assert state.grasp_offset == (0.7, 3.0)
    left, right = nr.render_stereo(scene, state, size=(640, 480), noise=2.0, seed=3)
    assert left.shape == right.shape == (480, 640, 3) and left.dtype == np.uint8
    assert not np.array_equal(left, right)  # two cameras 5 mm apart
    e = nr.estimate_grasp(scene, left, right, arm=1, joints=nr.joints_of(scene, state), grasp=GRASP)
    assert e["seen"], e["why_not"]
    assert e["slide_mm"] == pytest.approx(0.7, abs=0.3)
    assert e["roll_deg"] == pytest.approx(3.0, abs=1.5)
    assert e["residual_px"] < 1.5 and e["time_s"] > 0
    assert isinstance(e["slide_decided"], bool) and isinstance(e["roll_decided"], bool)
    pos, quat = e["needle"]
    assert np.asarray(pos).shape == (3,) and np.linalg.norm(quat) == pytest.approx(1.0)


def test_joints_of_a_needle_pose_hold_it_with_the_offset_grasp(scene):
    needle = ([0.0, 0.0, 0.02], [0.7245, -0.5455, 0.4068, -0.1094])
    plain = nr.joints_of(scene, nr.State(arm=2, grasp=0, needle=needle))
    moved = nr.joints_of(scene, nr.State(arm=2, grasp=0, needle=needle, grasp_offset=(1.0, 0.0)))
    assert plain.shape == moved.shape == (6,) and plain.dtype == np.float64
    assert np.abs(moved - plain).max() > 1e-4  # the tool tip moves along the wire


def test_pictures_of_nothing_are_refused_and_bad_pictures_are_input_errors(scene):
    state = nr.State(arm=1, grasp=GRASP, joints=JOINTS)
    left, right = nr.render_stereo(scene, state, size=(320, 240), seed=1)
    tissue = np.zeros_like(left)
    tissue[:] = (190, 110, 100)
    e = nr.estimate_grasp(scene, tissue, tissue, arm=1, joints=JOINTS, grasp=GRASP)
    assert not e["seen"] and e["why_not"]
    with pytest.raises(nr.InputError, match="right"):
        nr.estimate_grasp(scene, left, right[:100], arm=1, joints=JOINTS, grasp=GRASP)
    with pytest.raises(nr.InputError, match="left"):
        nr.estimate_grasp(scene, left[:, :, 0], right, arm=1, joints=JOINTS, grasp=GRASP)
    with pytest.raises(nr.InputError, match="grasp_offset"):
        nr.State(arm=1, grasp=GRASP, joints=JOINTS, grasp_offset=(9.0, 0.0))
    with pytest.raises(nr.InputError, match="noise"):
        nr.render_stereo(scene, state, noise=-1)


def test_execute_under_noise_is_observed_by_the_camera(paper, paper_plan):
    rep = nr.execute(paper, paper_plan, grasp_noise=(0.5, 2.5), noise_seed=1)
    u = rep.to_dict()["uncertainty"]
    assert u["observer"] == "camera" and u["observations"]
    assert any(o["seen"] for o in u["observations"])
    oracle = nr.execute(paper, paper_plan, grasp_noise=(0.5, 2.5), noise_seed=1, observer="oracle")
    assert oracle.to_dict()["uncertainty"]["observer"] == "oracle"
    assert "uncertainty" not in nr.execute(paper, paper_plan).to_dict()


@pytest.mark.parametrize("kwargs, name", [
    ({"grasp_noise": (0.5, 2.5), "observer": "nobody"}, "observer"),
    ({"grasp_noise": (0.5, 2.5), "camera_noise": -1.0}, "camera_noise"),
    ({"grasp_noise": (0.5, 2.5), "camera_size": (0, 0)}, "camera_size"),
    ({"observer": "camera"}, "observer"),
])
def test_bad_noise_arguments_are_input_errors_naming_them(paper, paper_plan, kwargs, name):
    with pytest.raises(nr.InputError, match=name):
        nr.execute(paper, paper_plan, **kwargs)
