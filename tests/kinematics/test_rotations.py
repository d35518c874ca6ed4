"""Orientation conversions and poses (lite6cli.kinematics.rotations), docs/KINEMATICS.md §1.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lite6cli import kinematics as k

from .reference import PI, Rx, Ry, Rz, angle, pose_T, rot_angle, rpy_R

# --------------------------------------------------------------------------
# orientation conversions


@settings(max_examples=300, deadline=None)
@given(angle, st.floats(-PI / 2, PI / 2), angle)
def test_rpy_matrix_roundtrip(roll, pitch, yaw):
    R = k.rpy_to_matrix(roll, pitch, yaw)
    assert np.allclose(R, rpy_R(roll, pitch, yaw), atol=1e-15)
    r2, p2, y2 = k.matrix_to_rpy(R)
    assert -PI <= r2 <= PI and -PI / 2 <= p2 <= PI / 2 and -PI <= y2 <= PI
    assert rot_angle(rpy_R(r2, p2, y2), R) < 1e-12


def test_matrix_to_rpy_regular_values():
    assert np.allclose(k.matrix_to_rpy(rpy_R(0.3, -0.4, 2.0)), (0.3, -0.4, 2.0), atol=1e-14)
    assert np.allclose(k.matrix_to_rpy(rpy_R(-2.9, 1.2, -3.0)), (-2.9, 1.2, -3.0), atol=1e-14)


def test_gimbal_lock_rule():
    r, p, y = k.matrix_to_rpy(rpy_R(0.3, PI / 2, 0.5))
    assert (r, p) == (0.0, pytest.approx(PI / 2, abs=1e-15))
    assert y == pytest.approx(0.2, abs=1e-12)  # only yaw - roll is defined
    r, p, y = k.matrix_to_rpy(rpy_R(0.3, -PI / 2, 0.5))
    assert (r, p) == (0.0, pytest.approx(-PI / 2, abs=1e-15))
    assert y == pytest.approx(0.8, abs=1e-12)  # yaw + roll
    for eps in (1e-6, 1e-9, 1e-11):  # near the lock the reconstruction stays exact
        R = rpy_R(1.0, PI / 2 - eps, -2.0)
        assert rot_angle(rpy_R(*k.matrix_to_rpy(R)), R) < 1e-13


def test_axis_angle_known_values():
    assert np.allclose(k.axis_angle_to_matrix(0, 0, PI / 2), Rz(PI / 2), atol=1e-15)
    assert np.allclose(k.axis_angle_to_matrix(PI, 0, 0), np.diag([1.0, -1.0, -1.0]), atol=1e-15)
    assert np.allclose(k.axis_angle_to_matrix(0, 0, 0), np.eye(3))
    rv = k.rpy_to_axis_angle(PI, 0, 0)
    assert abs(abs(rv[0]) - PI) < 1e-12 and abs(rv[1]) < 1e-12 and abs(rv[2]) < 1e-12
    assert np.allclose(k.axis_angle_to_rpy(0, 0, 0.5), (0, 0, 0.5), atol=1e-15)
    assert np.allclose(k.matrix_to_axis_angle(Ry(-0.7)), (0, -0.7, 0), atol=1e-15)
    assert np.allclose(k.matrix_to_axis_angle(np.eye(3)), (0, 0, 0))


def rodrigues(v):
    th = float(np.linalg.norm(v))
    if th == 0:
        return np.eye(3)
    x, y, z = np.asarray(v) / th
    K = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    return np.eye(3) + math.sin(th) * K + (1 - math.cos(th)) * (K @ K)


@settings(max_examples=300, deadline=None)
@given(st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1)),
       st.one_of(st.floats(0, PI), st.floats(PI - 1e-7, PI), st.floats(0, 1e-7)))
def test_axis_angle_roundtrip(direction, theta):
    d = np.array(direction)
    if np.linalg.norm(d) < 1e-3:
        d = np.array([0.0, 0.0, 1.0])
    v = d / np.linalg.norm(d) * theta
    R = k.axis_angle_to_matrix(*v)
    assert np.allclose(R, rodrigues(v), atol=1e-14)
    back = np.array(k.matrix_to_axis_angle(R))
    assert np.linalg.norm(back) <= PI + 1e-12
    assert rot_angle(rodrigues(back), R) < 1e-12
    if theta < PI - 1e-6:
        assert np.allclose(back, v, atol=1e-9)
    rpy = k.axis_angle_to_rpy(*v)
    assert rot_angle(rpy_R(*rpy), R) < 1e-12
    assert rot_angle(rodrigues(k.rpy_to_axis_angle(*rpy)), R) < 1e-12


def test_quaternion_helpers():
    q = k.matrix_to_quat(Rz(0.8))
    assert np.allclose(q, (math.cos(0.4), 0, 0, math.sin(0.4)), atol=1e-15)
    assert np.allclose(k.quat_to_matrix(q), Rz(0.8), atol=1e-15)
    mid = k.quat_slerp(k.matrix_to_quat(Rz(0.2)), k.matrix_to_quat(Rz(1.0)), 0.25)
    assert np.allclose(k.quat_to_matrix(mid), Rz(0.4), atol=1e-14)
    # shorter arc: yaw 170 deg to -170 deg passes through 180, not 0
    a, b = k.matrix_to_quat(Rz(math.radians(170))), k.matrix_to_quat(Rz(math.radians(-170)))
    mid = k.quat_slerp(a, b, 0.5)
    assert rot_angle(k.quat_to_matrix(mid), Rz(PI)) < 1e-12


def test_rotation_angle():
    assert k.rotation_angle(Rz(0.3), Rz(0.3)) == 0.0
    assert k.rotation_angle(Rz(1e-10), np.eye(3)) == pytest.approx(1e-10, rel=1e-6)
    assert k.rotation_angle(Rx(PI), np.eye(3)) == pytest.approx(PI)
    assert k.rotation_angle(Ry(0.5) @ Rx(0.2), Ry(0.5)) == pytest.approx(0.2)


def test_pose_matrix_roundtrip():
    pose = (12.0, -30.5, 400.0, 0.3, -1.1, 2.5)
    T = k.pose_to_matrix(pose)
    assert np.allclose(T, pose_T(pose), atol=1e-15)
    assert np.allclose(k.matrix_to_pose(T), pose, atol=1e-12)
    with pytest.raises(ValueError):
        k.matrix_to_pose(np.eye(3))
