"""The shell, ended by a signal or a closed terminal during a move, stops the arm and exits 128+N;
a link lost during a shell move stops the arm over a new connection (docs/DESIGN.md §3)."""

from __future__ import annotations

import math
import os
import signal
import sys
import time

import pytest

from lite6cli.sim import faults

from ..helpers import serving
from .pty_term import Term

GOAL_J1 = 60.0


@pytest.fixture
def slow_sim():
    with serving(5) as thread:  # the move below takes about 0.8 s: long enough to interrupt
        yield thread


def _env(tmp_path) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("LITE6_")}
    env.update(XDG_STATE_HOME=str(tmp_path / "state"), XDG_CONFIG_HOME=str(tmp_path / "config"),
               TERM="xterm", HOME=str(tmp_path), LITE6_SIM_INPROCESS="1")
    return env


def _moving_shell(sim, tmp_path) -> Term:
    term = Term([sys.executable, "-m", "lite6cli", "-r", sim.target, "shell", "--no-status"], _env(tmp_path))
    term.expect(r":\d+>")  # the prompt names the target
    term.sendline("enable")
    term.expect(r"motors enabled")
    term.expect(r":\d+>")
    term.sendline(f"move joint {GOAL_J1} 0 0 0 0 0 --speed 15")
    deadline = time.monotonic() + 20
    while not sim.call(lambda ctl: ctl.current is not None and ctl.current.elapsed > 0.3):
        assert time.monotonic() < deadline, "the move never started"
        time.sleep(0.005)
    return term


def _stopped_short(sim) -> None:
    state, j1 = sim.call(lambda ctl: (ctl.s.state, math.degrees(ctl.s.joints[0])))
    assert state == 4 and 1.0 < j1 < GOAL_J1 - 1.0
    time.sleep(0.1)
    assert math.degrees(sim.call(lambda ctl: ctl.s.joints[0])) == j1  # and still


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP])
def test_a_signal_during_a_shell_move_stops_the_arm_and_ends_the_shell(slow_sim, tmp_path, signum):
    with _moving_shell(slow_sim, tmp_path) as term:
        term.child.kill(signum)
        assert term.wait_exit(20) == 128 + signum
        assert "the arm is stopped" in term.text
    _stopped_short(slow_sim)


def test_a_closed_terminal_during_a_shell_move_stops_the_arm(slow_sim, tmp_path):
    with _moving_shell(slow_sim, tmp_path) as term:
        os.close(term.child.child_fd)  # the terminal goes away: the kernel hangs the shell up
        deadline = time.monotonic() + 20
        while term.child.isalive():
            assert time.monotonic() < deadline, "the shell did not end when its terminal closed"
            time.sleep(0.05)
    _stopped_short(slow_sim)


def test_a_dropped_link_during_a_shell_move_stops_the_arm(slow_sim, tmp_path):
    with _moving_shell(slow_sim, tmp_path) as term:
        slow_sim.call(lambda ctl: faults.inject(ctl, "drop"))
        term.expect(r"the arm is stopped \(state 4\)", timeout=20)
        term.expect(r":\d+>")
        _stopped_short(slow_sim)
        term.sendline("exit")
        term.wait_exit(10)
