"""A terminal that does not answer cursor-position requests (a pexpect pty, a serial console)
is asked once, not at every prompt, and costs no second per line."""

from __future__ import annotations

import os
import sys
import time

from .pty_term import Term


def _env(tmp_path) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("LITE6_")}
    env["LITE6_SIM_INPROCESS"] = "1"  # the background simulator has its own tests (tests/sim/test_daemon.py)
    env.update(XDG_STATE_HOME=str(tmp_path / "state"), XDG_CONFIG_HOME=str(tmp_path / "config"),
               TERM="xterm", HOME=str(tmp_path))
    env.pop("PROMPT_TOOLKIT_NO_CPR", None)
    return env


def _prompts(term: Term, lines: int) -> float:
    term.expect(r"sim://default[^>\n]*>")
    start = time.monotonic()
    for _ in range(lines):
        term.sendline("state")
        term.expect(r"\d \w+: ")  # e.g. "4 stopped: ..."
        term.expect(r"sim://default[^>\n]*>")
    return time.monotonic() - start


def test_a_terminal_that_never_answers_is_asked_once(tmp_path):
    term = Term([sys.executable, "-m", "lite6cli", "shell", "--no-status"], _env(tmp_path), answer_cpr=False)
    try:
        elapsed = _prompts(term, 6)
        term.send("\x04")
        assert term.wait_exit() == 0
    finally:
        term.child.close(force=True)
    assert term.cpr_requests == 1  # the probe at start-up, then never again
    assert elapsed < 6 * 0.5, f"{elapsed:.1f} s for 6 prompts"  # not a second per prompt
    assert "WARNING: your terminal doesn't support cursor position requests" not in term.text


def test_a_terminal_that_answers_is_still_asked(tmp_path):
    term = Term([sys.executable, "-m", "lite6cli", "shell", "--no-status"], _env(tmp_path))
    try:
        _prompts(term, 2)
        term.send("\x04")
        assert term.wait_exit() == 0
    finally:
        term.child.close(force=True)
    assert term.cpr_requests > 2  # the probe and prompt-toolkit's own requests, answered
