"""Lines run through the Click tree, on one connection held for the whole session."""

from __future__ import annotations

import io
import json
import time
from pathlib import Path

import click
import pytest

from lite6cli.repl.session import ExitShell

from .conftest import Shell


def test_lines_are_tree_commands_on_one_held_connection(shell):
    assert shell("enable") == 0
    arm = shell.session.link.current_arm()
    assert arm is not None and arm.conn.keepalive_running  # keep-alive runs for the session
    assert shell("move joint 10 0 20 0 20 0 --speed 90") == 0
    assert shell("get joints") == 0
    assert "10, 0, 20, 0, 20, 0" in shell.out
    assert shell.session.link.current_arm() is arm  # the same connection for every line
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


def test_a_line_cannot_change_the_target(shell, environ):
    shell("enable")
    arm = shell.session.link.current_arm()
    for line in ("-r sim://other enable", "--robot sim://other move joint 5 0 0 0 0 0 --speed 90",
                 "--robot=tcp://127.0.0.1:24002 info", "-r not//a:target state"):
        shell.take()
        assert shell(line) == 2, line
        assert "-r/--robot cannot change the target inside the shell (it runs on sim://default)" in shell.err
        assert "lite6 -r " in shell.err  # the hint: start a shell on that arm instead
    assert shell.session.link.current_arm() is arm and not arm.conn.closed
    assert not (Path(environ["XDG_STATE_HOME"]) / "lite6" / "sim" / "other.json").exists()  # never opened
    shell.take()
    assert shell("-r sim://default --json status") == 0  # naming the shell's own target is fine
    assert json.loads(shell.out)["target"] == "sim://default"


def test_lite6_robot_in_the_process_environment_does_not_redirect_lines(environ, monkeypatch):
    """Click reads LITE6_ROBOT again for every line; the line still runs on the session's target."""
    s = Shell(environ, robot="sim://mine")
    monkeypatch.setenv("LITE6_ROBOT", "sim://elsewhere")
    assert s("--json status") == 0
    assert json.loads(s.out)["target"] == "sim://mine"
    assert s.session.link.current_arm() is not None  # on the held connection
    s.close()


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
    for line in ("shell", "--json shell", "-v shell", "lite6 shell --keep-going"):
        shell.take()
        assert shell(line) == 2, line
        assert "this is the shell already" in shell.out + shell.err
    assert shell("shell --help") == 0  # its help is still there


def _groups(cmd: click.Group, path: tuple[str, ...] = ()) -> list[tuple[str, ...]]:
    ctx = click.Context(cmd)
    out = []
    for name in cmd.list_commands(ctx):
        sub = cmd.get_command(ctx, name)
        if isinstance(sub, click.Group):
            out += [(*path, name), *_groups(sub, (*path, name))]
    return out


def test_a_group_alone_prints_its_help_even_on_a_terminal(environ, monkeypatch):
    """On a terminal too, a group name alone is that group's help (or, for `mode`, `state` and
    `errors`, their reading), as in a script: never another shell."""
    from lite6cli.cli.main import cli

    monkeypatch.setattr("sys.stdin", io.StringIO())
    monkeypatch.setattr("sys.stdin.isatty", lambda: True)
    s = Shell(environ, interactive=True, stdout_isatty=True, stderr_isatty=True)
    groups = _groups(cli)
    assert ("gpio", "tool") in groups and ("move",) in groups  # the walk reaches nested groups
    started = []
    monkeypatch.setattr("lite6cli.repl.app.start", lambda *a, **k: started.append(a) or 0)
    for path in groups:
        s.take()
        assert s(" ".join(path)) == 0, path
        group = cli
        for name in path:
            group = group.get_command(click.Context(group), name)
        if not group.invoke_without_command:
            assert f"Usage: lite6 {' '.join(path)} [OPTIONS] COMMAND [ARGS]..." in s.out
    assert started == []
    s.close()


def test_the_other_global_options_apply_to_their_line_only(environ):
    """--json, --radians, --trace and --dry-run have their own tests above; --timeout is the
    line's while it runs, and -v is accepted (it changes nothing yet)."""
    s = Shell(environ, timeout=7.5)
    s("state")
    conn = s.session.link.current_arm().conn
    seen = []
    real = conn.request

    def request(*args, **kwargs):
        seen.append(conn.timeout)
        return real(*args, **kwargs)

    conn.request = request
    assert s("--timeout 1.5 state") == 0
    assert s("-v state") == 0
    assert seen[0] == 1.5 and seen[-1] == 7.5 and conn.timeout == 7.5
    s.close()


def test_the_session_timeout_applies_to_every_line(environ):
    s = Shell(environ, timeout=7.5)
    s("state")
    assert s.session.link.current_arm().conn.timeout == 7.5
    s("--timeout 1 state")
    assert s.session.link.current_arm().conn.timeout == 7.5  # restored after the line
    s.close()



def test_sim_inputs_in_the_shell_reach_the_sessions_simulator(shell):
    """`sim input` / `sim object` change the simulator the shell holds (and a timed one comes later)."""
    assert shell("sim input controller 3 1") == 0
    shell.take()
    assert shell("--json gpio controller get") == 0
    assert json.loads(shell.out)["inputs"][3] == 1
    assert shell("sim object on --after 0.01") == 0  # the shell's simulator keeps its clock
    shell.take()
    time.sleep(0.05)
    assert shell("enable") == 0
    assert shell("vacuum on --wait") == 0


def test_sim_fault_in_the_shell_reaches_the_sessions_simulator(shell):
    """`sim fault` on the embedded target faults the simulator the shell holds, not a copy of it."""
    assert shell("enable") == 0
    assert shell("sim fault estop") == 0
    shell.take()
    assert shell("--json status") == 0
    assert json.loads(shell.out)["error_code"] == 1
    assert shell("recover") == 4  # the button is still pressed
    assert shell("sim fault clear") == 0
    assert shell("recover") == 0
