"""`lite6 get joints --real / --joint N` and `lite6 move joint --joint N ANGLE` on the simulator:
one joint read or moved, the others where the arm is, every check of a joint move applied (limits,
the end of a relative move, the keep-out scene), bad input refused before anything is sent. Their
frames against the SDK's: tests/interop/test_rows_joints_args.py."""

from __future__ import annotations

import json

from tests.helpers import private_env
from tests.inprocess import runner, sent_registers, traced, traced_json

START = ["10", "20", "30", "0", "10", "-5"]
MOTION = {23, 24, 83}  # MOVE_JOINT, MOVE_JOINTB, MOVE_RELATIVE
GET_JOINT_POS = 42
TABLE = "margin: 10\nobjects:\n  table: {box: {center: [0, 0, -20], size: [1200, 1200, 40]}}\n"


def _at_start(env):
    run = runner(env)
    assert run("recover")[0] == 0
    assert run("move", "joint", *START)[0] == 0
    return run


def _joints(run) -> list[float]:
    code, out, err = run("--json", "get", "joints")
    assert code == 0, err
    return [round(v, 3) for v in json.loads(out)["joints"]]


def test_one_joint_moves_and_the_others_stay(tmp_path):
    env = private_env(tmp_path)
    run = _at_start(env)
    doc, err = traced_json(env, "move", "joint", "--joint", "3", "45")
    regs = [r for r in sent_registers(err) if r in MOTION | {GET_JOINT_POS}]
    assert regs[:2] == [GET_JOINT_POS, 23], regs  # the joints read, then one joint move
    assert _joints(run) == [10, 20, 45, 0, 10, -5]
    assert [round(v, 3) for v in doc["joints"]] == [10, 20, 45, 0, 10, -5]
    # an offset of one joint: MOVE_RELATIVE, nothing read for the others
    _, err = traced(env, "move", "joint", "--joint", "1", "-15", "--relative")
    assert [r for r in sent_registers(err) if r in MOTION] == [83]
    assert _joints(run) == [-5, 20, 45, 0, 10, -5]
    # in radians, and blended (MOVE_JOINTB)
    _, err = traced(env, "--radians", "move", "joint", "--joint", "6", "0.5", "--radius", "0")
    assert [r for r in sent_registers(err) if r in MOTION] == [24]
    assert _joints(run) == [-5, 20, 45, 0, 10, 28.648]


def test_get_joints_real_and_one_joint(tmp_path):
    env = private_env(tmp_path)
    run = _at_start(env)
    doc, err = traced_json(env, "get", "joints", "--real")
    assert "get_joint_pos num=1" in err  # the SDK's is_real=True request
    assert [round(v, 3) for v in doc["joints"]] == [10, 20, 30, 0, 10, -5] and doc["real"] is True
    doc, err = traced_json(env, "get", "joints", "--joint", "6")
    assert "get_joint_pos num=" not in err  # servo_id alone: the plain request
    assert (doc["joint"], round(doc["angle"], 3), doc["units"]["angles"]) == (6, -5, "deg")
    code, out, _ = run("get", "joints", "--joint", "3", "--real")
    assert code == 0 and out.strip() == "30"
    code, out, _ = run("--radians", "get", "joints", "--joint", "2")
    assert code == 0 and out.strip() == "0.3491"  # as `get joints` shows them: 4 places


def test_bad_input_exits_2_and_sends_nothing(tmp_path):
    env = private_env(tmp_path)
    cases = [
        (("move", "joint", "--joint", "3"), "--joint 3 takes 1 angle, got 0"),
        (("move", "joint", "--joint", "3", "10", "20"), "--joint 3 takes 1 angle, got 2"),
        (("move", "joint", "--joint", "7", "10"), "'--joint': 7 is not in the range"),
        (("move", "joint", "--joint", "0", "10"), "'--joint': 0 is not in the range"),
        (("move", "joint", "--joint", "3", "400"), "J3 = 400 is outside the allowed range"),
        (("move", "joint", "--joint", "5", "nan"), "J5"),
        (("move", "joint", "1", "2"), "takes 6 values, got 2"),
        (("get", "joints", "--joint", "9"), "'--joint': 9 is not in the range"),
        (("get", "position", "--real"), "--real and --joint are for `get joints`"),
        (("get", "tcp-offset", "--joint", "2"), "--real and --joint are for `get joints`"),
    ]
    for args, words in cases:
        _, err = traced(env, *args, code=2)
        assert words in err, (args, err)
        assert sent_registers(err) == [], (args, err)  # not even the handshake


def test_the_end_and_the_scene_are_checked_before_the_move_is_sent(tmp_path):
    env = private_env(tmp_path)
    run = _at_start(env)
    # J3 at 30: an offset of 280 would end at 310, past its 300
    _, err = traced(env, "move", "joint", "--joint", "3", "280", "--relative", code=2)
    assert "J3 = 310.0 deg, outside the allowed range" in err and not MOTION & set(sent_registers(err)), err
    # J2 forward to 100 swings the wrist into the table: refused, the arm only read
    scene = tmp_path / "table.yaml"
    scene.write_text(TABLE)
    _, err = traced(env, "--scene", str(scene), "move", "joint", "--joint", "2", "100", code=2)
    assert "would hit 'table'" in err and "nothing was sent" in err, err
    assert not MOTION & set(sent_registers(err)), err
    assert _joints(run) == [10, 20, 30, 0, 10, -5]
    # the controller's check says it can (nothing moves), from the joints read
    doc, _ = traced_json(env, "move", "joint", "--joint", "4", "30", "--check-only")
    assert doc["can_move"] is True and _joints(run) == [10, 20, 30, 0, 10, -5]



def test_a_dry_run_of_one_joint_says_the_others_are_not_read(tmp_path):
    run = runner(private_env(tmp_path))
    code, _, err = run("--dry-run", "move", "joint", "--joint", "3", "45")
    assert code == 0, err
    assert "the joints other than J3 are read from the arm when it runs" in err
    code, _, err = run("--dry-run", "move", "joint", "--joint", "3", "5", "--relative")
    assert code == 0 and "other than J3" not in err, err  # a relative one sends 0 for them, as meant
