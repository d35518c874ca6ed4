"""The simulator's error details (GET_COMMON_INFO 101-107) for the errors it raises, and
check-only moves (only_check_type): answered without moving (docs/PROTOCOL.md §6.3, §6.12)."""

from __future__ import annotations

import json
import math

import pytest

from lite6cli.protocol import errorinfo
from lite6cli.sim import faults
from lite6cli.sim.store import SimState

from .wire import DEG, Wire


def details(w: Wire, info_type: int):
    return errorinfo.decode(info_type, bytes(w("get_common_info", info_type=info_type)["value"]))


def narrow_j3(w: Wire) -> None:
    """Reduced mode with J3 allowed only up to 90 deg."""
    ranges = [-math.pi, math.pi] * 6 + [0.0, 0.0]
    ranges[4], ranges[5] = -3 * DEG, 90 * DEG
    w("set_reduced_jrange", ranges=tuple(ranges))
    w("set_reduced_mode", on=1)
    w("set_state", state=0)


def test_joint_limit_error_names_the_joint_and_its_angle():
    w = Wire.at_work_pose()
    narrow_j3(w)
    w.move_joint([0, 10, 120, 0, 30, 0])
    assert w("get_error")["error_code"] == 23
    d = details(w, 103)
    assert d["joints"] == [{"joint": 3, "angle": pytest.approx(120 * DEG)}]
    assert details(w, 104) is None  # only the current error's own details


def test_joint_speed_error_names_the_fastest_joint():
    w = Wire()
    w.ready()
    w("set_mode", mode=4, detection=0)
    w("set_state", state=0)
    w("vc_set_jointv", joint_speeds=(0.1, 0.0, 0.0, 0.0, -9.0, 0.0, 0.0), sync=1, duration=0.5)
    assert w("get_error")["error_code"] == 24
    assert details(w, 104) == {"info_type": 104, "kind": "joint-speed", "joint": 5, "speed": pytest.approx(9.0)}


def test_collision_names_the_joint_and_torques_and_clean_error_forgets_them():
    w = Wire.at_work_pose()
    faults.inject(w.ctl, "collision", value=5.0, joint=3)
    d = details(w, 101)
    assert d["joint"] == 3 and d["actual_torque"] - d["expected_torque"] == pytest.approx(5.0)
    faults.inject(w.ctl, "collision", joint=5)  # a second error while in the first: the first stays
    assert details(w, 101)["joint"] == 3
    saved = SimState.from_json(json.loads(json.dumps(w.ctl.s.to_json())))  # saved with the state
    assert saved.error_info == w.ctl.s.error_info != {}
    w("clean_err")
    assert details(w, 101) is None and w.ctl.s.error_info == {}


def test_check_only_line_answers_without_moving():
    w = Wire.at_work_pose()
    before, count = list(w.ctl.s.joints), w("get_cmdnum")["cmdnum"]
    reachable = w.move_line([250, 0, 150, 180, 0, 0], only_check_type=1).params
    unreachable = w.move_line([430, 0, 300, 180, 0, 0], only_check_type=1).params
    assert reachable["check_result"] == 0 and unreachable["check_result"] == 21
    w.wait(2.0)
    assert list(w.ctl.s.joints) == before and w("get_cmdnum")["cmdnum"] == count
    assert w("get_error")["error_code"] == 0 and w.ctl.current is None


def test_check_only_joint_move_names_the_limit_and_is_judged_from_where_the_arm_is():
    w = Wire.at_work_pose()
    narrow_j3(w)
    assert w.move_joint([0, 10, 60, 0, 30, 0], only_check_type=1).params["check_result"] == 0
    w.move_joint([0, 10, 80, 0, 30, 0], speed_deg=5)  # a real move, still running below
    w.wait(0.2)
    assert w.move_joint([0, 10, 120, 0, 30, 0], only_check_type=1).params["check_result"] == 23
    assert w("get_error")["error_code"] == 0 and len(w.ctl.queue) == 0  # nothing queued by the checks
    w.settle()
    assert w.joints_deg()[2] == pytest.approx(80, abs=1e-3)
