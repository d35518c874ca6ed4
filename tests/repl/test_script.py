"""Script mode (stdin is not a terminal), `lite6 shell` as a command, and bare `lite6`."""

from __future__ import annotations

import io
import json
import os
import subprocess
import sys

import pytest

import lite6cli.repl.app as app_module
from lite6cli.app.env import Environment
from lite6cli.cli.main import run


def process_env(environ: dict[str, str]) -> dict[str, str]:
    return {k: v for k, v in os.environ.items() if not k.startswith("LITE6_")} | {"LITE6_SIM_INPROCESS": "1"} | environ


def run_script(script: str, environ: dict[str, str], argv: list[str] = ("shell",), *,
               monkeypatch) -> tuple[int, str, str]:
    """`lite6 ARGV` in-process with `script` on stdin (not a terminal)."""
    monkeypatch.setattr(sys, "stdin", io.StringIO(script))
    env = Environment(stdout=io.StringIO(), stderr=io.StringIO(), environ=environ)
    env.json = "--json" in argv
    code = run(list(argv), env)
    return code, env.stdout.getvalue(), env.stderr.getvalue()


def test_a_script_runs_line_by_line_without_prompt_or_colour(environ):
    script = "# set up\nenable\n\nmove joint 10 0 0 0 0 0 --speed 120\n:pose save a\nget joints\n"
    r = subprocess.run([sys.executable, "-m", "lite6cli", "shell"], input=script, capture_output=True, text=True,
                       env=process_env(environ), timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines()[-1] == "10, 0, 0, 0, 0, 0"
    assert "\x1b" not in r.stdout + r.stderr and ">" not in r.stdout  # no prompt, no colour
    assert "prompt_toolkit" not in r.stderr


def test_the_first_failure_ends_the_script_with_its_exit_code(environ, monkeypatch):
    code, out, err = run_script("state\nmove joint 10 0 0 0 0 0\nstate\n", environ, monkeypatch=monkeypatch)
    assert code == 4  # the controller refused: the motors are off
    assert out.count("4 stopped") == 1
    assert "stopped at line 2 (exit 4): move joint 10 0 0 0 0 0" in err


@pytest.mark.parametrize("line,code", [("frobnicate", 2), ("'unclosed", 2), (":pose go nowhere", 2),
                                       ("exit 5", 5), ("quit", 0)])
def test_exit_codes(environ, monkeypatch, line, code):
    assert run_script(f"{line}\nstate\n", environ, monkeypatch=monkeypatch)[0] == code


def test_keep_going_runs_every_line_and_exits_with_the_first_failure(environ, monkeypatch):
    code, out, err = run_script("frobnicate\nmove joint 10 0 0 0 0 0\nstate\n", environ,
                                ["shell", "--keep-going"], monkeypatch=monkeypatch)
    assert code == 2 and "4 stopped" in out and "not ready to move" in err


def test_json_scripts_print_one_document_per_command(environ, monkeypatch):
    code, out, _ = run_script("enable\nstate\nfrobnicate\n", environ, ["--json", "shell"],
                              monkeypatch=monkeypatch)
    docs = [json.loads(line) for line in out.splitlines()]
    assert code == 2 and docs[1]["state"] == 2 and docs[2]["error"]["kind"] == "usage"


def test_script_mode_does_not_import_prompt_toolkit(environ):
    code = ("import io, sys; sys.stdin = io.StringIO('state\\n:pose list\\n'); "
            "from lite6cli.cli.main import run; from lite6cli.app.env import Environment; "
            "run(['shell'], Environment.from_os([])); print('prompt_toolkit' in sys.modules)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=process_env(environ),
                       timeout=60)
    assert r.stdout.strip().endswith("False"), r.stderr


def test_bare_lite6_opens_the_shell_on_a_terminal_only(environ):
    """Piped, bare `lite6` prints the tree; on a terminal it is the shell (test_pty.py has both a
    terminal and a terminal whose stdin is not one)."""
    r = subprocess.run([sys.executable, "-m", "lite6cli"], stdin=subprocess.DEVNULL, capture_output=True,
                       text=True, env=process_env(environ), timeout=60)
    assert r.returncode == 0 and "Commands:" in r.stdout and "shell" in r.stdout, r.stderr


def test_run_never_starts_a_shell(environ, monkeypatch):
    """`run` also runs every shell line: no arguments on a terminal is the help there, not a shell
    (bare `lite6` becomes `lite6 shell` in the entry point, before `run`)."""
    started = []
    monkeypatch.setattr(app_module, "start", lambda env, **kw: started.append(kw) or 0)

    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    monkeypatch.setattr(sys, "stdin", Tty())
    for args in ([], ["move"], ["gpio", "tool"]):
        env = Environment(stdout=io.StringIO(), stderr=io.StringIO(), environ=environ, stdout_isatty=True)
        assert run(args, env) == 0
        assert f"Usage: lite6 {' '.join(args)}".rstrip() + " [OPTIONS] COMMAND" in env.stdout.getvalue()
    assert started == []


def test_a_bad_stop_key_is_a_usage_error(environ, monkeypatch):
    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    monkeypatch.setattr(sys, "stdin", Tty())
    env = Environment(stdout=io.StringIO(), stderr=io.StringIO(), environ=environ)
    assert run(["shell", "--stop-key", "c-c"], env) == 2
    assert "--stop-key" in env.stderr.getvalue()
