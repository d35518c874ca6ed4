"""Behaviour checked against the vendor's SDK and documentation (docs/PROTOCOL.md §15.13-§15.15)."""

from __future__ import annotations

import math

import pytest

from lite6cli import kinematics as kin
from lite6cli.protocol.frame import STATE_WARNING
from lite6cli.sim.faults import inject
from lite6cli.sim.model import QUEUE_MAX
from lite6cli.sim.reports import report_values

from .wire import DEG, Wire


def _recorded(w: Wire, tmp_path) -> None:
    w.record_trajectory(tmp_path, "t.traj")
    w("move_home", speed=math.pi, acc=10, mvtime=0)
    w.settle()
    w("load_traj", filename="t.traj")


def test_playback_reports_mode_11_until_another_mode_is_set(tmp_path):
    w = Wire()
    _recorded(w, tmp_path)
    assert w("get_state")["state"] == 2 and w.ctl.s.mode == 0
    w("play_traj", times=1, speed_factor=1)
    modes = []
    while w.ctl.current or w.ctl.queue:
        w.wait(0.1)
        modes.append(report_values(w.ctl)["mode"])
    assert set(modes) == {11}  # the approach to the first sample included
    assert w.joints_deg() == pytest.approx([30, 10, 20, 0, 10, 0], abs=1e-3)
    assert w("get_state")["state"] == 2 and w.ctl.s.mode == 11  # as the SDK expects, until it sets 0
    w("play_traj", times=1, speed_factor=1)  # playing again needs no mode change
    w.settle()
    assert w.raw("move_joint", {"joints": [0.0] * 7, "speed": 1, "acc": 10, "mvtime": 0}).state & 0x10
    w("set_mode", mode=0)
    w("set_state", state=0)
    assert w.ctl.s.mode == 0 and w("get_state")["state"] == 2


def test_mode_11_cannot_be_set():
    w = Wire()
    assert w.raw("set_mode", {"mode": 11, "detection": 0}).state & STATE_WARNING
    assert w.ctl.s.mode == 0


def test_world_offset_is_the_base_in_the_users_frame():
    w = Wire()
    zero = w.pose()
    w("set_world_offset", offset=(100, -20, 30, 0, 0, 0))
    moved = w.pose()
    assert [m - z for m, z in zip(moved[:3], zero[:3])] == pytest.approx([100, -20, 30], abs=1e-6)
    # rotated: the base turned 90 deg about the user's z, so the base's x is the user's y
    w("set_world_offset", offset=(0, 0, 0, 0, 0, math.pi / 2))
    x, y = w("get_tcp_pose")["pose"][:2]
    assert (x, y) == pytest.approx((0, zero[0]), abs=1e-3)
    # a target in the user's frame is reached there, and reported there
    w.ready()
    w.move_line((0, 250, 200, 180, 0, 0))
    w.settle()
    assert w.pose()[:3] == pytest.approx([0, 250, 200], abs=1e-3)
    assert kin.fk(w.ctl.s.joints)[:2] == pytest.approx([250, 0], abs=1e-3)  # in the base frame


def test_the_buffer_holds_the_sdks_largest_max_cmdnum():
    assert QUEUE_MAX == 1024  # the SDK's XCONF.MAX_CMD_NUM
    w = Wire()
    w.ready()
    for _ in range(1024):
        assert w.raw("sleep_instt", {"seconds": 1.0}).state == 0
    assert w.raw("sleep_instt", {"seconds": 1.0}).state & STATE_WARNING
    assert w("get_error")["warn_code"] == 11


def test_joint_voltages_are_the_24_volt_supply():
    volts = [v / 100 for v in report_values(Wire().ctl)["voltages"][:6]]
    assert volts == [24.0] * 6


def test_an_estop_stays_pressed_until_released():
    w = Wire()
    w.ready()
    inject(w.ctl, "estop")
    for _ in range(2):  # recovery is refused while the button is pressed
        w("clean_err")
        w("motion_en", servo_id=8, enable=1)
        w("set_state", state=0)
        assert w("get_error")["error_code"] == 1 and w.ctl.s.enabled == 0 and w("get_state")["state"] == 4
    assert "released" in inject(w.ctl, "clear")
    assert w("get_error")["error_code"] == 1  # releasing does not clear the error by itself
    w("clean_err")
    w.ready()
    assert w("get_error")["error_code"] == 0 and w("get_state")["state"] == 2


def test_the_pressed_estop_is_saved_with_the_arm(tmp_path):
    from lite6cli.sim.store import load_state, save_state

    w = Wire()
    inject(w.ctl, "estop")
    save_state(w.ctl.s, tmp_path / "a.json")
    assert load_state(tmp_path / "a.json").estop_pressed == 1


@pytest.mark.parametrize("turn,code", [(-30, 23), (30, 0)])
def test_j6_at_its_limit_in_a_line_is_the_joint_limit_error(turn, code):
    w = Wire()
    w.ready()
    w.move_joint([0, 10, 40, 0, 30, 350])
    w.settle()
    x, y, z, r, p, yaw = w.pose()
    w.move_line((x, y, z, r / DEG, p / DEG, yaw / DEG + turn))
    w.settle()
    assert w("get_error")["error_code"] == code
    j6 = w.joints_deg()[5]
    assert j6 <= 360 and (j6 > 355 if code else j6 == pytest.approx(320, abs=1e-3))


def test_a_line_through_a_singularity_is_still_error_24():
    """Not every jump is a limit: a wrist flip (J5 near 0) within the limits stays a speed error."""
    w = Wire()
    w.ready()
    w.move_joint([0, 0, 60, 0, 5, 0])
    w.settle()
    x, y, z, r, p, yaw = w.pose()
    w.move_line((x, y + 60, z, r / DEG, p / DEG, yaw / DEG), speed=200)
    w.settle()
    assert w("get_error")["error_code"] == 24
