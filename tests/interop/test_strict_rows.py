"""docs/COVERAGE.md rows counted strictly: the friendly command sends the register(s) the SDK
entry sends, with the same arguments, byte for byte (transaction ids aside). The ten standard
Modbus-TCP entries are compared in tests/interop/test_modbus_tcp_sdk.py."""

from __future__ import annotations

import math

import pytest

from .sdk_frames import capture
from .test_sdk_commands import ours, same

PI = math.pi
POSE = [250.0, 50.0, 200.0, PI, 0.0, 0.0]

CASES = [
    # get_record_seconds: common info 50
    (("traj", "record", "seconds"), lambda c: c.get_common_info(50)),
    # get_is_moving: the SDK's get_state, moving is state 1
    (("state",), lambda c: c.get_state()),
    # set_position(..., motion_type=N): the common line form with the motion-type byte
    (("move", "line", "250", "50", "200", "180", "0", "0", "--motion-type", "joint"),
     lambda c: c.move_line_common(POSE, 100, 2000, 0, -1, motion_type=2)),
    (("move", "line", "250", "50", "200", "180", "0", "0", "--motion-type", "linear-else-joint", "--radius", "5"),
     lambda c: c.move_line_common(POSE, 100, 2000, 0, 5, motion_type=1)),
    # set_tool_position(..., motion_type=N)
    (("move", "line", "0", "0", "10", "0", "0", "0", "--tool", "--motion-type", "joint"),
     lambda c: c.move_line_common([0, 0, 10, 0, 0, 0], 100, 2000, 0, -1, coord=1, motion_type=2)),
    # set_position_aa(..., motion_type=N)
    (("move", "line", "250", "50", "200", "3.1416", "0", "0", "--axis-angle", "--radians", "--motion-type", "joint"),
     lambda c: c.move_line_common([250, 50, 200, 3.1416, 0, 0], 100, 2000, 0, -1, is_axis_angle=True,
                                  motion_type=2)),
    # set_position(relative=True, motion_type=N)
    (("move", "line", "0", "0", "10", "0", "0", "0", "--relative", "--motion-type", "joint"),
     lambda c: c.move_relative([0, 0, 10, 0, 0, 0, 0], 100, 2000, 0, -1, motion_type=2)),
]


@pytest.mark.parametrize("args,sdk_call", CASES, ids=[" ".join(a) for a, _ in CASES])
def test_the_row_sends_the_sdk_entrys_frames(tmp_path, args, sdk_call):
    same(ours(tmp_path, *args), capture(sdk_call))


def _lite6_gripper(cmd, entry: str, sync: bool) -> None:
    """The SDK's open/close/stop_lite6_gripper (its own body) on a bare command object."""
    import inspect
    from types import SimpleNamespace

    from xarm.x3.gpio import GPIO
    from xarm.x3.gripper import Gripper

    body = inspect.unwrap(getattr(Gripper, entry))
    set_tgpio = inspect.unwrap(GPIO.set_tgpio_digital)
    arm = SimpleNamespace(arm_cmd=cmd, log_api_info=lambda *a, **k: None, version_is_ge=lambda *v: True)
    arm.set_tgpio_digital = lambda ionum, value, delay_sec=0, sync=True: set_tgpio(arm, ionum, value, delay_sec, sync)
    body(arm, sync=sync)


@pytest.mark.parametrize("action,entry", [("open", "open_lite6_gripper"), ("close", "close_lite6_gripper"),
                                          ("stop", "stop_lite6_gripper")])
@pytest.mark.parametrize("now", [False, True])
def test_the_lite6_gripper_rows_send_the_sdks_writes(tmp_path, action, entry, now):
    mine = ours(tmp_path, "gripper", action, *(["--now"] if now else []))
    mine = [f for f in mine if f[6] == 0x7F]  # the writes (the status read after them is lite6's own)
    same(mine, capture(lambda c: _lite6_gripper(c, entry, sync=not now)))


def test_set_servo_attach_is_enable_joint(tmp_path):
    # the SDK's set_servo_attach(servo_id): motion_enable(servo_id, True), then set_state(0)
    same(ours(tmp_path, "enable", "--joint", "3"), capture(lambda c: (c.motion_en(3, 1), c.set_state(0))))
