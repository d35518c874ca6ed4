"""Friendly commands against the vendor SDK's own frames: immediate IO, the vacuum's delay,
check-only moves, mounting by angles and error details.

Each command runs in-process as a dry run; the frames it traces must be the ones the SDK
writes for the same call (tests/interop/sdk_frames.py lets the SDK build them), transaction
ids aside. Replies go the other way: the SDK must read our encoded error details as we do.
"""

from __future__ import annotations

import inspect
import math
import re
from types import SimpleNamespace

import pytest

from lite6cli.protocol import encode_response, errorinfo

from ..helpers import private_env
from ..inprocess import invoke
from .sdk_frames import capture, capture_full

_SENT = re.compile(r"^-> ([0-9a-f ]+?)  ", re.M)
PI = math.pi
POSE = [250.0, 0.0, 150.0, PI, 0.0, 0.0]
V20, A500 = math.radians(20), math.radians(500)


def ours(tmp_path, *args: str) -> list[bytes]:
    """The frames a dry run of `lite6 ARGS` sends."""
    result, env = invoke(["--dry-run", "--trace", *args], private_env(tmp_path))
    assert result.exit_code == 0, env.stderr.getvalue()
    return [bytes.fromhex(m.group(1)) for m in _SENT.finditer(env.stderr.getvalue())]


def same(mine: list[bytes], theirs: list[bytes]) -> None:
    assert [f[2:].hex(" ") for f in mine] == [f[2:].hex(" ") for f in theirs]  # tids aside


def _mount_direction(cmd, tilt: float, rotation: float) -> None:
    """The SDK's set_mount_direction (its own arithmetic) on a bare command object."""
    from xarm.x3.xarm import XArm

    body = inspect.unwrap(XArm.set_mount_direction)  # past the connection checks
    body(SimpleNamespace(_default_is_radian=False, arm_cmd=cmd, log_api_info=lambda *a, **k: None),
         tilt, rotation)


CASES = [
    # immediate IO: the SDK's sync=False (the sync byte 0); the arm's tool pins are the SDK's ionum + 1
    (("gpio", "tool", "set", "0", "1", "--now"), lambda c: c.tgpio_set_digital(1, 1, sync=0)),
    (("gpio", "tool", "set", "1", "0", "--now"), lambda c: c.tgpio_set_digital(2, 0, sync=0)),
    (("gpio", "controller", "set", "3", "1", "--now"), lambda c: c.cgpio_set_auxdigit(3, 1, sync=0)),
    (("gpio", "controller", "set", "9", "0", "--now"), lambda c: c.cgpio_set_auxdigit(9, 0, sync=0)),
    (("gpio", "controller", "set", "9", "1"), lambda c: c.cgpio_set_auxdigit(9, 1, sync=1)),
    (("gpio", "controller", "analog-out", "0", "5"), lambda c: c.cgpio_set_analog1(5.0, sync=1)),
    (("gpio", "controller", "analog-out", "1", "2.5", "--now"), lambda c: c.cgpio_set_analog2(2.5, sync=0)),
    # set_vacuum_gripper(on, delay_sec=S): two delayed writes of TO0 and TO1; sync=False: two immediate ones
    (("vacuum", "on", "--delay", "1.5"),
     lambda c: (c.tgpio_delay_set_digital(0, 1, 1.5), c.tgpio_delay_set_digital(1, 0, 1.5))),
    (("vacuum", "off", "--delay", "0.25"),
     lambda c: (c.tgpio_delay_set_digital(0, 0, 0.25), c.tgpio_delay_set_digital(1, 1, 0.25))),
    (("vacuum", "on", "--now"), lambda c: (c.tgpio_set_digital(1, 1, sync=0), c.tgpio_set_digital(2, 0, sync=0))),
    # set_only_check_type(1) then the move: the only_check_type byte
    (("move", "line", "250", "0", "150", "180", "0", "0", "--check-only"),
     lambda c: c.move_line_common(POSE, 100, 2000, 0, -1, only_check_type=1)),
    (("move", "joint", "20", "0", "30", "0", "30", "0", "--check-only"),
     lambda c: c.move_joint([math.radians(20), 0, math.radians(30), 0, math.radians(30), 0, 0], V20, A500, 0,
                            only_check_type=1)),
    (("move", "home", "--check-only"), lambda c: c.move_gohome(V20, A500, 0, only_check_type=1)),
    (("move", "line", "0", "0", "10", "0", "0", "0", "--relative", "--check-only"),
     lambda c: c.move_relative([0, 0, 10, 0, 0, 0, 0], 100, 2000, 0, -1, only_check_type=1)),
    (("move", "circle", "250", "50", "150", "180", "0", "0", "250", "0", "200", "180", "0", "0", "--check-only"),
     lambda c: c.move_circle_common([250, 50, 150, PI, 0, 0], [250, 0, 200, PI, 0, 0], 100, 2000, 0, 100,
                                    only_check_type=1)),
    # set_mount_direction(tilt, rotation): the gravity vector it works out
    (("set", "mount", "--tilt", "90", "--rotation", "30"), lambda c: _mount_direction(c, 90, 30)),
    (("set", "mount", "45", "-120"), lambda c: _mount_direction(c, 45, -120)),
]


@pytest.mark.parametrize("args,sdk_call", CASES, ids=[" ".join(a) for a, _ in CASES])
def test_our_frames_are_the_sdks(tmp_path, args, sdk_call):
    mine = ours(tmp_path, *args)
    theirs = capture(sdk_call)
    # a setting that resets the arm sets state ready after it (SET_STATE 0), as `lite6 set` does
    if args[0] == "set":
        assert mine[-1][6] == 12
        mine = mine[:-1]
    same(mine, theirs)


@pytest.mark.parametrize("info_type", sorted(errorinfo.LAYOUTS))
def test_error_detail_request_is_the_sdks(info_type):
    from lite6cli.protocol import encode_request

    same([encode_request("get_common_info", {"info_type": info_type})], capture(lambda c: c.get_common_info(info_type)))


def _sdk_reads(info_type: int, payload: bytes):
    frame = encode_response("get_common_info", {"value": payload})
    return capture_full(lambda c: c.get_common_info(info_type), replies={234: frame[8:]}).result


def test_the_sdk_reads_our_joint_limit_details_as_we_do():
    payload = errorinfo.encode(103, *errorinfo.joint_angles({3: 2.1, 5: -0.5}))
    code, mask, *angles = _sdk_reads(103, payload)
    assert code == 0 and mask == 0b10100
    assert angles == pytest.approx([0, 0, 2.1, 0, -0.5, 0, 0], abs=1e-6)
    d = errorinfo.decode(103, payload)
    assert d["joints"] == [{"joint": 3, "angle": pytest.approx(2.1)}, {"joint": 5, "angle": pytest.approx(-0.5)}]


@pytest.mark.parametrize("info_type,values,decoded", [
    (101, (4, 1.5, 9.5), {"kind": "collision", "joint": 4, "expected_torque": 1.5, "actual_torque": 9.5}),
    (102, (2, 0.25), {"kind": "payload", "joint": 2, "angle": 0.25}),
    (104, (6, 4.5), {"kind": "joint-speed", "joint": 6, "speed": 4.5}),
    (105, (250.0, 312.5), {"kind": "tcp-speed", "max_speed": 250.0, "speed": 312.5}),
    (107, (1, 20.0, 35.0), {"kind": "force-torque-collision", "direction": 1, "threshold": 20.0, "actual": 35.0}),
])
def test_the_sdk_reads_our_other_details_as_we_do(info_type, values, decoded):
    payload = errorinfo.encode(info_type, *values)
    ret = _sdk_reads(info_type, payload)
    assert ret[0] == 0 and ret[1:] == pytest.approx(list(values), rel=1e-6)
    assert errorinfo.decode(info_type, payload) == {"info_type": info_type, **decoded}
    assert errorinfo.size(info_type) == len(payload)
    assert errorinfo.decode(info_type, bytes(len(payload))) is None  # zeros: no details
    assert errorinfo.decode(info_type, payload[:-1]) is None  # too short to hold them
