"""Codes (docs/PROTOCOL.md §8, §9) and units/ranges (docs/PROTOCOL.md §10) as data."""

from __future__ import annotations

import math

import pytest

from lite6cli.protocol import codes, units


def test_states_and_modes_are_complete():
    assert sorted(codes.STATES) == [0, 1, 2, 3, 4, 5, 6]
    assert sorted(codes.MODES) == [0, 1, 2, 3, 4, 5, 6, 7, 11]  # 11: playback, reported only
    assert codes.STATES[4].name == "stopped" and codes.STATES[4].hint
    assert codes.MODE_BY_NAME["cartesian-online"] == 7
    assert codes.STATE_COMMANDS == {"ready": 0, "pause": 3, "stop": 4, "decelerate": 6}


def test_controller_error_codes_of_the_reference():
    expected = {1, 2, 3, 10, *range(11, 18), 18, 19, *range(21, 43), 50, 51, 52, 53, 60, 110, 111}
    assert expected <= set(codes.ERRORS)
    for c in codes.ERRORS.values():
        assert c.meaning and c.hint, c
    assert "joint angle exceeds limit" in codes.error(23).meaning
    assert codes.error(13).meaning.endswith("joint 3")
    assert codes.error(0).name == "none"
    assert codes.error(99).name == "unknown-99"


def test_warning_and_servo_codes():
    assert sorted(codes.WARNINGS) == [11, 12, 13, 14, 15]
    assert "does not exist" in codes.warning(13).meaning
    assert {10, 11, 12, 14, 15, 16, 23, 28, 39, 40, 52, 58} <= set(codes.SERVO_ERRORS)


def test_degree_radian_helpers():
    assert units.to_rad(180) == pytest.approx(math.pi)
    assert units.to_deg(math.pi / 2) == pytest.approx(90)
    assert units.pose_to_wire((250, 0, 200, 180, 0, 90)) == pytest.approx((250, 0, 200, math.pi, 0, math.pi / 2))
    assert units.pose_from_wire(units.pose_to_wire((1, 2, 3, 10, 20, 30))) == pytest.approx((1, 2, 3, 10, 20, 30))
    assert units.pose_to_wire((1, 2, 3, 0.1, 0.2, 0.3), radians=True) == (1, 2, 3, 0.1, 0.2, 0.3)


def test_joint_limits_match_the_reference():
    lo_hi = [(r.low, r.high) for r in units.JOINT_LIMITS_DEG]
    assert lo_hi == [(-360, 360), (-150, 150), (-3.5, 300), (-360, 360), (-124, 124), (-360, 360)]
    assert units.JOINT_LIMITS_RAD[2].low == pytest.approx(-0.061087, abs=1e-6)
    assert units.JOINT_LIMITS_RAD[4].high == pytest.approx(2.164208, abs=1e-6)


def test_joint_check_names_the_joint_and_range():
    units.check_joints_deg([0, 150.05, 0, 0, 0, 0])  # within the SDK's 0.1 deg tolerance
    with pytest.raises(units.OutOfRange) as exc:
        units.check_joints_deg([0, 0, -4, 0, 0, 0])
    assert "J3 = -4" in str(exc.value) and "-3.5 .. 300 deg" in str(exc.value)
    with pytest.raises(units.OutOfRange):
        units.check_joints_deg([math.nan, 0, 0, 0, 0, 0])


def test_speed_ranges():
    assert units.TCP_SPEED.check("speed", 500) == 500
    with pytest.raises(units.OutOfRange, match="speed = 501"):
        units.TCP_SPEED.check("speed", 501)
    assert 180 in units.JOINT_SPEED_DEG and 181 not in units.JOINT_SPEED_DEG
    assert units.JOINT_ACC_DEG.high == 1145 and units.TCP_ACC.high == 50000
