"""The simulator computes TCP and user-frame calibrations from taught poses (registers 111-114,
docs/PROTOCOL.md §6.16): poses made from a known tool or frame give that tool or frame back."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lite6cli.kinematics.rotations import matrix_to_rpy, rpy_to_matrix

from .wire import DEG, Wire

# the tool tilted four ways around its tip (roll, pitch, yaw in degrees)
TILTS = [(180, 0, 0), (160, 0, 10), (180, 20, -20), (170, -15, 30)]


def flange_poses(tool, tip, tilts=TILTS):
    """Wire poses (mm, rad) of the flange that put `tool` (flange frame, mm) on `tip` (base, mm)."""
    out = []
    for tilt in tilts:
        R = rpy_to_matrix(*[a * DEG for a in tilt])
        p = np.asarray(tip, float) - R @ np.asarray(tool, float)
        out.append([*map(float, p), *(a * DEG for a in tilt)])
    return out


def taught(w: Wire, poses):
    """Move the simulated arm to each pose (no TCP offset) and read back what it reports, as a
    capture does: the poses then carry the simulator's kinematics round trip."""
    out = []
    for pose in poses:
        joints = w("get_ik", pose=pose, limited=0)["joints"]
        rsp = w.raw("move_joint", {"joints": list(joints), "speed": 1.0, "acc": 10.0, "mvtime": 0.0})
        assert not rsp.has_error and not rsp.has_warning, rsp
        w.settle()
        out.append((list(w("get_tcp_pose")["pose"]), list(w.ctl.s.joints)))
    return out


@pytest.mark.parametrize("tool,tip", [((0, 0, 60), (250, 0, 100)), ((12, -8, 95), (230, 40, 60)),
                                      ((35, 5, 40), (260, -30, 120))])
def test_four_taught_poses_give_the_tool_within_a_tenth_of_a_mm(tool, tip):
    w = Wire.at_work_pose()
    captured = taught(w, flange_poses(tool, tip))
    four = [v for pose, _ in captured for v in pose]
    rsp = w.raw("cali_tcp_pose", {"four_poses": four})
    assert not rsp.has_warning and not rsp.has_error
    assert np.allclose(rsp.params["tcp_xyz"], tool, atol=0.1), rsp.params
    # with it set as the TCP offset, each of the four joint positions reports the tip
    w("set_tcp_offset", offset=[*rsp.params["tcp_xyz"], 0, 0, 0])
    w("set_state", state=0)
    for _, joints in captured:
        w.raw("move_joint", {"joints": [*joints, 0.0], "speed": 1.0, "acc": 10.0, "mvtime": 0.0})
        w.settle()
        assert np.allclose(w("get_tcp_pose")["pose"][:3], tip, atol=0.1)


def test_poses_alike_get_a_parameter_warning_and_no_answer():
    w = Wire()
    same = flange_poses((0, 0, 60), (250, 0, 100), [(180, 0, 0), (180, 0, 0), (180, 0.5, 0), (180, 0, 0)])
    rsp = w.raw("cali_tcp_pose", {"four_poses": [v for p in same for v in p]})
    assert rsp.has_warning and w("get_error")["warn_code"] == 12
    assert list(rsp.params["tcp_xyz"]) == [0.0, 0.0, 0.0]


def test_the_tool_orientation_is_the_tools_rotation_in_the_flange():
    w = Wire()
    flange = [170 * DEG, 10 * DEG, 30 * DEG]
    tool_in_flange = rpy_to_matrix(0.1, -0.2, 0.7)
    tool = matrix_to_rpy(rpy_to_matrix(*flange) @ tool_in_flange)
    got = w("cali_tcp_orient", rpy_be_rpy_bt=[*flange, *tool])["rpy"]
    assert np.allclose(rpy_to_matrix(*got), tool_in_flange, atol=1e-5)


def frame_points(origin, rpy_deg):
    """Origin, a point 100 mm along +x and one in the xy-plane (20 x, 80 y) of a frame in the base."""
    R = rpy_to_matrix(*[a * DEG for a in rpy_deg])
    o = np.asarray(origin, float)
    pts = [o, o + R @ [100, 0, 0], o + R @ [20, 80, 0]]
    return [[*map(float, p), math.pi, 0.0, 0.0] for p in pts], R


@pytest.mark.parametrize("origin,rpy", [((300, -100, 50), (0, 0, 0)), ((250, 80, 20), (0, 0, 35)),
                                        ((200, 50, 100), (10, -5, 120))])
@pytest.mark.parametrize("trust", [0, 1])
def test_three_points_give_the_frame_as_a_world_offset(origin, rpy, trust):
    w = Wire()
    points, R = frame_points(origin, rpy)
    if trust == 1:  # trusting y: the third point is on the y axis itself
        points[2][:3] = list(np.asarray(origin, float) + R @ [0, 80, 0])
    rpy_ub = w("cali_wrld_orient", three_poses=[v for p in points for v in p], mode=0, trust_ind=trust)["rpy"]
    assert np.allclose(rpy_to_matrix(*rpy_ub), R.T, atol=1e-5)
    xyz = w("cali_wrld_pose", rpy_ub_pos_b_uorg=[*rpy_ub, *origin])["xyz"]
    w("set_world_offset", offset=[*xyz, *rpy_ub])
    # the simulator's own user frame now has the taught origin at 0 and +x along the second point
    assert np.allclose(w.ctl.to_user(points[0])[:3], [0, 0, 0], atol=0.05)
    assert np.allclose(w.ctl.to_user(points[1])[:3], [100, 0, 0], atol=0.05)
    assert np.allclose(w.ctl.to_user(points[2])[:3], [0 if trust else 20, 80, 0], atol=0.05)


@pytest.mark.parametrize("params", [
    {"three_poses": [300, 0, 50, 0, 0, 0] * 3, "mode": 0, "trust_ind": 0},  # one point three times
    {"three_poses": [300, 0, 50, 0, 0, 0, 400, 0, 50, 0, 0, 0, 500, 0, 50, 0, 0, 0], "mode": 0,
     "trust_ind": 0},  # on one line
    {"three_poses": [300, 0, 50, 0, 0, 0, 400, 0, 50, 0, 0, 0, 300, 80, 50, 0, 0, 0], "mode": 1,
     "trust_ind": 0},  # a mode the simulator does not know
])
def test_a_user_frame_that_is_not_determined_gets_a_parameter_warning(params):
    w = Wire()
    rsp = w.raw("cali_wrld_orient", params)
    assert rsp.has_warning and w("get_error")["warn_code"] == 12
