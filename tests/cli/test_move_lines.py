"""`lite6 move lines`: a list of poses blended in rounds (the SDK's move_arc_lines), every pose
checked before anything is sent. Its frames against the SDK's: tests/interop/test_arc_lines_sdk.py."""

from __future__ import annotations

import json

from tests.helpers import private_env
from tests.inprocess import runner, sent_registers, traced, traced_json

A, B, C = ["250", "0", "200", "180", "0", "0"], ["250", "80", "200", "180", "0", "0"], ["200", "80", "250", "180", "0", "0"]
MOTION = {21, 22, 23, 24, 26}
TABLE = "margin: 10\nobjects:\n  table: {box: {center: [0, 0, -20], size: [1200, 1200, 40]}}\n"


def _ready(env):
    run = runner(env)
    assert run("recover")[0] == 0
    return run


def test_rounds_through_the_poses_end_at_the_last(tmp_path):
    env = private_env(tmp_path)
    _ready(env)
    doc, err = traced_json(env, "move", "lines", *A, *B, *C, "--radius", "5", "--times", "2")
    assert doc["poses"] == 3 and doc["rounds"] == 2 and doc["waited"] is True
    assert [round(v, 2) for v in doc["pose"][:3]] == [200, 80, 250] and abs(abs(doc["pose"][3]) - 180) < 0.01
    # the calibration line, the joints read, the first pause, then per round a joint move back and three lines
    regs = [r for r in sent_registers(err) if r in MOTION | {42}]
    assert regs[:3] == [21, 42, 26] and [r for r in regs[3:] if r != 42] == [23, 21, 21, 21] * 2


def test_bad_input_exits_2_and_sends_nothing(tmp_path):
    env = private_env(tmp_path)
    cases = [
        ((*A, "250", "0"), "six numbers each"),
        ((*A, "900", "0", "200", "180", "0", "0"), "pose 2 of 2"),
        ((*A, *B, *C, "--radius", "1", "--radius", "2"), "--radius given 2 times for 3 poses"),
        ((*A, "--radius", "-3"), "--radius"),
        ((*A, "--times", "-1"), "--times"),
        ((*A, "--repeat-pause", "nan"), "--repeat-pause"),
        ((), "at least one pose"),
    ]
    for args, words in cases:
        _, err = traced(env, "move", "lines", *args, code=2)
        assert words in err, (args, err)
        assert sent_registers(err) == [], (args, err)  # not even the handshake


def test_a_pose_in_the_keepout_scene_is_refused_before_the_first_line_is_sent(tmp_path):
    env = private_env(tmp_path)
    run = _ready(env)
    assert run("move", "line", *A)[0] == 0
    scene = tmp_path / "table.yaml"
    scene.write_text(TABLE)
    # the third line grazes the table: nothing moves, not even the first two
    _, err = traced(env, "--scene", str(scene), "move", "lines", *B, *C, "300", "0", "45", "180", "0", "0", code=2)
    assert "would hit 'table'" in err and "nothing was sent" in err, err
    assert not MOTION & set(sent_registers(err)), err
    code, out, _ = run("--json", "get", "position")
    assert [round(v, 2) for v in json.loads(out)["position"]][:3] == [250, 0, 200]
    # the same poses without the grazing one run
    assert run("--scene", str(scene), "move", "lines", *B, *C)[0] == 0
