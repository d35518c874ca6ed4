"""Nothing ends the shell but exit, quit or Ctrl-D: every failure is printed and the next line runs."""

from __future__ import annotations

import pytest

import lite6cli.cli.commands.status as status_module

BAD_LINES = [
    ("'unclosed quote", 2, "bad quoting"),
    ("frobnicate", 2, "No such command 'frobnicate'"),
    ("move joint 1 2", 2, "takes 6 values"),
    ("move joint 999 0 0 0 0 0", 2, "outside the allowed range"),
    ("move joint 10 0 0 0 0 0", 4, "not ready to move"),  # the controller refuses: motors are off
    (":frobnicate", 2, "unknown meta-command"),
    (":json maybe", 2, "expected on or off"),
    (":pose go nowhere", 2, "no pose named 'nowhere'"),
    ("shell", 2, "the shell already"),
]


@pytest.mark.parametrize("line,code,message", BAD_LINES, ids=[b[0] for b in BAD_LINES])
def test_each_failure_prints_and_the_next_line_runs(shell, line, code, message):
    assert shell(line) == code
    assert message in shell.err
    shell.take()
    assert shell("state") == 0 and "stopped" in shell.out


def test_a_bug_in_a_command_is_an_internal_error_not_a_crash(shell, monkeypatch):
    def broken(env):
        raise RuntimeError("boom")

    monkeypatch.setattr(status_module, "status_data", broken)
    assert shell("status") == 1
    assert "internal error: RuntimeError: boom" in shell.err
    assert shell("state") == 0


def test_a_command_calling_sys_exit_does_not_end_the_shell(shell, monkeypatch):
    def leaves(env):
        raise SystemExit(7)

    monkeypatch.setattr(status_module, "status_data", leaves)
    assert shell("status") == 7
    assert shell("state") == 0


def test_errors_in_json_mode_are_json(shell):
    shell(":json on")
    shell.take()
    assert shell("frobnicate") == 2
    assert '"error": {"kind": "usage"' in shell.out
    shell.take()
    assert shell("'bad") == 2
    assert '"kind": "usage"' in shell.out


def test_only_exit_quit_or_ctrl_d_end_the_interactive_shell(shell, monkeypatch):
    monkeypatch.setattr(status_module, "status_data", lambda env: 1 / 0)
    lines = [b[0] for b in BAD_LINES] + ["status", "state"]
    code = shell.interact("".join(line + "\r" for line in lines) + "exit 0\r" + "state\r")
    assert code == 0
    assert "internal error: ZeroDivisionError" in shell.err
    assert shell.out.count("4 stopped") == 1  # the `state` before exit ran; the one after did not
    assert shell.interact("state\r\x04") == 0  # and Ctrl-D (on an empty line) leaves with 0
