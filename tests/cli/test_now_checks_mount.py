"""Immediate IO (--now), the vacuum's delay, check-only moves, error details and mounting by
angles, through the command line against the simulator (the frames: tests/interop/test_sdk_commands.py)."""

from __future__ import annotations

import json
import math
import time

import pytest

from .. import standin as standin_module
from ..helpers import serving


def wait_until(sim, condition, timeout: float = 30.0) -> None:
    deadline = time.monotonic() + timeout
    while not sim.call(condition):
        assert time.monotonic() < deadline, "the simulator never got there"
        time.sleep(0.02)


def moving(c) -> bool:
    return c.current is not None or bool(c.queue)


@pytest.fixture
def slow_sim():
    """A served simulator at twice real time: a move lasts long enough to act during it."""
    with serving(2) as thread:
        yield thread


def test_now_writes_land_mid_move_and_queued_ones_after_it(lite6, slow_sim):
    t = slow_sim.target
    assert lite6("-r", t, "recover").returncode == 0
    r = lite6("-r", t, "move", "joint", "60", "0", "0", "0", "0", "0", "--speed", "4", "--no-wait")  # 15 s: the writes below land well within it
    assert r.returncode == 0, r.stderr
    for args in (("gpio", "controller", "set", "3", "1", "--now"), ("gpio", "tool", "set", "0", "1", "--now"),
                 ("gpio", "controller", "analog-out", "0", "5", "--now"), ("gpio", "controller", "set", "4", "1")):
        r = lite6("-r", t, *args)
        assert r.returncode == 0, r.stderr
    # while the move still runs: the --now writes have landed, the queued one waits behind it
    io = slow_sim.call(lambda c: (moving(c), c.s.io.controller_outputs, c.s.io.tool_outputs, c.s.io.analog_out[0]))
    assert io == (True, 1 << 3, 1, 2047)
    wait_until(slow_sim, lambda c: not moving(c))
    assert slow_sim.call(lambda c: c.s.io.controller_outputs) == (1 << 3) | (1 << 4)
    assert json.loads(lite6("-r", t, "--json", "gpio", "tool", "set", "1", "1", "--now").stdout) == {
        "pin": "TO1", "value": 1, "now": True}


def test_vacuum_switches_after_its_delay_whatever_the_motion(lite6, slow_sim):
    t = slow_sim.target
    assert lite6("-r", t, "recover").returncode == 0
    t0 = slow_sim.call(lambda c: c.now)
    r = lite6("-r", t, "--json", "vacuum", "on", "--delay", "4")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout) == {"vacuum": "on", "now": False, "delay": 4.0, "hardware_version": 1}
    assert slow_sim.call(lambda c: c.s.io.tool_outputs) == 0  # not yet
    wait_until(slow_sim, lambda c: c.s.io.tool_outputs == 0b01)  # TO0 on, TO1 off: suction
    assert slow_sim.call(lambda c: c.now) - t0 >= 4.0 - 0.01


def test_check_only_moves_answer_and_move_nothing(lite6):
    assert lite6("recover").returncode == 0
    before = lite6("--json", "status").stdout
    r = lite6("--json", "move", "line", "250", "0", "150", "180", "0", "0", "--check-only")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout) == {"command": "move line", "check_only": True, "can_move": True, "check_result": 0,
                                    "path_rehearsed": True}
    r = lite6("--json", "move", "line", "430", "0", "300", "180", "0", "0", "--check-only")
    assert r.returncode == 1, r.stderr
    assert json.loads(r.stdout) == {"command": "move line", "check_only": True, "can_move": False, "check_result": 21,
                                    "error": "kinematics",
                                    "meaning": "kinematics error (target unreachable or no IK solution)"}
    r = lite6("move", "arc", "250", "50", "150", "180", "0", "0", "250", "100", "140", "180", "0", "0", "--check-only")
    assert r.returncode == 0 and "can make this move, and its whole path runs on a rehearsal (nothing moved)" in r.stdout, r.stderr
    assert lite6("--json", "status").stdout == before  # not a joint, not a command count moved
    # the joint limit it would hit is named (reduced mode narrows J3 to 90 deg)
    for args in (("set", "reduced-joint-ranges", "-90", "90", "-90", "90", "-3", "90", "-90", "90", "-90", "90",
                  "-90", "90"), ("set", "reduced-mode", "on"), ("recover",)):
        assert lite6(*args).returncode == 0
    r = lite6("move", "joint", "0", "0", "120", "0", "0", "0", "--check-only")
    assert r.returncode == 1 and "error 23 (joint-limit)" in r.stdout and "nothing moved" in r.stdout
    assert lite6("move", "joint", "0", "0", "60", "0", "0", "0", "--check-only").returncode == 0
    assert json.loads(lite6("--json", "status").stdout)["error_code"] == 0


def test_errors_show_the_details_of_the_error(lite6):
    for args in (("set", "reduced-joint-ranges", "-90", "90", "-90", "90", "-3", "90", "-90", "90", "-90", "90",
                  "-90", "90"), ("set", "reduced-mode", "on"), ("recover",)):
        assert lite6(*args).returncode == 0
    assert lite6("move", "joint", "0", "0", "120", "0", "0", "0").returncode == 4
    r = lite6("errors")  # an error from before this command: shown, not this command's failure
    assert r.returncode == 0 and "J3 at 120 deg (past its limit)" in r.stdout, r.stderr
    d = json.loads(lite6("--json", "errors").stdout)["error_details"]
    assert d == {"info_type": 103, "kind": "joint-limit", "joints": [{"joint": 3, "angle": 120.0}], "unit": "deg",
                 "text": "J3 at 120 deg (past its limit)"}
    d = json.loads(lite6("--json", "--radians", "errors").stdout)["error_details"]
    assert d["joints"] == [{"joint": 3, "angle": round(math.radians(120), 3)}] and d["unit"] == "rad"
    assert lite6("recover").returncode == 0
    assert json.loads(lite6("--json", "errors").stdout)["error_details"] is None
    assert lite6("sim", "fault", "collision", "--joint", "4", "--value", "6").returncode == 0
    d = json.loads(lite6("--json", "errors").stdout)["error_details"]
    assert d["kind"] == "collision" and d["joint"] == 4 and d["unit"] == "N*m", d  # torques, not angles
    assert d["actual_torque"] - d["expected_torque"] == pytest.approx(6.0, abs=1e-4)


def test_set_mount_is_the_sdks_gravity_and_get_mount_gives_the_angles_back(lite6):
    r = lite6("--json", "set", "mount", "--tilt", "90", "--rotation", "30")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout) == {"set": "mount", "values": ["90.0", "30.0"], "register": "set_gravity_dir",
                                    "changed": True}
    assert json.loads(lite6("--json", "get", "gravity").stdout)["gravity"] == pytest.approx(
        [math.cos(math.radians(30)), -0.5, 0.0], abs=1e-6)
    assert json.loads(lite6("--json", "get", "mount").stdout)["mount"] == {
        "tilt": 90.0, "rotation": 30.0, "gravity": [0.866025, -0.5, 0.0], "from": "Studio"}
    assert lite6("set", "mount", "0", "0").returncode == 0
    assert json.loads(lite6("--json", "get", "mount").stdout)["mount"]["tilt"] == 0.0


def test_get_mount_without_a_studio_service_works_the_angles_out_from_gravity(tmp_path, monkeypatch):
    # a controller whose Studio does not answer the mounting angles (HTTP 404): the angles that
    # give the gravity vector, said so; a Studio answer that is not two numbers is refused
    from lite6cli.sim import studio
    from tests.helpers import private_env
    from tests.inprocess import runner

    run = runner(private_env(tmp_path))
    assert run("set", "mount", "--tilt", "90", "--rotation", "30")[0] == 0
    monkeypatch.setattr(studio, "answer", lambda ctl, path, body: (404, b'{"code": 1, "data": "no"}'))
    code, out, err = run("--json", "get", "mount")
    assert code == 0, err
    assert json.loads(out)["mount"] == {"tilt": 90.0, "rotation": 30.0, "gravity": [0.866025, -0.5, 0.0],
                                        "from": "gravity direction"}
    monkeypatch.setattr(studio, "answer", lambda ctl, path, body: (200, b'{"code": 0, "data": ["x", 1e999]}'))
    code, out, err = run("--json", "get", "mount")
    assert code == 0 and json.loads(out)["mount"]["from"] == "gravity direction", err


@pytest.mark.parametrize("args,message", [
    (("vacuum", "on", "--now", "--delay", "1"), "--now and --delay"),
    (("vacuum", "off", "--delay", "-1"), "-1"),
    (("gpio", "controller", "analog-out", "0", "12", "--now"), "VOLTS = 12"),
    (("gpio", "tool", "set", "2", "1", "--now"), "PIN"),
    (("gpio", "controller", "set", "16", "1", "--now"), "PIN"),
    (("move", "line", "900", "0", "150", "180", "0", "0", "--check-only"), "X = 900"),
    (("move", "joint", "0", "0", "-30", "0", "0", "0", "--check-only"), "J3 = -30"),
    (("set", "mount", "--tilt", "200"), "TILT = 200"),
    (("set", "mount", "10"), "TILT ROTATION"),
    (("set", "mount", "--tilt", "30", "10"), "--tilt and --rotation"),
    (("set", "gravity", "--rotation", "10"), "--tilt and --rotation"),
])
def test_bad_input_exits_2_and_sends_nothing(lite6, standin, args, message):
    r = lite6("-r", standin.target, *args)
    assert r.returncode == 2 and message in r.stderr, r.stderr
    assert standin.frames == []


def test_now_is_refused_by_firmware_without_the_sync_byte(lite6, monkeypatch):
    monkeypatch.setitem(standin_module.CANNED, 1, {"version": "6,9,LI1006,DL1000,v2.3.0"})
    old = standin_module.StandIn()
    try:
        r = lite6("-r", old.target, "gpio", "tool", "set", "0", "1", "--now")
        assert r.returncode == 2 and "2.4.101" in r.stderr, r.stderr
        assert old.frames_of(127) == []  # the write was never sent
        assert lite6("-r", old.target, "gpio", "tool", "set", "0", "1").returncode == 0  # queued: no byte
        (frame,) = old.frames_of(127)
        assert frame[-4:] == bytes.fromhex("00 80 80 43")  # the value, and no sync byte after it
    finally:
        old.close()
