"""Identity, protocol ids, state machine, modes, errors and warnings of the controller model."""

from __future__ import annotations

import math

from lite6cli.protocol import decode_report
from lite6cli.protocol.frame import STATE_ERROR, STATE_NOT_READY, STATE_WARNING, encode_request_payload
from lite6cli.sim.reports import encode as encode_report
from lite6cli.sim.wire import handle_frame

from .wire import DEG, Wire


def test_identity_is_a_lite6():
    w = Wire()
    version = w("get_version")["version"]
    axis, kind, arm_sn, box_sn, rest = version.split(",", 4)
    assert (axis, kind) == ("6", "9") and rest.startswith("v2.")
    assert arm_sn and box_sn and arm_sn in w("get_robot_sn")["sn"]
    rep = decode_report(encode_report(w.ctl, "rich"))
    assert (rep.arm_type, rep.axis) == (9, 6)


def test_both_protocol_ids_answered_with_echoed_tid():
    w = Wire()
    for protocol in (2, 3):
        rsp = w.raw("get_state", protocol=protocol)
        assert rsp.protocol == protocol and rsp.tid == w.tid and rsp.params == {"state": 4}


def test_unknown_register_gives_warning_13_and_clean_war_clears_it():
    w = Wire()
    reply = handle_frame(w.ctl, encode_request_payload(99, b"", tid=5))
    assert reply[6] == 99 and reply[7] & STATE_WARNING and reply[:2] == b"\x00\x05"
    assert w("get_error") == {"error_code": 0, "warn_code": 13}
    w("clean_war")
    assert w("get_error")["warn_code"] == 0


def test_bad_parameter_size_gives_warning_12():
    w = Wire()
    reply = handle_frame(w.ctl, encode_request_payload(23, b"\x00" * 7, tid=1))
    assert reply[7] & STATE_WARNING
    assert w("get_error")["warn_code"] == 12


def test_power_on_refuses_motion_until_the_start_sequence():
    w = Wire()
    assert w.ctl.s.state == 4 and w.ctl.s.enabled == 0
    rsp = w.move_joint([10, 0, 0, 0, 0, 0])
    assert rsp.state & STATE_NOT_READY and w.ctl.cmdnum == 0  # refused, nothing queued
    assert w.state_byte("motion_en", servo_id=8, enable=1) & STATE_NOT_READY  # manual: reply 0x10
    w("set_mode", mode=0, detection=0)
    assert w("get_state")["state"] == 5
    assert w.state_byte("set_state", state=0) == 0
    assert w("get_state")["state"] == 2
    assert w.move_joint([10, 0, 0, 0, 0, 0]).state == 0 and w.ctl.cmdnum == 1


def test_single_joint_enable():
    w = Wire()
    w("motion_en", servo_id=3, enable=1)
    assert w.ctl.s.enabled == 0b100
    w("set_mode", mode=0)
    assert w.state_byte("set_state", state=0) & STATE_NOT_READY  # the other joints are off
    w("motion_en", servo_id=8, enable=1)
    w("set_state", state=0)
    assert w.ctl.ready


def test_pause_keeps_the_queue_and_stop_clears_it():
    w = Wire()
    w.ready()
    w.move_joint([60, 0, 0, 0, 0, 0], speed_deg=30)
    w.move_joint([0, 0, 0, 0, 0, 0], speed_deg=30)
    w.wait(0.5)
    assert w("get_state")["state"] == 1 and w("get_cmdnum")["cmdnum"] == 2
    w("set_state", state=3)
    frozen = w.joints_deg()
    w.wait(1.0)
    assert w("get_state")["state"] == 3 and w.joints_deg() == frozen and w.ctl.cmdnum == 2
    w("set_state", state=0)
    w.wait(0.5)
    assert w.joints_deg()[0] > frozen[0]
    w("set_state", state=4)
    stopped = w.joints_deg()
    assert w("get_state")["state"] == 4 and w("get_cmdnum")["cmdnum"] == 0
    w.wait(1.0)
    assert w.joints_deg() == stopped and 0 < stopped[0] < 60  # stopped short of the target


def test_settings_changes_reset_to_state_5():
    w = Wire()
    w.ready()
    w.move_joint([30, 0, 0, 0, 0, 0])
    w.wait(0.2)
    w("set_tcp_offset", offset=(0, 0, 50, 0, 0, 0))
    assert w("get_state")["state"] == 5 and w.ctl.cmdnum == 0
    assert w.move_joint([10, 0, 0, 0, 0, 0]).state & STATE_NOT_READY
    w("set_state", state=0)
    assert w.move_joint([10, 0, 0, 0, 0, 0]).state == 0


def test_joint_limit_is_error_23_and_recovery_needs_the_sequence():
    w = Wire()
    w.ready()
    rsp = w.move_joint([0, 0, -10, 0, 0, 0])  # J3 minimum is -3.5 deg
    assert rsp.state & STATE_ERROR and rsp.state & STATE_NOT_READY
    assert w("get_error")["error_code"] == 23
    assert w("get_state")["state"] == 4 and w.ctl.s.enabled == 0
    w("clean_err")
    assert w("get_error")["error_code"] == 0
    assert w.state_byte("set_state", state=0) & STATE_NOT_READY  # still disabled
    w("motion_en", servo_id=8, enable=1)
    w("set_state", state=0)
    assert w.move_joint([0, 0, 10, 0, 0, 0]).state == 0


def test_unreachable_pose_is_error_21_without_motion():
    w = Wire()
    w.ready()
    before = w.joints_deg()
    rsp = w.move_line([900, 0, 200, 180, 0, 0])
    assert rsp.state & STATE_ERROR
    assert w("get_error")["error_code"] == 21
    w.wait(1)
    assert w.joints_deg() == before


def test_buffer_full_is_warning_11():
    w = Wire()
    w.ready()
    from lite6cli.sim.model import QUEUE_MAX

    for _ in range(QUEUE_MAX):
        assert w.raw("sleep_instt", {"seconds": 1.0}).state == 0
    rsp = w.raw("sleep_instt", {"seconds": 1.0})
    assert rsp.state & STATE_WARNING and w("get_error")["warn_code"] == 11
    assert w.ctl.cmdnum == QUEUE_MAX


def test_mode_gates_motion_registers():
    w = Wire()
    w.ready()
    q = [0.1] + [0.0] * 6
    assert w.raw("move_servoj", {"joints": q, "speed": 0, "acc": 0, "mvtime": 0}).state & STATE_NOT_READY
    w("set_mode", mode=1)
    w("set_state", state=0)
    assert w.raw("move_servoj", {"joints": q, "speed": 0, "acc": 0, "mvtime": 0}).state == 0
    assert w.move_joint([10, 0, 0, 0, 0, 0]).state & STATE_NOT_READY


def test_report_state_byte_carries_state_and_mode():
    w = Wire()
    w.ready()
    w("set_mode", mode=4)
    w("set_state", state=0)
    rep = decode_report(encode_report(w.ctl, "normal"))
    assert (rep.state, rep.mode) == (2, 4)
    assert rep.enable_bits & 0x3F == 0x3F and rep.brake_bits & 0x3F == 0x3F


def test_invalid_mode_is_a_parameter_warning():
    w = Wire()
    assert w.state_byte("set_mode", mode=3) & STATE_WARNING
    assert w.ctl.s.mode == 0


def test_get_ik_unreachable_is_warning_14():
    w = Wire()
    rsp = w.raw("get_ik", {"pose": (900, 0, 200, math.pi, 0, 0)})
    assert rsp.state & STATE_WARNING and w("get_error")["warn_code"] == 14
    assert rsp.params["joints"] == (0.0,) * 7


def test_fk_and_ik_registers_use_the_kinematics():
    from lite6cli import kinematics as kin

    w = Wire()
    q = [10 * DEG, 20 * DEG, 40 * DEG, 5 * DEG, 30 * DEG, -15 * DEG]
    pose = w("get_fk", joints=(*q, 0.0))["pose"]
    assert max(abs(a - b) for a, b in zip(pose, kin.fk(q))) < 1e-3
    back = w("get_ik", pose=pose, limited=1, ref_joints=(*q, 0.0))["joints"]
    assert max(abs(a - b) for a, b in zip(back[:6], q)) < 1e-4
    assert w("is_joint_limit", joints=(0, 0, -0.5, 0, 0, 0, 0))["out_of_limit"] == 1
    assert w("is_joint_limit", joints=(*q, 0.0))["out_of_limit"] == 0
