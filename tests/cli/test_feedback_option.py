"""`lite6 --feedback TYPES`: register 254 set on the command's own connection before anything else,
and each feedback frame of its tasks on stderr as it is read. Frames against the SDK's:
tests/interop/test_strict_rows.py."""

from __future__ import annotations

import json

from tests.helpers import private_env
from tests.inprocess import runner, sent_registers, traced

LINE = ["move", "line", "250", "0", "220", "180", "0", "0"]


def test_each_frame_of_the_commands_tasks_is_shown_as_it_comes(tmp_path):
    env = private_env(tmp_path)
    assert runner(env)("recover")[0] == 0
    _, err = traced(env, "--feedback", "start,finish", *LINE)
    regs = sent_registers(err)
    assert regs[1:3] == [254, 21], regs  # after the handshake, the mask first, then the move
    shown = [x for x in err.splitlines() if x.startswith("feedback: ")]
    assert shown[0].startswith("feedback: start of move_line (21), request ") and ", code 0, " in shown[0], shown
    assert shown[1].startswith("feedback: finish of move_line (21), request "), shown
    code, _, err = runner(env)("--json", "--feedback", "finish", "move", "line", "250", "0", "200", "180", "0", "0")
    rows = [json.loads(x) for x in err.splitlines() if x.startswith("{")]
    assert code == 0 and [(r["feedback"], r["register"], r["code"], r["discarded"]) for r in rows] == \
        [("finish", 21, 0, False)]


def test_without_it_or_off_no_mask_is_sent(tmp_path):
    env = private_env(tmp_path)
    for args in ((), ("--feedback", "off")):
        _, err = traced(env, *args, "state")
        assert 254 not in sent_registers(err) and "feedback:" not in err


def test_an_unknown_type_exits_2_and_sends_nothing(tmp_path):
    _, err = traced(private_env(tmp_path), "--feedback", "start,ends", *LINE, code=2)
    assert "'ends' is not a feedback type; use start, finish, trigger" in err
    assert sent_registers(err) == []
