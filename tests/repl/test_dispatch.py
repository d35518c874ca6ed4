"""Lines run through the Click tree, on one connection held for the whole session."""

from __future__ import annotations

import json

import pytest

from lite6cli.repl.session import ExitShell

from .conftest import Shell


def test_lines_are_tree_commands_on_one_held_connection(shell):
    assert shell("enable") == 0
    arm = shell.session.current_arm()
    assert arm is not None and arm.conn.keepalive_running  # keep-alive runs for the session
    assert shell("move joint 10 0 20 0 20 0 --speed 90") == 0
    assert shell("get joints") == 0
    assert "10, 0, 20, 0, 20, 0" in shell.out
    assert shell.session.current_arm() is arm  # the same connection for every line
    assert not arm.conn.closed


def test_motion_state_carries_over_between_lines_without_saving(shell):
    shell("enable")
    shell("move joint --no-wait 0 0 30 0 30 0 --speed 90")
    assert shell("move joint 0 0 0 0 0 0 --speed 90") == 0  # queued behind the first, in this session
    shell.take()
    shell("--json get joints")
    assert json.loads(shell.out)["joints"] == pytest.approx([0] * 6, abs=1e-3)


def test_global_options_last_one_line(shell):
    shell("enable")
    shell.take()
    assert shell("--json state") == 0
    assert json.loads(shell.out)["state"] == 2
    shell.take()
    shell("state")
    assert shell.out.startswith("2 standby")
    shell.take()
    assert shell("--radians move joint 0.5 0 0 0 0 0 --speed 1.5") == 0
    shell.take()
    shell("get joints")
    assert shell.out.startswith("28.64")  # degrees again


def test_a_pasted_lite6_prefix_and_help(shell, capsys):
    assert shell("lite6 state") == 0
    assert "stopped" in shell.take()[0]
    assert shell("help move") == 0  # Click prints help on the process's stdout
    assert "Usage: lite6 move" in capsys.readouterr().out
    shell.take()
    assert shell("help") == 0
    assert ":pose save" in shell.out and "F2" in shell.out and "move" in shell.out


def test_comments_and_blank_lines_do_nothing(shell):
    assert shell("") == 0 and shell("   ") == 0 and shell("# a comment") == 0
    assert shell.out == ""


def test_exit_and_quit_end_the_session(shell):
    for line, code in (("exit", 0), ("quit", 0), ("exit 3", 3)):
        with pytest.raises(ExitShell) as info:
            shell(line)
        assert info.value.code == code


def test_a_line_for_another_target_uses_its_own_connection(shell, environ):
    shell("enable")
    arm = shell.session.current_arm()
    assert shell("-r sim://other enable") == 0
    assert shell("-r sim://other move joint 5 0 0 0 0 0 --speed 90") == 0
    assert shell.session.current_arm() is arm and not arm.conn.closed
    shell.take()
    shell("--json get joints")
    assert json.loads(shell.out)["joints"][0] == pytest.approx(0, abs=1e-6)  # the session's arm did not move
    other = Shell(environ)
    other("-r sim://other --json get joints")
    assert json.loads(other.out)["joints"][0] == pytest.approx(5, abs=1e-3)
    other.close()


def test_dry_run_on_one_line_never_moves_the_held_arm(shell):
    shell("enable")
    assert shell("--dry-run move joint 40 0 0 0 0 0") == 0
    assert "->" in shell.err  # the frames are shown
    shell.take()
    shell("--json get joints")
    assert json.loads(shell.out)["joints"][0] == pytest.approx(0, abs=1e-6)


def test_trace_on_one_line(shell):
    shell("enable")
    shell.take()
    shell("--trace state")
    assert "-> " in shell.err and "get_state" in shell.err
    shell.take()
    shell("state")
    assert "->" not in shell.err


def test_the_shell_is_not_nested(shell):
    assert shell("shell") == 2
    assert "already" in shell.err


def test_the_session_timeout_applies_to_every_line(environ):
    s = Shell(environ, timeout=7.5)
    s("state")
    assert s.session.current_arm().conn.timeout == 7.5
    s("--timeout 1 state")
    assert s.session.current_arm().conn.timeout == 7.5  # restored after the line
    s.close()



def test_sim_fault_in_the_shell_reaches_the_sessions_simulator(shell):
    """`sim fault` on the embedded target faults the simulator the shell holds, not a copy of it."""
    assert shell("enable") == 0
    assert shell("sim fault estop") == 0
    shell.take()
    assert shell("--json status") == 0
    assert json.loads(shell.out)["error_code"] == 1
    assert shell("recover") == 0
