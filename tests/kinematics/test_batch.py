"""kinematics.batch: the per-tick FK and IK of a whole stretch at once, as the scalar functions give them."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lite6cli.kinematics import arm, batch, rotations
from lite6cli.kinematics.profiles import CartesianLine, LineMove

OFFSETS = [None, (10.0, -5.0, 60.0, 0.1, -0.2, 0.3)]


def _sequential(line: CartesianLine, s: np.ndarray, start, offset, limits=arm.JOINT_LIMITS) -> list:
    """What the simulator does: each tick's IK seeded with the tick before, until one has none."""
    out, prev = [], start
    for f in s:
        q = line.ik_at(float(f), prev, offset, limits)
        if q is None:
            break
        out.append(q)
        prev = q
    return out


@pytest.mark.parametrize("offset", OFFSETS)
def test_ik_path_is_the_tick_by_tick_ik(offset):
    start_pose, goal = [250, -50, 200, math.pi, 0, 0], [350, 60, 150, math.pi - 0.3, 0.2, 1.0]
    start = arm.ik(start_pose, reference=[0] * 6, tcp_offset=offset)
    move = LineMove(start_pose, goal, 200, 2000)
    t = np.arange(1, int(move.duration / 0.004)) * 0.004
    s = batch.positions(move.profile, t)
    assert s.tolist() == [move.fraction(x) for x in t]  # the same path parameter, exactly
    q = batch.ik_path(*batch.line_frames(move.line, s), start, offset, arm.JOINT_LIMITS)
    expected = _sequential(move.line, s, start, offset)
    assert len(q) == len(expected) == len(s)
    assert np.abs(q - np.array(expected)).max() < 1e-12


def test_ik_path_stops_before_the_first_tick_out_of_reach():
    line = CartesianLine([250, 0, 200, math.pi, 0, 0], [700, 0, 200, math.pi, 0, 0])  # reach ends ~ 500
    s = np.linspace(0.001, 1.0, 400)
    start = arm.ik([250, 0, 200, math.pi, 0, 0], reference=[0] * 6)
    q = batch.ik_path(*batch.line_frames(line, s), start, None, arm.JOINT_LIMITS)
    expected = _sequential(line, s, start, None)
    assert 0 < len(q) == len(expected) < len(s)
    assert np.abs(q - np.array(expected)).max() < 1e-12


def test_ik_path_keeps_the_wrap_nearest_the_tick_before():
    """J6 turning across +-180 deg stays continuous, as the seeded scalar IK keeps it."""
    line = CartesianLine([250, 0, 200, math.pi, 0, 2.8], [250, 0, 200, math.pi, 0, -2.8])  # the short way
    s = np.linspace(0.01, 1.0, 100)
    start = arm.ik([250, 0, 200, math.pi, 0, 2.8], reference=[0] * 6)
    q = batch.ik_path(*batch.line_frames(line, s), start, None, arm.JOINT_LIMITS)
    assert np.abs(np.diff(q[:, 5])).max() < 0.01
    assert np.abs(q - np.array(_sequential(line, s, start, None))).max() < 1e-12


@pytest.mark.parametrize("offset", OFFSETS)
def test_fk_many_and_poses_are_fk_row_by_row(offset):
    q = np.random.default_rng(7).uniform(-2.5, 2.5, size=(200, 6))
    got = batch.poses(*batch.fk_many(q, offset))
    expected = np.array([arm.fk(row, offset) for row in q])
    assert np.abs(got - expected).max() < 1e-9


def test_poses_at_gimbal_lock_follow_the_controllers_rule():
    R = np.array([rotations._rpy9(0.3, pitch, 0.2) for pitch in (math.pi / 2, -math.pi / 2, 0.4)])
    got = batch.poses(R, np.zeros((3, 3)))
    assert np.abs(got[:, 3:] - [rotations._rpy_of9(row) for row in R]).max() < 1e-12
    assert got[0, 3] == got[1, 3] == 0.0  # roll 0, the rest in yaw
