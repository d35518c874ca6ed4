"""Motion profiles (lite6cli.kinematics.profiles): trapezoids, joint moves, straight lines,
docs/KINEMATICS.md §7.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lite6cli import kinematics as k

from .reference import PI, assert_same_pose, pose_T, rot_angle, rpy_R

# --------------------------------------------------------------------------
# motion: trapezoid


@pytest.mark.parametrize(
    ("d", "v", "a", "expected"),
    [
        (10.0, 2.0, 1.0, 10 / 2 + 2 / 1),  # cruise reached
        (4.0, 2.0, 1.0, 4.0),  # exactly touches vmax: both formulas agree
        (1.0, 2.0, 1.0, 2.0),  # triangle: 2 * sqrt(1/1)
        (0.5, 100.0, 2000.0, 2 * math.sqrt(0.5 / 2000)),
        (300.0, 100.0, 2000.0, 3.0 + 0.05),
        (-10.0, 2.0, 1.0, 7.0),
        (0.0, 1.0, 1.0, 0.0),
    ],
)
def test_trapezoid_duration_values(d, v, a, expected):
    assert k.trapezoid_duration(d, v, a) == pytest.approx(expected, rel=1e-12, abs=1e-15)


def profile_samples(prof, n=4001):
    t = np.linspace(0, prof.duration, n)
    x = np.array([prof.position(ti) for ti in t])
    return t, x


@settings(max_examples=200, deadline=None)
@given(st.floats(1e-3, 1e4), st.floats(1e-2, 1e3), st.floats(1e-2, 1e5))
def test_trapezoid_profile_properties(d, v, a):
    prof = k.Trapezoid(d, v, a)
    T = prof.duration
    expected = d / v + v / a if d >= v * v / a else 2 * math.sqrt(d / a)
    assert T == pytest.approx(expected, rel=1e-9)
    assert prof.position(0.0) == 0.0
    assert prof.position(T) == d and prof.position(T + 1.0) == d
    assert prof.position(T / 2) == pytest.approx(d / 2, rel=1e-9)
    assert prof.v_peak <= v * (1 + 1e-12)
    if d < v * v / a:
        assert prof.v_peak == pytest.approx(math.sqrt(a * d), rel=1e-9)
        assert prof.t_cruise == 0.0
    t, x = profile_samples(prof, 801)
    assert np.all(np.diff(x) >= -1e-9 * d)
    dt = t[1] - t[0]
    speeds = np.diff(x) / dt
    assert speeds.max() <= v * (1 + 1e-6)
    vel = np.array([prof.velocity(ti) for ti in t])
    assert vel.max() <= v * (1 + 1e-12) and vel.min() >= 0
    assert np.all(np.abs(np.diff(vel)) <= a * dt * (1 + 1e-6) + 1e-12)


def test_trapezoid_negative_and_shape():
    prof = k.Trapezoid(-10.0, 2.0, 1.0)
    assert prof.t_acc == pytest.approx(2.0) and prof.t_cruise == pytest.approx(3.0)
    assert prof.position(1.0) == pytest.approx(-0.5)  # -a t^2 / 2
    assert prof.position(3.0) == pytest.approx(-(2.0 + 2.0))  # accel 2 + cruise 1 s
    assert prof.velocity(3.0) == pytest.approx(-2.0)
    assert prof.position(6.0) == pytest.approx(-(10 - 0.5))
    assert prof.position(7.0) == -10.0


def test_trapezoid_rejects_bad_limits():
    for v, a in [(0.0, 1.0), (1.0, 0.0), (-1.0, 1.0)]:
        with pytest.raises(ValueError):
            k.Trapezoid(1.0, v, a)


# --------------------------------------------------------------------------
# motion: synchronised joint moves


def test_joint_move_synchronised():
    start = np.array([0.0, 0.1, 0.5, -1.0, 0.3, 2.0])
    goal = np.array([1.5, -0.3, 0.5, 0.0, 0.9, -1.0])
    vmax, amax = 1.0, 4.0
    mv = k.JointMove(start, goal, vmax, amax)
    delta = goal - start
    lead = np.max(np.abs(delta))  # 3.0 (J6)
    # closed form of §7: v_s = v/|d|max, a_s = a/|d|max
    v_s, a_s = vmax / lead, amax / lead
    assert 1 >= v_s**2 / a_s
    assert mv.duration == pytest.approx(1 / v_s + v_s / a_s, rel=1e-12)
    assert mv.duration == pytest.approx(k.trapezoid_duration(lead, vmax, amax), rel=1e-12)
    moving = delta != 0
    T = mv.duration
    for t in np.linspace(0.0, T, 57):
        q = mv.at(t)
        frac = (q[moving] - start[moving]) / delta[moving]
        assert np.allclose(frac, frac[0], atol=1e-12)  # straight line in joint space
        assert q[~moving] == pytest.approx(start[~moving])
        vel = mv.velocity(t)
        assert np.all(np.abs(vel) <= vmax * (1 + 1e-12))
    assert np.allclose(mv.at(T), goal, atol=0)
    assert np.allclose(mv.at(T + 5), goal, atol=0)
    before = mv.at(T - 1e-3)
    assert np.all(np.abs(before[moving] - goal[moving]) > 0)  # nobody arrives early
    assert np.allclose(mv.at(0.0), start)
    # the lead joint actually reaches the speed limit
    assert np.max(np.abs(mv.velocity(T / 2))) == pytest.approx(vmax, rel=1e-12)


def test_joint_move_triangle_and_speed_cap():
    start, goal = np.zeros(6), np.array([0.1, 0.05, 0, 0, 0, 0])
    mv = k.JointMove(start, goal, 3.0, 1.0)
    v_s, a_s = 3.0 / 0.1, 1.0 / 0.1
    assert v_s**2 / a_s > 1
    assert mv.duration == pytest.approx(2 * math.sqrt(1 / a_s), rel=1e-12)
    assert np.max(np.abs(mv.velocity(mv.duration / 2))) == pytest.approx(0.1 * math.sqrt(a_s))
    long_goal = np.array([6.0, 0, 0, 0, 0, 0])
    capped = k.JointMove(start, long_goal, 10.0, 20.0)
    assert capped.duration == pytest.approx(k.trapezoid_duration(6.0, PI, 20.0))
    uncapped = k.JointMove(start, long_goal, 10.0, 20.0, speed_cap=math.inf)
    assert uncapped.duration < capped.duration


def test_joint_move_per_joint_limits_pick_the_leader():
    start = np.zeros(6)
    goal = np.array([2.0, 1.0, 0, 0, 0, 0])
    mv = k.JointMove(start, goal, [2.0, 0.25, 1, 1, 1, 1], 10.0)
    # J2 is the bottleneck: 1 rad at 0.25 rad/s vs 2 rad at 2 rad/s
    assert mv.duration == pytest.approx(k.trapezoid_duration(1.0, 0.25, 10.0 * 0.5), rel=1e-12)
    assert np.max(np.abs(mv.velocity(mv.duration / 2))[1]) == pytest.approx(0.25)


def test_joint_move_no_motion():
    mv = k.JointMove([0.1] * 6, [0.1] * 6, 1.0, 1.0)
    assert mv.duration == 0.0
    assert np.allclose(mv.at(0.0), [0.1] * 6)
    assert np.allclose(mv.at(1.0), [0.1] * 6)


# --------------------------------------------------------------------------
# motion: straight-line Cartesian moves


def test_cartesian_line_stays_on_line_and_slerps():
    a = np.array([250.0, -100.0, 150.0, PI, 0.0, -0.5])
    b = np.array([300.0, 120.0, 260.0, 2.8, 0.4, 0.7])
    line = k.CartesianLine(a, b)
    Ra, Rb = rpy_R(*a[3:]), rpy_R(*b[3:])
    theta = rot_angle(Rb, Ra)
    assert line.angle == pytest.approx(theta, abs=1e-12)
    assert line.length == pytest.approx(float(np.linalg.norm(b[:3] - a[:3])))
    u = (b[:3] - a[:3]) / np.linalg.norm(b[:3] - a[:3])
    for s in np.linspace(0, 1, 41):
        p = line.pose_at(s)
        off = p[:3] - a[:3]
        assert np.linalg.norm(off - np.dot(off, u) * u) < 1e-9  # on the line
        assert np.dot(off, u) == pytest.approx(s * line.length, abs=1e-9)
        R = rpy_R(*p[3:])
        assert rot_angle(R, Ra) == pytest.approx(s * theta, abs=1e-9)
        assert rot_angle(Rb, R) == pytest.approx((1 - s) * theta, abs=1e-9)
        assert_same_pose(line.matrix_at(s), pose_T(p), 1e-9, 1e-12)
    assert_same_pose(pose_T(line.pose_at(0)), pose_T(a), 1e-12, 1e-12)
    assert_same_pose(pose_T(line.pose_at(1)), pose_T(b), 1e-12, 1e-12)
    assert np.allclose(line.pose_at(2.0), line.pose_at(1.0))  # clamped


@pytest.mark.parametrize("theta", [0.2, 1e-3, 1e-6])
def test_cartesian_line_small_rotation_is_uniform(theta):
    a = (300.0, 0.0, 200.0, PI, 0.0, 0.3)
    b = (300.0, 0.0, 200.0, PI, 0.0, 0.3 + theta)
    line = k.CartesianLine(a, b)
    for s in (0.1, 0.25, 0.5, 0.9):
        R = rpy_R(*line.pose_at(s)[3:])
        assert rot_angle(R, rpy_R(*a[3:])) == pytest.approx(s * theta, rel=1e-7, abs=1e-13)


def test_cartesian_line_shorter_arc():
    a = (300, 0, 200, PI, 0, math.radians(170))
    b = (300, 0, 200, PI, 0, math.radians(-170))
    line = k.CartesianLine(a, b)
    assert line.angle == pytest.approx(math.radians(20))
    mid = line.pose_at(0.5)
    assert rot_angle(rpy_R(*mid[3:]), rpy_R(PI, 0, PI)) < 1e-12


def test_line_move_durations():
    a = (250.0, 0.0, 200.0, PI, 0.0, 0.0)
    b = (250.0, 100.0, 200.0, PI, 0.0, 0.0)
    mv = k.LineMove(a, b, speed=50.0, acc=1000.0)
    assert mv.duration == pytest.approx(k.trapezoid_duration(100.0, 50.0, 1000.0), rel=1e-12)
    fast = k.LineMove(a, b, speed=2000.0, acc=50000.0)  # capped at 500 mm/s
    assert fast.duration == pytest.approx(100.0 / 500.0 + 500.0 / 50000.0, rel=1e-12)
    assert fast.duration > k.trapezoid_duration(100.0, 2000.0, 50000.0)
    # rotation-dominated: 1 mm and 1 rad
    c = (250.0, 1.0, 200.0, PI, 0.0, 1.0)
    rot = k.LineMove(a, c, speed=100.0, acc=1000.0)
    v_s, a_s = min(100.0 / 1.0, k.MAX_JOINT_SPEED / 1.0), min(1000.0, k.MAX_JOINT_ACC / 1.0)
    assert rot.duration == pytest.approx(1 / v_s + v_s / a_s, rel=1e-9)
    assert rot.duration > k.trapezoid_duration(1.0, 100.0, 1000.0)
    still = k.LineMove(a, a, speed=100.0, acc=1000.0)
    assert still.duration == 0.0
    assert np.allclose(mv.pose_at_time(0.0)[:3], a[:3])
    assert np.allclose(mv.pose_at_time(mv.duration)[:3], b[:3])
    assert mv.pose_at_time(mv.duration / 2)[1] == pytest.approx(50.0)


def test_line_move_tracked_by_seeded_ik():
    """§7 steps 1-4: IK each tick seeded with the previous joints."""
    q0 = np.array(k.ik((200, -150, 250, PI, 0, -0.3)))
    start = k.fk(q0)
    goal = (320.0, 120.0, 180.0, 2.9, 0.3, 0.4)
    mv = k.LineMove(start, goal, speed=200.0, acc=2000.0)
    dt = 0.01
    q = q0
    ticks = int(math.ceil(mv.duration / dt))
    for i in range(1, ticks + 1):
        t = min(i * dt, mv.duration)
        s = mv.fraction(t)
        nxt = mv.line.ik_at(s, reference=q)
        assert nxt is not None
        assert k.joint_step_ok(q, nxt, dt)
        assert_same_pose(k.fk_matrix(nxt), mv.line.matrix_at(s))
        q = nxt
    assert_same_pose(k.fk_matrix(q), pose_T(goal))


def test_line_through_unreachable_region_fails():
    a = (300.0, 0.0, 200.0, PI, 0.0, 0.0)
    b = (700.0, 0.0, 200.0, PI, 0.0, 0.0)  # beyond reach
    line = k.CartesianLine(a, b)
    q = k.ik(a)
    assert line.ik_at(0.0, q) is not None
    assert line.ik_at(1.0, q) is None
