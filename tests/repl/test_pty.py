"""The one end-to-end test: `lite6 shell` in a real pseudo-terminal on the embedded simulator."""

from __future__ import annotations

import json
import os
import sys

import pexpect  # noqa: F401  (a test dependency: the real pseudo-terminal)

from .pty_term import Term  # noqa: E402


def test_shell_in_a_real_terminal(tmp_path):
    env = {k: v for k, v in os.environ.items() if not k.startswith("LITE6_")}
    env.update(XDG_STATE_HOME=str(tmp_path / "state"), XDG_CONFIG_HOME=str(tmp_path / "config"),
               LITE6_SIM_SPEED="5", TERM="xterm", HOME=str(tmp_path))
    env.pop("NO_COLOR", None)
    term = Term([sys.executable, "-m", "lite6cli", "shell"], env)
    try:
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
    finally:
        if term.child.isalive():
            term.child.terminate(force=True)
