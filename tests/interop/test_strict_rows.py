"""docs/COVERAGE.md rows counted strictly: the friendly command sends the register(s) the SDK
entry sends, with the same arguments, byte for byte (transaction ids aside). The ten standard
Modbus-TCP entries are compared in tests/interop/test_modbus_tcp_sdk.py."""

from __future__ import annotations

import math
import struct

import pytest

from tests.helpers import private_env
from tests.inprocess import invoke

from .row_cases import Frames, check_frames
from .sdk_frames import capture
from .test_sdk_against_sim import Guarded, Sim, arm, make_ready, sim, wait_until  # noqa: F401 (the SDK on a simulator, as fixtures)
from .test_sdk_commands import ours, same

PI = math.pi
POSE = [250.0, 50.0, 200.0, PI, 0.0, 0.0]

# (SDK entry, lite6 arguments, the SDK call), checked by row_cases.check_frames
CASES = [Frames(*case) for case in [
    # get_record_seconds: common info 50
    ("get_record_seconds", ("traj", "record", "seconds"), lambda c: c.get_common_info(50)),
    # get_is_moving: the SDK's get_state, moving is state 1
    ("get_is_moving", ("state",), lambda c: c.get_state()),
    # set_position(..., motion_type=N): the common line form with the motion-type byte
    ("set_position", ("move", "line", "250", "50", "200", "180", "0", "0", "--motion-type", "joint"),
     lambda c: c.move_line_common(POSE, 100, 2000, 0, -1, motion_type=2)),
    ("set_position", ("move", "line", "250", "50", "200", "180", "0", "0", "--motion-type", "linear-else-joint", "--radius", "5"),
     lambda c: c.move_line_common(POSE, 100, 2000, 0, 5, motion_type=1)),
    # set_tool_position(..., motion_type=N)
    ("set_tool_position", ("move", "line", "0", "0", "10", "0", "0", "0", "--tool", "--motion-type", "joint"),
     lambda c: c.move_line_common([0, 0, 10, 0, 0, 0], 100, 2000, 0, -1, coord=1, motion_type=2)),
    # set_position_aa(..., motion_type=N)
    ("set_position_aa", ("move", "line", "250", "50", "200", "3.1416", "0", "0", "--axis-angle", "--radians", "--motion-type", "joint"),
     lambda c: c.move_line_common([250, 50, 200, 3.1416, 0, 0], 100, 2000, 0, -1, is_axis_angle=True,
                                  motion_type=2)),
    # set_position(relative=True, motion_type=N)
    ("set_position", ("move", "line", "0", "0", "10", "0", "0", "0", "--relative", "--motion-type", "joint"),
     lambda c: c.move_relative([0, 0, 10, 0, 0, 0, 0], 100, 2000, 0, -1, motion_type=2)),
    # set/get_linear_spd_limit_factor: common parameter 1, one fp32
    ("set_linear_spd_limit_factor", ("set", "linear-speed-limit-factor", "1.5"), lambda c: c.set_common_param(1, 1.5)),
    ("get_linear_spd_limit_factor", ("get", "linear-speed-limit-factor"), lambda c: c.get_common_param(1)),
    # vc_set_joint_velocity(speeds, is_sync=False, duration=D): the sync byte 0
    ("vc_set_joint_velocity", ("velocity", "joint", "10", "-5", "0", "0", "0", "0", "--unsync", "--duration", "1"),
     lambda c: c.vc_set_jointv([math.radians(10), math.radians(-5), 0, 0, 0, 0, 0], 0, 1)),
    ("vc_set_joint_velocity", ("velocity", "joint", "10", "0", "0", "0", "0", "0"),
     lambda c: c.vc_set_jointv([math.radians(10), 0, 0, 0, 0, 0, 0], 1)),
    # set_only_check_type(2 | 3) then the move: the only_check_type byte
    ("set_only_check_type", ("move", "line", "250", "50", "200", "180", "0", "0", "--check-from", "plan"),
     lambda c: c.move_line_common(POSE, 100, 2000, 0, -1, only_check_type=2)),
    ("set_only_check_type", ("move", "line", "250", "50", "200", "180", "0", "0", "--check-from", "plan-keep"),
     lambda c: c.move_line_common(POSE, 100, 2000, 0, -1, only_check_type=3)),
    ("set_only_check_type", ("move", "joint", "20", "0", "30", "0", "30", "0", "--check-from", "plan"),
     lambda c: c.move_joint([math.radians(20), 0, math.radians(30), 0, math.radians(30), 0, 0],
                            math.radians(20), math.radians(500), 0, only_check_type=2)),
    ("set_only_check_type", ("move", "home", "--check-from", "plan-keep"),
     lambda c: c.move_gohome(math.radians(20), math.radians(500), 0, only_check_type=3)),
    # set_feedback_type(mask): register 254 first on the command's connection, then the command
    ("set_feedback_type", ("--feedback", "start,finish", "move", "line", "250", "50", "200", "180", "0", "0"),
     lambda c: (c.set_feedback_type(3), c.move_line_common(POSE, 100, 2000, 0, -1))),
    ("set_feedback_type", ("--feedback", "trigger", "state"), lambda c: (c.set_feedback_type(4), c.get_state())),
    # get_harmonic_type(servo_id > axis): servo register 0x081F of each joint
    ("get_harmonic_type", ("get", "harmonic-types"), lambda c: [c.servo_addr_r16(n, 0x081F) for n in range(1, 7)]),
    # move_circle(..., is_tool_coord=True / is_axis_angle=True): the coord and is_axis_angle bytes
    ("move_circle", ("move", "circle", "0", "20", "20", "0", "0", "0", "0", "40", "0", "0", "0", "0", "--tool", "--percent", "50"),
     lambda c: c.move_circle_common([0, 20, 20, 0, 0, 0], [0, 40, 0, 0, 0, 0], 100, 2000, 0, 50, coord=1)),
    ("move_circle", ("move", "circle", "250", "50", "200", "3.1416", "0", "0", "250", "0", "250", "3.1416", "0", "0",
      "--axis-angle", "--radians"),
     lambda c: c.move_circle_common([250, 50, 200, 3.1416, 0, 0], [250, 0, 250, 3.1416, 0, 0], 100, 2000, 0, 100,
                                    is_axis_angle=True)),
    ("move_circle", ("move", "circle", "0", "20", "20", "0", "0", "0", "0", "40", "0", "0", "0", "0", "--tool", "--axis-angle",
      "--check-from", "plan"),
     lambda c: c.move_circle_common([0, 20, 20, 0, 0, 0], [0, 40, 0, 0, 0, 0], 100, 2000, 0, 100, coord=1,
                                    is_axis_angle=True, only_check_type=2)),
]]


@pytest.mark.parametrize("case", CASES, ids=[f"{c.entry}: {' '.join(c.args)}" for c in CASES])
def test_frames(tmp_path, case):
    check_frames(tmp_path, case)


# rows compared by a test of their own in this file
OWN_TESTS = {
    "move_arc_lines": "test_move_lines_sends_the_sdks_move_arc_lines",
    "register_feedback_callback": "test_the_feedback_stream_shows_the_frames_the_sdks_feedback_callback_gets",
    "open_lite6_gripper": "test_the_lite6_gripper_rows_send_the_sdks_writes",
    "close_lite6_gripper": "test_the_lite6_gripper_rows_send_the_sdks_writes",
    "stop_lite6_gripper": "test_the_lite6_gripper_rows_send_the_sdks_writes",
    "set_servo_attach": "test_set_servo_attach_is_enable_joint",
    "set_mode": "test_mode_set_detection_param_is_set_modes_second_byte",
}


def _lite6_gripper(cmd, entry: str, sync: bool) -> None:
    """The SDK's open/close/stop_lite6_gripper (its own body) on a bare command object."""
    import inspect
    from types import SimpleNamespace

    from xarm.x3.gpio import GPIO
    from xarm.x3.gripper import Gripper

    body = inspect.unwrap(getattr(Gripper, entry))
    set_tgpio = inspect.unwrap(GPIO.set_tgpio_digital)
    fake = SimpleNamespace(arm_cmd=cmd, log_api_info=lambda *a, **k: None, version_is_ge=lambda *v: True)
    fake.set_tgpio_digital = lambda ionum, value, delay_sec=0, sync=True: set_tgpio(fake, ionum, value, delay_sec, sync)
    body(fake, sync=sync)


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


@pytest.mark.parametrize("detection,param", [("off", 1), ("on", 0)])
def test_mode_set_detection_param_is_set_modes_second_byte(tmp_path, detection, param):
    # set_mode(2, detection_param=N) on fw >= 1.10.0: SET_MODE with both bytes; then lite6's own
    # SET_STATE 0 (ready) and the state read it reports
    mine = ours(tmp_path, "mode", "set", "teach", "--detection-param", detection)
    same(mine[:1], capture(lambda c: c.set_mode(2, param)))
    same(mine[1:], capture(lambda c: (c.set_state(0), c.get_state())))


# move_arc_lines: the SDK's real XArmAPI body (the calibration line and its wait, the joints read
# there, the first pause, each round's joint move back and its blended lines, the repeat pauses)
# and `lite6 move lines` each start from the same joints on one simulator; the motion requests
# reaching it (registers 21-24, 26 with their parameters) must be equal. The joint move back
# carries the joints each side read after the calibration line: equal only if both got there.
MOTION = {21, 22, 23, 24, 26}
START = [0.0, 10.0, 40.0, 0.0, 30.0, 0.0]  # deg
P1, P2, P3 = [250.0, 0.0, 200.0, 180.0, 0.0, 0.0], [250.0, 80.0, 200.0, 180.0, 0.0, 0.0], \
    [200.0, 80.0, 250.0, 180.0, 0.0, 0.0]


def _from_start(sdk: Guarded) -> None:
    make_ready(sdk)
    assert sdk.set_servo_angle(angle=START, speed=60, mvacc=500, wait=True, timeout=10) == 0


def _floats(data: bytes) -> tuple[float, ...]:
    return struct.unpack(f"<{len(data) // 4}f", data)


def _motion(server: Sim, mark) -> list[tuple[int, bytes]]:
    requests, _ = server.trace.since(mark)
    return [(r[0], r[3]) for r in requests if r[0] in MOTION]


@pytest.mark.parametrize("sdk_kwargs,cli", [
    # three poses, radius 10 on each (the first one's too: the calibration line gets it), two rounds
    ({"paths": [P1 + [10], P2 + [10], P3 + [10]], "times": 2, "repeat_pause_time": 0.5},
     ["--radius", "10", "--times", "2", "--repeat-pause", "0.5"]),
    # no radius: the calibration line unblended (-1), the rounds' lines radius 0; no first pause
    ({"paths": [P1, P2], "first_pause_time": 0}, ["--first-pause", "0"]),
    # one radius per pose, no calibration: lines from where the arm is, no joint move back
    ({"paths": [P1 + [0], P2 + [5]], "automatic_calibration": False, "speed": 150, "mvacc": 1500},
     ["--radius", "0", "--radius", "5", "--no-calibrate", "--speed", "150", "--acc", "1500"]),
])
def test_move_lines_sends_the_sdks_move_arc_lines(arm: Guarded, sim: Sim, tmp_path, sdk_kwargs, cli):  # noqa: F811
    _from_start(arm)
    mark = sim.trace.mark()
    arm.move_arc_lines(**sdk_kwargs, wait=True)
    assert arm.error_code == 0
    theirs = _motion(sim, mark)

    _from_start(arm)
    mark = sim.trace.mark()
    poses = [str(v) for p in sdk_kwargs["paths"] for v in p[:6]]
    result, env = invoke(["-r", f"tcp://127.0.0.1:{sim.port}", "move", "lines", *poses, *cli],
                         private_env(tmp_path))
    assert result.exception is None and result.exit_code == 0, env.stderr.getvalue()
    ours = _motion(sim, mark)
    assert [r for r, _ in ours] == [r for r, _ in theirs]
    for (register, mine), (_, sdk) in zip(ours, theirs):
        if register == 23:  # the joints each side read at pose 1: equal to the simulator's float noise
            assert mine[28:] == sdk[28:]  # speed, acc, mvtime
            assert max(abs(a - b) for a, b in zip(_floats(mine[:28]), _floats(sdk[:28]))) < 1e-6
        else:
            assert mine == sdk, register
    if sdk_kwargs.get("automatic_calibration", True):  # the joint move back: where pose 1 was reached
        assert any(r == 23 for r, _ in ours)
    code, pose = arm.get_position()
    assert code == 0 and math.dist(pose[:3], sdk_kwargs["paths"][-1][:3]) < 0.1, pose


def test_the_feedback_stream_shows_the_frames_the_sdks_feedback_callback_gets(arm: Guarded, sim: Sim,  # noqa: F811
                                                                              tmp_path):
    # the SDK: set_feedback_type(3), register_feedback_callback, a line (no wait: the SDK's own wait
    # sets the mask itself); lite6: --feedback start,finish on the same line, each frame a JSON line
    import json

    target = [250.0, 40.0, 210.0, 180.0, 0.0, 0.0]
    _from_start(arm)
    got: list[bytes] = []
    assert arm.set_feedback_type(3) == 0
    assert arm.register_feedback_callback(lambda data: got.append(bytes(data)))
    try:
        assert arm.set_position(*target, speed=100, wait=False) == 0
        assert wait_until(lambda: len(got) >= 2, 10.0), got
    finally:
        arm.release_feedback_callback()
        arm.set_feedback_type(0)
    # the SDK's documented layout: data[8] type, data[9] funcode, data[12] code
    theirs = [(d[8], d[9], d[12]) for d in got]

    _from_start(arm)
    result, env = invoke(["-r", f"tcp://127.0.0.1:{sim.port}", "--json", "--feedback", "start,finish",
                          "move", "line", *map(str, target)], private_env(tmp_path))
    assert result.exception is None and result.exit_code == 0, env.stderr.getvalue()
    lines = [json.loads(x) for x in env.stderr.getvalue().splitlines() if x.startswith('{"feedback"')]
    types = {"start": 1, "finish": 2}
    ours = [(types[d["feedback"]], d["register"], d["code"]) for d in lines]
    assert theirs == [(1, 21, 0), (2, 21, 0)]
    assert ours == theirs
