"""Behaviour of the commands the other tests only reach in dry runs: results, bad input, confirmations."""

from __future__ import annotations

import json
import math

import pytest

from lite6cli.client.streaming import Pacer

from ..inprocess import invoke


@pytest.fixture
def sim(tmp_path):
    environ = {"XDG_STATE_HOME": str(tmp_path / "state"), "LITE6_SIM_SPEED": "200", "LITE6_SIM_INPROCESS": "1"}

    def run(*args: str):
        result, env = invoke(list(args), environ)
        return result.exit_code, env.stdout.getvalue(), env.stderr.getvalue()

    assert run("enable")[0] == 0
    run.tmp = tmp_path
    return run


def doc(sim, *args):
    code, out, err = sim("--json", *args)
    assert code == 0, err
    return json.loads(out)


def test_kin_fk_ik_round_trip(sim):
    pose = doc(sim, "kin", "fk", "10", "20", "40", "0", "30", "-15")["pose"]
    joints = doc(sim, "kin", "ik", *map(str, pose), "--seed", "10", "20", "40", "0", "30", "-15")["joints"]
    assert joints == pytest.approx([10, 20, 40, 0, 30, -15], abs=1e-3)
    assert doc(sim, "kin", "check-joints", "0", "0", "0", "0", "0", "0")["within_limits"] is True
    assert doc(sim, "kin", "check-pose", "250", "0", "200", "180", "0", "0")["reachable"] is True
    code, _, err = sim("kin", "ik", "700", "0", "200", "180", "0", "0")
    assert code == 4 and "no IK solution" in err


def test_velocity_joint_moves_for_its_duration(sim):
    assert sim("mode", "set", "joint-velocity")[0] == 0
    assert sim("velocity", "joint", "10", "0", "0", "0", "0", "0", "--duration", "1")[0] == 0
    joints = doc(sim, "get", "joints")["joints"]  # the embedded target finished the command at exit
    assert joints[0] == pytest.approx(10, abs=0.2)
    code, _, err = sim("velocity", "joint", "500", "0", "0", "0", "0", "0")
    assert code == 2 and "V1 = 500" in err
    code, _, err = sim("mode", "set", "position") and sim("velocity", "joint", "5", "0", "0", "0", "0", "0")
    assert code == 4 and "joint-velocity" in err  # the wrong mode is named


def test_velocity_line_and_stop(sim):
    p0 = doc(sim, "get", "position")["position"]
    sim("move", "joint", "0", "10", "40", "0", "30", "0")
    p0 = doc(sim, "get", "position")["position"]
    assert sim("mode", "set", "cartesian-velocity")[0] == 0
    assert sim("velocity", "line", "20", "0", "0", "0", "0", "0", "--duration", "0.5")[0] == 0
    p1 = doc(sim, "get", "position")["position"]
    assert p1[0] - p0[0] == pytest.approx(10, abs=0.3)
    assert sim("velocity", "stop")[0] == 0


def test_traj_record_save_load_play(sim):
    assert sim("traj", "record", "start")[:2] == (0, "recording started\n")
    sim("move", "joint", "20", "0", "10", "0", "10", "0", "--speed", "90")
    assert sim("traj", "record", "stop")[:2] == (0, "recording stopped\n")
    assert doc(sim, "traj", "save", "demo.traj")["status"] == "save ok"
    sim("move", "home")
    assert doc(sim, "traj", "load", "demo.traj")["status"] == "load ok"
    assert sim("traj", "play", "--speed", "2")[0] == 0
    assert doc(sim, "get", "joints")["joints"] == pytest.approx([20, 0, 10, 0, 10, 0], abs=1e-2)
    code, _, err = sim("traj", "load", "nothing.traj")
    assert code == 4 and "no trajectory" in err
    code, _, err = sim("traj", "save", "../escape")
    assert code == 2 and "trajectory name" in err


def test_system_commands_that_change_the_controller_need_yes(sim):
    for args in (["system", "reboot"], ["system", "shutdown"], ["system", "clear-config"],
                 ["system", "identify-load"]):
        code, _, err = sim("--trace", *args)
        assert code == 2 and "needs --yes (nothing was sent)" in err
        assert "-> " not in err  # not a frame
    assert sim("system", "save-config")[0] == 0
    load = doc(sim, "system", "identify-load", "--yes")
    assert load["mass"] == pytest.approx(0.0)


def test_raw_sends_bytes_and_checks_their_size(sim):
    out = doc(sim, "raw", "get_error")
    assert out["name"] == "get_error" and out["fields"] == {"error_code": 0, "warn_code": 0}
    code, _, err = sim("raw", "motion_en", "08")
    assert code == 2 and "--force sends it anyway" in err
    code, _, err = sim("raw", "no_such")
    assert code == 2 and "no register named" in err
    assert doc(sim, "raw", "motion_en", "08", "01")["state"] in (0, 16)


def test_sim_reset_and_status(sim):
    sim("move", "joint", "10", "0", "0", "0", "0", "0")
    assert doc(sim, "sim", "status", "default")["joints"][0] == pytest.approx(math.radians(10), abs=1e-5)
    assert sim("sim", "reset")[0] == 0
    status = doc(sim, "sim", "status", "default")
    assert status["joints"] == [0.0] * 6 and status["state"] == 4 and status["enabled"] == 0
    assert status["running"] is False  # in process: no background simulator was started
    assert doc(sim, "sim", "status") == {"simulators": []}
    code, _, err = sim("sim", "fault", "drop")
    assert code == 2 and "needs a served simulator" in err


def test_monitor_draws_the_dashboard(sim):
    code, out, _ = sim("monitor", "--count", "2", "--rate", "30")
    assert code == 0 and "state" in out and "joints (deg)" in out


def test_servo_stream_csv(sim):
    csv = sim.tmp / "wave.csv"
    csv.write_text("j1,j2,j3,j4,j5,j6\n" + "".join(f"{i * 0.1:.2f},0,20,0,20,0\n" for i in range(50)))
    code, _, err = sim("servo", "stream", str(csv))
    assert code == 4 and "servo" in err  # position mode: refused, with the mode to use
    sim("mode", "set", "servo")
    d = doc(sim, "servo", "stream", str(csv), "--rate", "200")
    assert d["targets"] == 50 and d["kind"] == "joints" and d["rate_achieved"] > 0
    assert doc(sim, "get", "joints")["joints"][0] == pytest.approx(4.9, abs=1e-3)


@pytest.mark.parametrize("body,needle", [
    ("", "is empty"),
    ("j1,j2,j3,j4,j5,j6\n1,2,3\n", ":2: 3 columns, 6 needed"),
    ("j1,j2,j3,j4,j5,j6\n0,0,0,0,0,0\n0,0,-30,0,0,0\n", ":3: J3 = -30"),
    ("x,y,z,roll,pitch,yaw\n900,0,0,180,0,0\n", ":2: X = 900"),
    ("j1,j2,j3,j4,j5,j6\n0,a,0,0,0,0\n", "not six numbers"),
])
def test_servo_stream_checks_every_row_before_sending(sim, body, needle):
    csv = sim.tmp / "bad.csv"
    csv.write_text(body)
    sim("mode", "set", "servo")
    code, _, err = sim("--trace", "servo", "stream", str(csv))
    assert code == 2 and needle in err
    assert "move_servo" not in err  # no target went out


def test_pacer_keeps_the_period_and_shifts_after_a_stall():
    import time

    pacer = Pacer(0.005)
    for i in range(40):
        pacer.wait()
        if i == 20:
            time.sleep(0.05)  # a stall of ten periods
    stats = pacer.stats()
    assert stats["late_restarts"] >= 1
    after = [b - a for a, b in zip(pacer.ticks[21:30], pacer.ticks[22:31])]
    assert sorted(after)[len(after) // 2] > 0.004  # a period apart again, not the missed ticks in a burst


@pytest.mark.parametrize("group, pin, name", [("tool", "1", "TO1"), ("controller", "9", "DO1")])
def test_delayed_and_position_triggered_outputs(sim, group, pin, name):
    d = doc(sim, "gpio", group, "delayed", pin, "1", "0.5")
    assert d == {"pin": name, "value": 1, "delay": 0.5}
    d = doc(sim, "gpio", group, "at-position", pin, "0", "250", "0", "-20", "--radius", "2.5")
    assert d == {"pin": name, "value": 0, "xyz": [250.0, 0.0, -20.0], "radius": 2.5}
    code, out, _ = sim("gpio", group, "delayed", pin, "1", "2")
    assert code == 0 and out == f"{name} = 1 in 2 s\n"
    code, out, _ = sim("gpio", group, "at-position", pin, "1", "250", "0", "200")
    assert code == 0 and out == f"{name} = 1 at 250, 0, 200 (+-1 mm)\n"


@pytest.mark.parametrize("args", [
    ["gpio", "tool", "delayed", "2", "1", "1"], ["gpio", "controller", "delayed", "16", "1", "1"],
    ["gpio", "tool", "delayed", "0", "1", "-1"], ["gpio", "controller", "at-position", "0", "2", "0", "0", "0"],
    ["gpio", "tool", "at-position", "0", "1", "0", "0", "0", "--radius", "-1"],
])
def test_bad_io_arguments_are_usage_errors_with_nothing_sent(sim, args):
    code, _, err = sim("--trace", *args)
    assert code == 2 and "->" not in err


@pytest.mark.parametrize("flags, option, value, unit", [
    ([], "--speed", "181", "deg/s"), (["--radians"], "--speed", "3.2", "rad/s"),
    ([], "--acc", "100000", "deg/s^2"), (["--radians"], "--acc", "1000", "rad/s^2"),
])
def test_joint_speed_and_acc_are_checked_in_the_units_typed(sim, flags, option, value, unit):
    code, _, err = sim("--trace", *flags, "move", "joint", "0", "0", "0", "0", "0", "0", option, value)
    assert code == 2 and "->" not in err
    assert option in err and unit in err


def test_analog_output_at_a_position_says_where_and_within_what(sim):
    d = doc(sim, "gpio", "controller", "analog-at-position", "1", "2.5", "250", "0", "200", "--radius", "3")
    assert d == {"channel": "AO1", "volts": 2.5, "xyz": [250.0, 0.0, 200.0], "radius": 3.0}
    code, out, _ = sim("gpio", "controller", "analog-at-position", "0", "5", "250", "0", "200")
    assert code == 0 and out == "AO0 = 5 V at 250, 0, 200 (+-1 mm)\n"
    code, _, err = sim("--trace", "gpio", "controller", "analog-at-position", "0", "11", "250", "0", "200")
    assert code == 2 and "VOLTS" in err and "->" not in err


def test_status_and_monitor_show_the_tcp_offset_payload_and_tool_io(sim):
    sim("set", "tcp-offset", "0", "0", "60", "0", "0", "0")
    sim("set", "tcp-load", "0.3", "0", "0", "30")
    sim("gripper", "close")
    sim("gpio", "controller", "set", "2", "1")
    d = doc(sim, "status")
    assert d["tcp_offset"] == [0, 0, 60, 0, 0, 0] and d["payload"] == {"mass": 0.3, "center": [0, 0, 30]}
    code, out, _ = sim("status")
    assert "TCP offset (mm, deg)  0, 0, 60, 0, 0, 0" in out and "payload               0.3 kg at 0, 0, 30 mm" in out
    code, out, _ = sim("monitor", "--count", "1")
    assert code == 0 and "0.300 kg at 0.0, 0.0, 30.0 mm" in out and "60.00" in out
    assert "gripper closed" in out and "0 0 / 0 1" in out  # TI0 TI1 / TO0 TO1
    outputs = doc(sim, "gpio", "controller", "get")["outputs"]
    assert "".join(map(str, outputs)) in out and outputs[2] == 1  # bit 0 first, as gpio get prints them
