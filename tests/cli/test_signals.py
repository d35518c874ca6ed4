"""Every way a one-off command can end stops the arm, as Ctrl-C does (docs/DESIGN.md §3)."""

from __future__ import annotations

import math
import signal
import subprocess
import sys
import threading
import time

import pytest

from lite6cli.sim import faults

from ..helpers import ROOT, serving, when_sim

GOAL_J1 = 60.0


@pytest.fixture
def slow_sim():
    """At 5x real time the move below takes about 0.8 s: long enough to interrupt."""
    with serving(5) as thread:
        yield thread


def start_move(sim, env) -> subprocess.Popen:
    assert subprocess.run([sys.executable, "-m", "lite6cli", "-r", sim.target, "enable"], env=env,
                          cwd=ROOT, capture_output=True, timeout=30).returncode == 0
    return subprocess.Popen([sys.executable, "-m", "lite6cli", "-r", sim.target, "move", "joint",
                             str(GOAL_J1), "0", "0", "0", "0", "0", "--speed", "15"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env, cwd=ROOT)


def when_under_way(sim, action) -> threading.Thread:
    return when_sim(sim, lambda ctl: ctl.current is not None and ctl.current.elapsed > 0.3, action)


def assert_stopped_short(sim) -> None:
    state, j1 = sim.call(lambda ctl: (ctl.s.state, math.degrees(ctl.s.joints[0])))
    assert state == 4
    assert 1.0 < j1 < GOAL_J1 - 1.0  # stopped on the way
    time.sleep(0.1)
    assert math.degrees(sim.call(lambda ctl: ctl.s.joints[0])) == j1  # and still


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP])
def test_a_signal_during_a_move_stops_the_arm_and_exits_128_plus_n(slow_sim, lite6_env, signum):
    proc = start_move(slow_sim, lite6_env)
    watcher = when_under_way(slow_sim, lambda: proc.send_signal(signum))
    out, err = proc.communicate(timeout=30)
    watcher.join(5)
    assert proc.returncode == 128 + signum, out + err
    name = signal.Signals(signum).name
    assert f"ended by {name}: stopping the arm..." in err
    assert f"lite6: error: ended by {name}; the arm is stopped (state 4)" in err
    assert "Traceback" not in err
    assert_stopped_short(slow_sim)


def test_a_second_signal_does_not_abandon_the_stop(slow_sim, lite6_env):
    proc = start_move(slow_sim, lite6_env)

    def twice():
        proc.send_signal(signal.SIGTERM)
        time.sleep(0.002)
        proc.send_signal(signal.SIGINT)

    watcher = when_under_way(slow_sim, twice)
    out, err = proc.communicate(timeout=30)
    watcher.join(5)
    assert proc.returncode == 128 + signal.SIGTERM, out + err
    assert "the arm is stopped" in err and "Traceback" not in err
    assert_stopped_short(slow_sim)


def test_a_dropped_connection_during_a_move_stops_the_arm_over_a_new_one(slow_sim, lite6_env):
    proc = start_move(slow_sim, lite6_env)
    watcher = when_under_way(slow_sim, lambda: slow_sim.call(lambda ctl: faults.inject(ctl, "drop")))
    out, err = proc.communicate(timeout=30)
    watcher.join(5)
    assert proc.returncode == 3, out + err
    assert "the arm is stopped (state 4)" in err and "Traceback" not in err
    assert_stopped_short(slow_sim)


def test_an_unreachable_arm_after_a_drop_is_said_plainly(slow_sim, lite6_env):
    proc = start_move(slow_sim, lite6_env)

    def drop_and_go_silent():
        slow_sim.call(lambda ctl: faults.inject(ctl, "silence"))
        slow_sim.call(lambda ctl: faults.inject(ctl, "drop"))

    watcher = when_under_way(slow_sim, drop_and_go_silent)
    out, err = proc.communicate(timeout=60)
    watcher.join(5)
    assert proc.returncode == 3, out + err
    assert "may still be moving: check it now!" in err


@pytest.mark.parametrize("args", [["status"], ["errors", "list"], ["registers"]])
def test_a_reader_that_left_early_ends_the_command_quietly(lite6_env, args):
    """`lite6 status | head -1`: no traceback, no message, 128+SIGPIPE, as coreutils end."""
    proc = subprocess.Popen([sys.executable, "-m", "lite6cli", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=lite6_env, cwd=ROOT)
    proc.stdout.close()  # nobody will read
    err = proc.stderr.read()
    proc.wait(30)
    assert (proc.returncode, err) == (128 + signal.SIGPIPE, "")


def test_a_signal_during_a_servo_stream_stops_the_arm(slow_sim, lite6_env, tmp_path):
    """`servo stream` at 50 Hz for 10 s of targets, SIGTERM after about half a second."""
    path = tmp_path / "wave.csv"
    path.write_text("".join(f"{20 * math.sin(i / 50):.4f},0,0,0,0,0\n" for i in range(500)))
    for args in (["enable"], ["mode", "set", "servo"]):
        assert subprocess.run([sys.executable, "-m", "lite6cli", "-r", slow_sim.target, *args], env=lite6_env,
                              cwd=ROOT, capture_output=True, timeout=30).returncode == 0
    proc = subprocess.Popen([sys.executable, "-m", "lite6cli", "-r", slow_sim.target, "servo", "stream",
                             str(path), "--rate", "50"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=lite6_env, cwd=ROOT)
    deadline = time.monotonic() + 20
    while abs(slow_sim.call(lambda ctl: ctl.s.joints[0])) < math.radians(2):  # streaming has begun
        assert time.monotonic() < deadline and proc.poll() is None, "the stream never moved the arm"
        time.sleep(0.01)
    proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 128 + signal.SIGTERM, out + err
    assert "ended by SIGTERM; the arm is stopped" in err
    assert slow_sim.call(lambda ctl: ctl.s.state) == 4
