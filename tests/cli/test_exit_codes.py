"""Every exit code of docs/DESIGN.md §3, each one provoked for real."""

from __future__ import annotations

import json
import signal
import socket
import subprocess
import sys
import time

import pytest

from ..standin import StandIn


def test_0_ok(lite6):
    assert lite6("status").returncode == 0


@pytest.mark.parametrize("argv,needle", [
    (["move", "joint", "0", "0", "-30", "0", "0", "0"], "J3 = -30 is outside the allowed range -3.5 .. 300 deg"),
    (["move", "line", "250", "0", "200", "180", "0", "0", "--speed", "900"], "--speed = 900"),
    (["move", "joint", "0", "0", "0", "0", "0", "0", "--acc", "5000"], "--acc = 5000"),
    (["move", "line", "900", "0", "200", "180", "0", "0"], "X = 900"),
    (["set", "collision-sensitivity", "7"], "0 .. 5"),
    (["set", "tcp-load", "3", "0", "0", "0"], "MASS = 3"),
    (["gpio", "controller", "analog-out", "0", "12"], "VOLTS = 12"),
    (["move", "joint", "1", "2", "3"], ""),
    (["mode", "set", "flying"], "flying"),
    (["-r", "ftp://x", "status"], "unknown target scheme"),
])
def test_2_bad_input_names_the_argument_and_range(lite6, argv, needle):
    r = lite6(*argv)
    assert r.returncode == 2
    assert needle in r.stderr


def test_2_sends_nothing(lite6):
    s = StandIn()
    try:
        r = lite6("-r", s.target, "move", "line", "250", "0", "200", "180", "0", "0", "--speed", "-5")
        assert r.returncode == 2 and s.frames == []
    finally:
        s.close()


def test_3_no_controller_fails_within_the_timeout(lite6):
    with socket.socket() as probe:  # a port nobody listens on
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    t0 = time.monotonic()
    r = lite6("-r", f"tcp://127.0.0.1:{port}", "--timeout", "1", "status")
    assert r.returncode == 3 and "cannot connect" in r.stderr
    assert time.monotonic() - t0 < 10


def test_3_silent_controller_fails_within_the_timeout(lite6):
    s = StandIn(silent=True)
    try:
        t0 = time.monotonic()
        r = lite6("-r", s.target, "--timeout", "1", "status")
        elapsed = time.monotonic() - t0
    finally:
        s.close()
    assert r.returncode == 3 and "no reply to get_version" in r.stderr
    assert elapsed < 1 + 8  # one timeout plus interpreter start-up, never the SDK's 4 minutes


def test_4_unreachable_target_gives_the_code_and_meaning(lite6):
    assert lite6("enable").returncode == 0
    r = lite6("move", "line", "400", "0", "-120", "180", "0", "0")
    assert r.returncode == 4
    assert "controller error 21" in r.stderr and "kinematics" in r.stderr
    status = json.loads(lite6("--json", "status").stdout)
    assert status["error_code"] == 21


def test_4_controller_joint_limit_in_reduced_mode(lite6):
    lite6("enable")
    assert lite6("set", "reduced-joint-ranges", "-90", "90", "-90", "90", "-3", "200", "-90", "90",
                 "-90", "90", "-90", "90").returncode == 0
    assert lite6("set", "reduced-mode", "on").returncode == 0
    r = lite6("move", "joint", "120", "0", "0", "0", "0", "0")  # inside the arm's limits, not the reduced ones
    assert r.returncode == 4 and "error 23" in r.stderr and "joint angle exceeds limit" in r.stderr


def test_4_not_ready(lite6):
    r = lite6("move", "home")
    assert r.returncode == 4 and "not ready" in r.stderr and "lite6 enable" in r.stderr


def test_130_ctrl_c_during_a_move_stops_the_arm(lite6_env, served):
    base = [sys.executable, "-m", "lite6cli", "-r", served.target]
    run = lambda *a: subprocess.run([*base, *a], capture_output=True, text=True, env=lite6_env, timeout=60)  # noqa: E731
    assert run("enable").returncode == 0
    served.call(lambda ctl: ctl.set_speed(1.0))  # real time for this one
    proc = subprocess.Popen([*base, "move", "joint", "90", "0", "0", "0", "0", "0", "--speed", "20"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=lite6_env)
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline:  # until the arm is really moving
        j1 = served.call(lambda ctl: ctl.s.joints[0])
        if j1 > 0.05:
            break
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=20)
    assert proc.returncode == 130, err
    assert "stopped" in err
    status = json.loads(run("--json", "status").stdout)
    assert status["state"] == 4
    assert 1 < status["joints"][0] < 89  # it moved, and stopped short of the target


def test_json_errors_are_one_document(lite6):
    r = lite6("--json", "move", "joint", "0", "0", "-30", "0", "0", "0")
    assert r.returncode == 2
    doc = json.loads(r.stdout)
    assert doc["error"]["kind"] == "bad-input" and "J3" in doc["error"]["message"]
    r = lite6("--json", "move", "home")
    assert r.returncode == 4 and json.loads(r.stdout)["error"]["kind"] == "controller"
