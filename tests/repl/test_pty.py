"""End-to-end: `lite6 shell` in a real pseudo-terminal on the embedded simulator."""

from __future__ import annotations

import json
import os
import re
import shlex
import sys

import click
import pexpect  # noqa: F401  (a test dependency: the real pseudo-terminal)

from .pty_term import Term  # noqa: E402


def test_shell_in_a_real_terminal(tmp_path):
    env = {k: v for k, v in os.environ.items() if not k.startswith("LITE6_")}
    env.update(XDG_STATE_HOME=str(tmp_path / "state"), XDG_CONFIG_HOME=str(tmp_path / "config"),
               LITE6_SIM_SPEED="5", TERM="xterm", HOME=str(tmp_path), LITE6_SIM_INPROCESS="1")
    env.pop("NO_COLOR", None)
    with Term([sys.executable, "-m", "lite6cli", "shell"], env) as term:
        # the first prompt names the target and the state; the status bar says the same
        term.expect(r"lite6 shell on sim://default")
        term.expect(r"sim://default stopped>")
        term.expect(r"state 4 stopped \| mode 0 position \| err 0 warn 0 \| J \(deg\) 0\.0 0\.0 0\.0 0\.0 0\.0 0\.0")

        # a move, and the status bar changes with it
        term.sendline("enable")
        term.expect(r"motors enabled")
        term.expect(r"sim://default standby>")
        term.sendline("move joint 30 0 30 0 30 0 --speed 90")
        term.expect(r"move joint done")
        term.expect(r"state 2 standby \| mode 0 position \| err 0 warn 0 \| "
                    r"J \(deg\) 30\.0 0\.0 30\.0 0\.0 30\.0 0\.0 \| gripper")

        # Tab: a menu of completions with their help beside them; Ctrl-C clears the line
        term.send("mo\t")
        term.expect(r"monitor\s+A live dashboard of state, joints, pose and IO")
        term.send("\x03")
        term.settle(0.2)

        # Ctrl-C during a long move: the arm stops, the shell returns to its prompt
        term.sendline("move joint -90 0 30 0 30 0 --speed 20")  # 120 deg at 20 deg/s: 6 s simulated
        term.expect(r"moving \[")
        term.settle(0.3)
        term.send("\x03")
        term.expect(r"interrupted; the arm is stopped \(state 4\)")
        term.expect(r"sim://default stopped>")
        term.sendline("--json status")
        status = json.loads(term.expect(r'\{"target": .*?"units": \{[^}]*\}\}').group(0))
        assert status["state"] == 4
        assert -90 + 5 < status["joints"][0] < 30 - 5  # stopped well short of its target

        # Ctrl-D leaves
        term.expect(r"stopped>")
        term.send("\x04")
        assert term.wait_exit() == 0


def _groups(cmd: click.Group, path: tuple[str, ...] = ()) -> list[tuple[tuple[str, ...], click.Group]]:
    """Every command group under `cmd`, at any depth, from the Click tree itself."""
    out = []
    ctx = click.Context(cmd)
    for name in cmd.list_commands(ctx):
        sub = cmd.get_command(ctx, name)
        if isinstance(sub, click.Group):
            out += [((*path, name), sub), *_groups(sub, (*path, name))]
    return out


def _pty_env(tmp_path, **extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("LITE6_")}
    env.update(XDG_STATE_HOME=str(tmp_path / "state"), XDG_CONFIG_HOME=str(tmp_path / "config"),
               LITE6_SIM_SPEED="50", TERM="xterm", HOME=str(tmp_path), LITE6_SIM_INPROCESS="1", **extra)
    env.pop("NO_COLOR", None)
    return env


def test_every_line_stays_on_the_shells_target(tmp_path):
    """Group names alone, `shell`, `-r`, bare `lite6` and `--help` in a line: help or a refusal,
    never a second shell, and the next line still runs on the target the shell was started with
    (LITE6_ROBOT names another one, to show the process environment does not redirect lines)."""
    from lite6cli.cli.main import cli

    prompt = r"sim://ptyx (stopped|standby)>"
    with Term([sys.executable, "-m", "lite6cli", "-r", "sim://ptyx", "shell"],
                _pty_env(tmp_path, LITE6_ROBOT="sim://elsewhere"), cols=140) as term:
        term.expect(r"lite6 shell on sim://ptyx")
        term.expect(prompt)
        for path, group in _groups(cli):
            line = " ".join(path)
            term.sendline(line)
            if not group.invoke_without_command:  # `mode`, `state`, `errors` alone show their value
                term.expect(rf"Usage: lite6 {line} \[OPTIONS\] COMMAND \[ARGS\]\.\.\.")
                term.expect(r"Commands:")
            term.expect(prompt)
        for line in ("shell", "--json shell", "-v shell"):
            term.sendline(line)
            term.expect(r"this is the shell already")
            term.expect(prompt)
        for line in ("-r sim://elsewhere status", "--robot=sim://elsewhere enable", "-r tcp://127.0.0.1:24001 info"):
            term.sendline(line)
            term.expect(r"error: -r/--robot cannot change the target inside the shell \(it runs on sim://ptyx\)")
            term.expect(r"hint: leave the shell and start `lite6 -r \S+ shell` for that arm")
            term.expect(prompt)
        term.sendline("-r sim://ptyx state")  # naming the shell's own target is fine (a pasted line)
        term.expect(r"4 stopped")
        term.expect(prompt)
        for line in ("lite6", "--help", "lite6 -h"):
            term.sendline(line)
            if line != "lite6":
                term.expect(r"Usage: lite6 \[OPTIONS\] COMMAND \[ARGS\]\.\.\.")
            term.expect(prompt)
        term.sendline("enable")
        term.expect(r"motors enabled")
        term.expect(r"sim://ptyx standby>")
        term.sendline("status")
        term.expect(r"target[\s│]+sim://ptyx\s")
        term.expect(r"sim://ptyx standby>")
        assert term.text.count("lite6 shell on") == 1  # no second shell ever started
        assert not re.search(r"sim://(elsewhere|default) (stopped|standby)>", term.text)
        term.send("\x04")
        assert term.wait_exit() == 0
    assert (tmp_path / "state" / "lite6" / "sim" / "ptyx.json").exists()  # the shell's simulator saved...
    assert not (tmp_path / "state" / "lite6" / "sim" / "elsewhere.json").exists()  # ...and no other


def test_bare_lite6_on_a_terminal_is_the_shell(tmp_path):
    # stdout a terminal but stdin not: the help, as when piped
    term = Term(["/bin/sh", "-c", f"exec {shlex.quote(sys.executable)} -m lite6cli < /dev/null"], _pty_env(tmp_path), cols=140)
    term.expect(r"Usage: lite6 \[OPTIONS\] COMMAND \[ARGS\]\.\.\.")
    term.expect(r"Commands:")
    assert term.wait_exit() == 0
    assert "lite6 shell on" not in term.text
    with Term([sys.executable, "-m", "lite6cli"], _pty_env(tmp_path, LITE6_ROBOT="sim://bare"), cols=140) as term:
        term.expect(r"lite6 shell on sim://bare")
        term.expect(r"sim://bare stopped>")
        term.send("\x04")
        assert term.wait_exit() == 0
