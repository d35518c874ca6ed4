"""docs/COVERAGE.md's get_servo_angle and set_servo_angle rows: the arguments beyond the defaults.

`get_servo_angle(servo_id=None, is_radian=None, is_real=False)`: is_real=True makes the SDK ask
GET_JOINT_POS with num 1 (its get_joint_states(num=1), fw >= 1.9.110: the measured positions)
instead of the plain request; servo_id=N sends the plain (or num 1) request and picks joint N from
the seven it reads. `lite6 get joints --real` and `--joint N` must send the same.

`set_servo_angle(servo_id=N, angle=X, ...)`: one joint. The SDK fills the six in from its last
commanded angles (`_last_angles`, synced from the arm's joints when it connects) with joint N
replaced, on firmware before 2.4.101; from 2.4.101 it sends +inf for the others instead, which the
controller takes as "keep this joint" (the simulator does, sim/handlers/moves.py `_keep`).
`lite6 move joint --joint N X` reads the arm's joints and sends them with joint N replaced: the
older firmware's bytes whenever the SDK's last commanded angles are where the arm is (compared
here with the SDK's own body on a 2.4.0 controller); on a 2.5.5 controller (the simulator) the SDK
sends inf where lite6 sends the joints it read, and both end at the same joints (the test below).
With relative=True both send zeros for the other joints (the SDK's relative body skips None).
While the arm moves, where it is is not where its last commanded move ends: lite6 refuses the
one-joint form then (exit 2) rather than send joints the SDK would not.

The SDK's bodies run on a bare command object (`_sdk_body`), past their connection checks, with a
six-axis arm connected in degrees: the SDK's own conversions, fill-ins and register choice.
"""

from __future__ import annotations

import inspect
import math
import struct
from types import SimpleNamespace

import pytest

from tests.helpers import private_env
from tests.inprocess import invoke

from .row_cases import Frames, Shown, check_frames, check_shown
from .sdk_frames import capture
from .test_sdk_against_sim import Guarded, Sim, arm, make_ready, sim, wait_until  # noqa: F401 (the SDK on a simulator, as fixtures)

R = math.radians
MOVE_JOINT, GET_JOINT_POS = 23, 42
J_AT = [12.0, 25.0, 40.0, 5.0, 20.0, -15.0]  # deg: every joint away from 0, so a dropped fill-in shows


def _fake(cmd, version: tuple[int, int, int], last: list[float] | None = None) -> SimpleNamespace:
    """What the SDK's joint bodies read of `self`: a six-axis arm on firmware `version`, its last
    commanded angles `last` (rad; zeros by default), the SDK's default joint speed and acc."""
    from xarm.x3.xarm import XArm

    fake = SimpleNamespace(
        arm_cmd=cmd, axis=6, _default_is_radian=False, _only_check_type=0, _support_feedback=False,
        _fb_key_transid_map={}, _check_joint_limit=False, _stream_type="socket", _enable_report=False,
        _last_angles=[*(last or [0.0] * 6)][:6] + [0.0], _angles=[0.0] * 7,
        _last_joint_speed=R(20), _last_joint_acc=R(500), _min_joint_speed=1e-4, _min_joint_acc=1e-4,
        _mvtime=0, _is_set_move=False, _only_check_result=0, _has_motion_cmd=False,
        version_is_ge=lambda *v: version >= tuple(v), log_api_info=lambda *a, **k: None,
        _check_code=lambda code, *a, **k: code, get_is_moving=lambda: False,
        _XArm__wait_sync=lambda: 0, _XArm__update_joint_motion_params=lambda *a, **k: None)
    for name in ("_set_servo_angle_absolute", "_set_servo_angle_relative", "_is_out_of_joint_range",
                 "_XArm__get_joint_motion_params", "_gen_feedback_key", "_get_feedback_transid"):
        setattr(fake, name, (lambda f: lambda *a, **k: f(fake, *a, **k))(inspect.unwrap(getattr(XArm, name))))
    return fake


def _get_servo_angle(cmd, **kwargs):
    """The SDK's get_servo_angle body (fw 2.5.5, past 1.9.110) on a bare command object."""
    from xarm.x3.xarm import XArm

    return inspect.unwrap(XArm.get_servo_angle)(_fake(cmd, (2, 5, 5)), **kwargs)


def _set_servo_angle(cmd, last: list[float] | None = None, version=(2, 4, 0), **kwargs):
    """The SDK's set_servo_angle body on a bare command object: firmware 2.4.0 (before the inf
    fill-ins), its last commanded angles `last` (rad)."""
    from xarm.x3.xarm import XArm

    code = inspect.unwrap(XArm.set_servo_angle)(_fake(cmd, version, last), **kwargs)
    assert code == 0, code


CASES = [
    # is_real=True: GET_JOINT_POS with num 1; servo_id: the same request, one joint picked
    Frames("get_servo_angle", ("get", "joints", "--real"), lambda c: _get_servo_angle(c, is_real=True)),
    Frames("get_servo_angle", ("get", "joints", "--joint", "3"), lambda c: _get_servo_angle(c, servo_id=3)),
    Frames("get_servo_angle", ("get", "joints", "--real", "--joint", "5"),
           lambda c: _get_servo_angle(c, servo_id=5, is_real=True)),
    # servo_id=N: MOVE_JOINT with the others from the last commanded angles: a dry run's joints
    # read 0, the SDK's last angles 0 too; lite6's read of them comes first (contains)
    Frames("set_servo_angle", ("move", "joint", "--joint", "3", "45", "--speed", "30", "--acc", "600", "--no-wait"),
           lambda c: _set_servo_angle(c, servo_id=3, angle=45, speed=30, mvacc=600), match="contains"),
    Frames("set_servo_angle", ("move", "joint", "--joint", "6", "-30", "--radius", "5", "--no-wait"),
           lambda c: _set_servo_angle(c, servo_id=6, angle=-30, radius=5), match="contains"),
    Frames("set_servo_angle", ("--radians", "move", "joint", "--joint", "1", "0.5", "--speed", "0.4", "--no-wait"),
           lambda c: _set_servo_angle(c, servo_id=1, angle=0.5, speed=0.4, is_radian=True), match="contains"),
    # relative=True: MOVE_RELATIVE, the others 0, nothing read first (equal)
    Frames("set_servo_angle", ("move", "joint", "--joint", "2", "-10", "--relative", "--speed", "15", "--no-wait"),
           lambda c: _set_servo_angle(c, servo_id=2, angle=-10, relative=True, speed=15)),
]


def _ok(ret):
    code, value = ret
    assert code == 0, ret
    return value


SHOWN = [
    Shown("get_servo_angle", ("get", "joints", "--real"), lambda d: d["joints"],
          lambda a: _ok(a.get_servo_angle(is_real=True))[:6]),
    Shown("get_servo_angle", ("get", "joints", "--joint", "3"), lambda d: d["angle"],
          lambda a: _ok(a.get_servo_angle(servo_id=3))),
    Shown("get_servo_angle", ("get", "joints", "--real", "--joint", "6"), lambda d: d["angle"],
          lambda a: _ok(a.get_servo_angle(servo_id=6, is_real=True))),
]

OWN_TESTS = {
    "set_servo_angle": "test_one_joint_move_sends_the_arms_joints_and_ends_where_the_sdks_does",
}


@pytest.mark.parametrize("case", CASES, ids=[f"{c.entry}: {' '.join(c.args)}" for c in CASES])
def test_frames(tmp_path, case):
    check_frames(tmp_path, case)


def _pose(sdk: Guarded, joints: list[float]) -> None:
    if max(abs(a - b) for a, b in zip(_ok(sdk.get_servo_angle())[:6], joints)) > 0.01:
        make_ready(sdk)
        assert sdk.set_servo_angle(angle=joints, speed=60, mvacc=500, wait=True, timeout=10) == 0


@pytest.mark.parametrize("case", SHOWN, ids=[f"{c.entry}: {' '.join(c.args)}" for c in SHOWN])
def test_shown(arm: Guarded, sim: Sim, tmp_path, case):  # noqa: F811
    _pose(arm, J_AT)  # every joint away from 0: the wrong joint or unit cannot pass
    check_shown(arm, sim.port, tmp_path, case)


def test_the_sdk_cases_are_what_the_rows_say():
    # the SDK's own bodies choose as the docstring says: num 1 for is_real, and for one joint the
    # last angles before fw 2.4.101, +inf after
    (real,) = capture(lambda c: _get_servo_angle(c, is_real=True))
    assert real[6] == GET_JOINT_POS and real[7:] == b"\x01"
    (plain,) = capture(lambda c: _get_servo_angle(c, servo_id=3))
    assert plain[6] == GET_JOINT_POS and plain[7:] == b""
    at = [R(v) for v in J_AT]
    (old,) = capture(lambda c: _set_servo_angle(c, at, servo_id=3, angle=45))
    (new,) = capture(lambda c: _set_servo_angle(c, at, version=(2, 5, 5), servo_id=3, angle=45))
    old_q, new_q = struct.unpack("<7f", old[7:35]), struct.unpack("<7f", new[7:35])
    assert [round(math.degrees(v), 3) for v in old_q[:6]] == [*J_AT[:2], 45.0, *J_AT[3:]]
    assert math.isinf(new_q[0]) and round(math.degrees(new_q[2]), 3) == 45.0 and new_q[6] == 0.0


def test_one_joint_move_sends_the_arms_joints_and_ends_where_the_sdks_does(arm: Guarded, sim: Sim, tmp_path):  # noqa: F811
    # from J_AT (every joint away from 0), `move joint --joint 3 45` sends MOVE_JOINT with the joints
    # it read and J3 45: the SDK's bytes (fw 2.4.0) when its last commanded angles are the arm's
    # joints; the SDK on the simulator (fw 2.5.5) sends +inf for the others, and both arms end
    # at the same joints
    def lite6(*args: str) -> None:
        result, env = invoke(["-r", f"tcp://127.0.0.1:{sim.port}", *args], private_env(tmp_path))
        assert result.exit_code == 0, env.stderr.getvalue()

    _pose(arm, J_AT)
    at = sim.call(lambda c: list(c.s.joints))  # the arm's joints exactly (rad): the SDK's last angles
    mark = sim.trace.mark()
    lite6("move", "joint", "--joint", "3", "45", "--speed", "40", "--acc", "400")
    requests, _ = sim.trace.since(mark)
    regs = [r[0] for r in requests]
    assert GET_JOINT_POS in regs and regs.index(GET_JOINT_POS) < regs.index(MOVE_JOINT), regs
    mine = [r[3] for r in requests if r[0] == MOVE_JOINT]
    (theirs,) = capture(lambda c: _set_servo_angle(c, at, servo_id=3, angle=45, speed=40, mvacc=400))
    assert len(mine) == 1 and mine[0] == theirs[7:]
    ours_end = _ok(arm.get_servo_angle())[:6]
    assert all(abs(a - b) < 0.01 for a, b in zip(ours_end, [*J_AT[:2], 45.0, *J_AT[3:]])), ours_end

    _pose(arm, J_AT)
    mark = sim.trace.mark()
    assert arm.set_servo_angle(servo_id=3, angle=45, speed=40, mvacc=400, wait=True, timeout=10) == 0
    sdk_q = [r[3] for r in sim.trace.since(mark)[0] if r[0] == MOVE_JOINT]
    assert len(sdk_q) == 1 and sdk_q[0][:4] == struct.pack("<f", math.inf)  # J1: +inf, "keep it"
    sdk_end = _ok(arm.get_servo_angle())[:6]
    assert all(abs(a - b) < 0.01 for a, b in zip(sdk_end, ours_end)), (sdk_end, ours_end)



def test_one_joint_is_refused_while_motion_is_queued(arm: Guarded, sim: Sim, tmp_path):  # noqa: F811
    # the other joints come from where the arm is; while a move is under way that is not where they
    # will be (the SDK's last commanded angles are where it ends): refused, exit 2, nothing queued
    _pose(arm, J_AT)
    assert arm.set_servo_angle(servo_id=1, angle=60, speed=2, mvacc=500, wait=False) == 0
    assert wait_until(lambda: sim.call(lambda c: bool(c.current)), 5)
    try:
        mark = sim.trace.mark()
        result, env = invoke(["-r", f"tcp://127.0.0.1:{sim.port}", "move", "joint", "--joint", "3", "45"],
                             private_env(tmp_path))
        assert result.exit_code == 2 and "the arm is moving" in env.stderr.getvalue(), env.stderr.getvalue()
        assert MOVE_JOINT not in [r[0] for r in sim.trace.since(mark)[0]]
        assert sim.call(lambda c: bool(c.current))  # still under way: nothing was stopped either
    finally:
        assert arm.set_state(4) == 0
        make_ready(arm)
