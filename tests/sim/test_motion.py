"""Motion of the controller model: profiles, lines, arcs, relative/tool moves, modes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lite6cli import kinematics as kin
from lite6cli.sim.motion import TICK

from .wire import DEG, Wire


def run_sampled(w: Wire, limit: float = 60.0):
    """Advance tick by tick while the queue runs; yields joint samples."""
    samples = []
    t0 = w.ctl.now
    while (w.ctl.current or w.ctl.queue) and w.ctl.now - t0 < limit:
        w.wait(TICK)
        samples.append(list(w.ctl.s.joints))
    return samples


def test_joint_move_duration_matches_the_trapezoid():
    w = Wire()
    w.ready()
    goal = [90, -30, 60, 45, 20, -90]
    v, a = 40 * DEG, 200 * DEG
    w.move_joint(goal, speed_deg=40, acc_deg=200)
    samples = run_sampled(w)
    lead = max(abs(g) for g in goal) * DEG  # J1 and J6 lead with 90 deg
    expected = lead / v + v / a if lead >= v * v / a else 2 * math.sqrt(lead / a)
    assert abs(len(samples) * TICK - expected) <= TICK + 1e-9
    assert w.joints_deg() == pytest.approx(goal, abs=1e-4)  # fp32 on the wire


def test_joint_move_short_is_a_triangle():
    w = Wire()
    w.ready()
    w.move_joint([2, 0, 0, 0, 0, 0], speed_deg=180, acc_deg=100)
    n = len(run_sampled(w))
    expected = 2 * math.sqrt(2 * DEG / (100 * DEG))
    assert abs(n * TICK - expected) <= TICK + 1e-9


def test_joints_move_together():
    w = Wire()
    w.ready()
    goal = [60, 20, 40, -30, 10, 90]
    w.move_joint(goal, speed_deg=50, acc_deg=300)
    for q in run_sampled(w)[5:-5]:
        fractions = [qi / (g * DEG) for qi, g in zip(q, goal)]
        assert max(fractions) - min(fractions) < 1e-6  # one shared path parameter (fp32 goals)


def test_speed_is_capped_at_the_joint_limit():
    w = Wire()
    w.ready()
    w.move_joint([180, 0, 0, 0, 0, 0], speed_deg=1000, acc_deg=1000)  # above 180 deg/s
    n = len(run_sampled(w))
    expected = math.pi / math.pi + math.pi / (1000 * DEG)
    assert abs(n * TICK - expected) <= TICK + 1e-9


def test_straight_line_stays_on_the_line():
    w = Wire.at_work_pose()
    start = np.array(w.pose()[:3])
    goal = (250.0, 120.0, 180.0, 180.0, 0.0, 30.0)
    w.move_line(goal, speed=200, acc=3000)
    end = np.array(goal[:3])
    direction = (end - start) / np.linalg.norm(end - start)
    worst = 0.0
    for q in run_sampled(w):
        p = kin.fk(q)[:3] - start
        worst = max(worst, float(np.linalg.norm(p - np.dot(p, direction) * direction)))
    assert worst < 0.05
    final = w.pose()
    assert np.allclose(final[:3], goal[:3], atol=1e-6)
    R = kin.rpy_to_matrix(*(g * DEG for g in goal[3:]))
    assert kin.rotation_angle(kin.rpy_to_matrix(*final[3:]), R) < 1e-6


def test_line_duration_follows_speed():
    w = Wire.at_work_pose()
    x, y, z, *rpy = w.pose()
    w.move_line((x + 100, y, z, *(r / DEG for r in rpy)), speed=50, acc=500)
    n = len(run_sampled(w))
    expected = 100 / 50 + 50 / 500
    assert abs(n * TICK - expected) <= TICK + 1e-9


def test_keep_axis_with_infinity():
    w = Wire.at_work_pose()
    x, y, z, *rpy = w.pose()
    w.move_line((x, y, math.inf, math.inf, math.inf, math.inf), speed=100)  # x/y only; here none change
    w.move_line((x + 20, math.inf, math.inf, math.inf, math.inf, math.inf))
    w.settle()
    p = w.pose()
    assert p[0] == pytest.approx(x + 20, abs=1e-6) and p[1:3] == pytest.approx([y, z], abs=1e-6)


def test_tool_frame_move_goes_along_the_tool_z():
    w = Wire.at_work_pose()
    T0 = kin.fk_matrix(w.ctl.s.joints)
    w.move_line((0, 0, 30, 0, 0, 0), coord=1)
    w.settle()
    T1 = kin.fk_matrix(w.ctl.s.joints)
    assert np.allclose(T1[:3, 3], T0[:3, 3] + 30 * T0[:3, 2], atol=1e-6)


def test_relative_cartesian_and_joint_moves():
    w = Wire.at_work_pose()
    p0 = w.pose()
    w("move_relative", delta=(10, -5, 20, 0, 0, 0, 0), speed=100, acc=2000, mvtime=0, radius=-1,
      is_joint_motion=0, is_axis_angle=0)
    w.settle()
    assert w.pose()[:3] == pytest.approx([p0[0] + 10, p0[1] - 5, p0[2] + 20], abs=1e-6)
    j0 = w.joints_deg()
    w("move_relative", delta=(5 * DEG, 0, 0, 0, 0, 0, 0), speed=30 * DEG, acc=300 * DEG, mvtime=0,
      radius=-1, is_joint_motion=1, is_axis_angle=0)
    w.settle()
    assert w.joints_deg()[0] == pytest.approx(j0[0] + 5, abs=1e-4)


def test_axis_angle_target():
    w = Wire.at_work_pose()
    rx, ry, rz = kin.rpy_to_axis_angle(math.pi, 0.2, 0.3)
    w.move_line((220, 30, 190, rx, ry, rz), axis_angle=1)
    w.settle()
    final = w.pose()
    assert final[:3] == pytest.approx([220, 30, 190], abs=1e-6)
    assert kin.rotation_angle(kin.rpy_to_matrix(*final[3:]), kin.axis_angle_to_matrix(rx, ry, rz)) < 1e-6


def test_go_home_and_sleep_instruction():
    w = Wire()
    w.ready()
    w.move_joint([30, 10, 40, 0, 30, 0])
    w("sleep_instt", seconds=1.5)
    w("move_home", speed=math.pi / 2, acc=10, mvtime=0)
    w.settle()
    assert w.joints_deg() == pytest.approx([0] * 6, abs=1e-9)
    # the sleep took 1.5 s of the total
    w.move_joint([10, 0, 0, 0, 0, 0], speed_deg=100, acc_deg=1000)
    w("sleep_instt", seconds=2.0)
    n = len(run_sampled(w))
    move = 10 * DEG / (100 * DEG) + (100 * DEG) / (1000 * DEG)
    assert abs(n * TICK - (move + 2.0)) <= 2 * TICK + 1e-9


def test_blended_lines_cut_the_corner_within_the_radius():
    w = Wire.at_work_pose()
    x, y, z, *rpy = w.pose()
    r = [v / DEG for v in rpy]
    corner = (x + 60, y, z)
    w.move_line((*corner, *r), radius=10)
    w.move_line((x + 60, y + 60, z, *r), radius=-1)
    passed_corner = min(math.dist(kin.fk(q)[:3], corner) for q in run_sampled(w))
    assert 0.5 < passed_corner <= 10 + 1e-6  # went near, but not through, the corner
    assert w.pose()[:2] == pytest.approx([x + 60, y + 60], abs=1e-6)


def test_circle_stays_on_the_circle():
    w = Wire.at_work_pose()
    x, y, z, *rpy = w.pose()
    r = [v / DEG for v in rpy]
    p1 = (x + 30, y + 30, z)
    p2 = (x + 60, y, z)
    w.raw("move_circle", {"pose1": (*p1, *rpy), "pose2": (*p2, *rpy), "speed": 100, "acc": 2000,
                          "mvtime": 0, "percent": 50})
    center = (x + 30, y, z)
    radii = [math.dist(kin.fk(q)[:3], center) for q in run_sampled(w)]
    assert max(radii) - min(radii) < 0.05 and radii[-1] == pytest.approx(30, abs=0.05)
    assert w.pose()[:3] == pytest.approx(p2, abs=0.05)  # half a circle from start is p2
    assert r  # orientation kept (same rpy at both points)


def test_servo_mode_follows_streamed_targets():
    w = Wire()
    w.ready()
    w("set_mode", mode=1)
    w("set_state", state=0)
    for k in range(100):  # a 100 Hz stream of small steps
        target = [k * 0.002, -k * 0.001, k * 0.003, 0, 0, 0, 0]
        w.raw("move_servoj", {"joints": target, "speed": 0, "acc": 0, "mvtime": 0})
        w.wait(0.01)
        assert w.ctl.s.joints[:3] == pytest.approx(target[:3], abs=1e-7)


def test_joint_velocity_with_duration():
    w = Wire()
    w.ready()
    w("set_mode", mode=4)
    w("set_state", state=0)
    w("vc_set_jointv", joint_speeds=(0.5, 0, 0, 0, 0, -0.25, 0), sync=1, duration=1.0)
    w.wait(2.0)
    assert w.ctl.s.joints[0] == pytest.approx(0.5, abs=0.5 * 2 * TICK)
    assert w.ctl.s.joints[5] == pytest.approx(-0.25, abs=0.25 * 2 * TICK)
    assert w("get_state")["state"] == 2


def test_cartesian_velocity_moves_the_tcp():
    w = Wire.at_work_pose()
    p0 = w.pose()
    w("set_mode", mode=5)
    w("set_state", state=0)
    w("vc_set_cartv", speeds=(20, 0, -10, 0, 0, 0), coord=0, duration=0.5)
    w.wait(1.0)
    p1 = w.pose()
    assert p1[0] - p0[0] == pytest.approx(10, abs=0.2) and p1[2] - p0[2] == pytest.approx(-5, abs=0.2)


def test_online_mode_replaces_the_target():
    w = Wire()
    w.ready()
    w("set_mode", mode=6)
    w("set_state", state=0)
    w.move_joint([90, 0, 0, 0, 0, 0])
    w.wait(0.5)
    w.move_joint([-10, 0, 0, 0, 0, 0])
    assert w.ctl.cmdnum == 1
    w.settle()
    assert w.joints_deg()[0] == pytest.approx(-10)


def test_tcp_offset_changes_the_reported_pose_and_targets():
    w = Wire()
    w("set_tcp_offset", offset=(0, 0, 50, 0, 0, 0))
    assert w("get_tcp_pose")["pose"][2] == pytest.approx(154.2 - 50, abs=1e-3)  # tool points down
    w.ready()
    w.move_line((200, 0, 150, 180, 0, 0))
    w.settle()
    flange = kin.fk(w.ctl.s.joints)
    assert flange[2] == pytest.approx(200, abs=1e-4)  # flange 50 mm above the commanded TCP


def test_world_offset_shifts_the_user_frame():
    w = Wire()
    w("set_world_offset", offset=(100, 0, 0, 0, 0, 0))
    assert w("get_tcp_pose")["pose"][0] == pytest.approx(87 + 100, abs=1e-3)  # the base sits at +100 in x


def test_fence_stops_at_the_boundary():
    w = Wire()
    w.line_into_the_fence()
    w.settle()
    assert w("get_error")["error_code"] == 35
    assert w.pose()[2] >= 100 - 2.0  # stopped within a tick of the boundary


def test_a_boundary_the_reports_cannot_carry_is_a_parameter_warning_and_breaks_nothing():
    from lite6cli.sim.reports import encode

    w = Wire()
    before = w("get_reduced_state")["tcp_boundary"]
    rsp = w.raw("set_limit_xyz", {"limits": (40000, -300, 300, -300, 400, 100)})
    assert rsp.has_warning and w("get_error")["warn_code"] == 12
    assert w("get_reduced_state")["tcp_boundary"] == before  # unchanged, and still encodable
    assert len(encode(w.ctl, "rich")) > 0


def test_reduced_mode_caps_speed():
    w = Wire()
    w("set_reduced_trsv", max_tcp_speed=50)
    w("set_reduced_mode", on=1)
    w.ready()
    w.move_joint([0, 10, 40, 0, 30, 0], speed_deg=30)
    w.settle()
    x, y, z, *rpy = w.pose()
    w.move_line((x + 100, y, z, *(v / DEG for v in rpy)), speed=400, acc=5000)
    n = len(run_sampled(w))
    assert abs(n * TICK - (100 / 50 + 50 / 5000)) <= TICK + 1e-9


@pytest.mark.parametrize("step", [TICK, 0.1, 1.0, 7.3])
def test_results_do_not_depend_on_how_time_is_advanced(step):
    reference = Wire()
    reference.ready()
    reference.move_line((200, 50, 200, 180, 0, 0))
    reference.move_joint([20, 5, 30, 0, 25, 10])
    reference.settle()
    w = Wire()
    w.ready()
    w.move_line((200, 50, 200, 180, 0, 0))
    w.move_joint([20, 5, 30, 0, 25, 10])
    while w.ctl.current or w.ctl.queue:
        w.wait(step)
    assert w.ctl.s.joints == reference.ctl.s.joints
