"""`lite6 sim input|object|guide|script`: a simulator's sensors and hands, and timed inputs."""

from __future__ import annotations

import json
import subprocess
import sys
import time

import pytest

from ..helpers import ROOT
from ..ports import free_control_port

REHEARSAL = ROOT / "recipes" / "rehearsal"


@pytest.fixture
def sim_serve(lite6_env):
    """A real `lite6 sim serve` process at 2x; its tcp:// target. Stopped whatever happens."""
    port = free_control_port()
    proc = subprocess.Popen([sys.executable, "-m", "lite6cli", "sim", "serve", "--port", str(port),
                             "--speed", "2"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=lite6_env, cwd=ROOT)
    try:
        line = proc.stdout.readline()
        assert "listening" in line, line + proc.stderr.read()
        yield f"tcp://127.0.0.1:{port}"
    finally:
        proc.terminate()
        proc.wait(10)


def _inputs(lite6, target: str) -> list[int]:
    return json.loads(lite6("-r", target, "--json", "gpio", "controller", "get").stdout)["inputs"]


def _until(pred, timeout: float = 5.0) -> bool:
    deadline = time.monotonic() + timeout
    while not pred():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.05)
    return True


def test_a_recipe_waiting_for_a_sensor_is_rehearsed_unattended(lite6, sim_serve):
    """The part sensor and the vacuum's object sensor come from a schedule the simulator plays."""
    t = sim_serve
    recipe = str(REHEARSAL / "wait_for_part.yaml")
    r = lite6("--json", "sim", "script", str(REHEARSAL / "wait_for_part.inputs.yaml"), "--target", t)
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert data["scheduled"] == 2 and min(data["at"]) - data["sim_time"] == pytest.approx(3.0)
    assert _inputs(lite6, t)[2] == 0  # not yet: 3 simulated seconds are 1.5 s here
    started = time.monotonic()
    r = lite6("-r", t, "--json", "run", recipe)
    assert r.returncode == 0, r.stdout + r.stderr
    end = json.loads(r.stdout.splitlines()[-1])
    assert end["event"] == "end" and end["ok"] and end["steps_run"] == end["steps"], end
    assert _inputs(lite6, t)[2] == 1 and time.monotonic() - started > 0.1
    # without the object under the cup, the same recipe stops at the vacuum sensor
    assert lite6("sim", "object", "off", "--target", t).returncode == 0
    r = lite6("-r", t, "run", recipe)
    assert r.returncode == 4 and "object sensor (TI0)" in r.stderr


def test_inputs_land_on_a_served_simulator(lite6, served):
    t = served.target
    assert lite6("sim", "input", "controller", "9", "1", "--target", t).returncode == 0
    assert lite6("sim", "input", "tool", "1", "1", "--target", t).returncode == 0
    assert lite6("sim", "input", "analog", "controller", "1", "2.5", "--target", t).returncode == 0
    assert lite6("sim", "input", "analog", "tool", "0", "3.3", "--target", t).returncode == 0
    ctl = json.loads(lite6("-r", t, "--json", "gpio", "controller", "get").stdout)
    assert ctl["inputs"][9] == 1 and ctl["analog_in_volts"][1] == pytest.approx(2.5, abs=0.01)
    tool = json.loads(lite6("-r", t, "--json", "gpio", "tool", "get").stdout)
    assert tool["inputs"] == [0, 1, 0] and tool["analog_volts"][0] == pytest.approx(3.3, abs=0.01)
    assert lite6("sim", "input", "controller", "9", "0", "--target", t).returncode == 0
    assert _inputs(lite6, t)[9] == 0


def test_the_object_sensor_answers_vacuum_wait(lite6, served):
    t = served.target
    assert lite6("-r", t, "enable").returncode == 0
    assert lite6("-r", t, "vacuum", "on", "--wait", "--wait-timeout", "0.5").returncode == 4  # nothing there
    assert lite6("sim", "object", "on", "--target", t).returncode == 0
    r = lite6("-r", t, "vacuum", "on", "--wait")
    assert r.returncode == 0, r.stderr
    assert json.loads(lite6("-r", t, "--json", "gpio", "tool", "get").stdout)["inputs"][0] == 1  # TI0
    assert lite6("sim", "object", "off", "--target", t).returncode == 0
    assert json.loads(lite6("-r", t, "--json", "gpio", "tool", "get").stdout)["inputs"][0] == 0


def test_an_input_after_seconds_comes_on_the_simulators_clock(lite6, served):
    t = served.target  # 50x: 5 simulated seconds are 0.1 s
    r = lite6("--json", "sim", "input", "controller", "4", "1", "--after", "5", "--target", t)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["after"] == 5
    assert _until(lambda: _inputs(lite6, t)[4] == 1)
    assert served.call(lambda c: c.scheduled) == []


def test_hand_guiding_needs_teach_mode(lite6, served):
    t = served.target
    r = lite6("sim", "guide", "joint", "10", "0", "20", "0", "20", "0", "--target", t)
    assert r.returncode == 4 and "teach mode" in r.stderr
    assert lite6("-r", t, "enable").returncode == 0
    assert lite6("-r", t, "mode", "set", "teach").returncode == 0
    assert lite6("sim", "guide", "joint", "10", "0", "20", "0", "20", "-5", "--target", t).returncode == 0
    joints = json.loads(lite6("-r", t, "--json", "get", "joints").stdout)["joints"]
    assert joints == pytest.approx([10, 0, 20, 0, 20, -5], abs=1e-3)
    r = lite6("sim", "guide", "pose", "250", "0", "200", "180", "0", "0", "--target", t)
    assert r.returncode == 0, r.stderr
    pose = json.loads(lite6("-r", t, "--json", "get", "position").stdout)["position"]
    assert pose[:3] == pytest.approx([250, 0, 200], abs=1e-3)


def test_inputs_and_hands_on_the_embedded_default(lite6):
    assert lite6("sim", "input", "controller", "2", "1").returncode == 0
    assert json.loads(lite6("--json", "gpio", "controller", "get").stdout)["inputs"][2] == 1
    assert lite6("sim", "object", "on").returncode == 0
    lite6("enable")
    assert lite6("vacuum", "on", "--wait").returncode == 0
    lite6("mode", "set", "teach")
    assert lite6("--radians", "sim", "guide", "joint", "0.1", "0", "0", "0", "0", "0").returncode == 0
    assert json.loads(lite6("--json", "--radians", "get", "joints").stdout)["joints"][0] == pytest.approx(0.1)
    # the embedded arm's clock stops with the command: nothing can come later
    r = lite6("sim", "object", "off", "--after", "1")
    assert r.returncode == 2 and "running simulator" in r.stderr


@pytest.mark.parametrize("args", [
    ["input", "controller", "16", "1"], ["input", "controller", "2", "2"], ["input", "controller", "x", "1"],
    ["input", "tool", "3", "1"], ["input", "tool", "0", "-1"], ["input", "controller", "2"],
    ["input", "analog", "controller", "0", "10.5"], ["input", "analog", "tool", "0", "3.4"],
    ["input", "analog", "tool", "2", "1"], ["input", "analog", "box", "0", "1"],
    ["input", "analog", "controller", "0", "nan"], ["input", "analog", "controller", "0", "-0.1"],
    ["input", "controller", "2", "1", "--after", "-1"], ["input", "controller", "2", "1", "--after", "x"],
    ["object", "maybe"], ["object"], ["object", "on", "--after", "1e9"],
    ["guide", "joint", "0", "0", "0", "0", "0"], ["guide", "joint", "0", "0", "500", "0", "0", "0"],
    ["guide", "pose", "250", "0", "200", "180", "0"], ["guide", "pose", "900", "0", "200", "180", "0", "0"],
    ["guide", "joint", "a", "0", "0", "0", "0", "0"], ["guide", "wave"],
    ["script"], ["script", "/nonexistent/inputs.yaml"],
    ["input", "controller", "2", "1", "--target", "ftp://x"],
])
def test_bad_input_is_exit_2(lite6, args):
    r = lite6("sim", *args)
    assert r.returncode == 2, (args, r.stdout, r.stderr)
    assert "Traceback" not in r.stderr and "error" in r.stderr.lower()


@pytest.mark.parametrize("text,message", [
    ("{broken", "not valid YAML"),
    ("[]", "a list of timed actions"),
    ("- {input: {controller: 2, value: 1}}", "item 1: 'after: SECONDS' is needed"),
    ("- {after: 1, input: {controller: 2, value: 1}}\n- {after: -1, object: on}", "item 2: --after"),
    ("- {after: 1, input: {controller: 22, value: 1}}", "pin 22 does not exist"),
    ("- {after: 1, input: {tool: 0, value: 3}}", "0 or 1"),
    ("- {after: 1, analog: {tool: 0, volts: 4}}", "0-3.3 V"),
    ("- {after: 1, object: maybe}", "object is on or off"),
    ("- {after: 1, object: on, input: {tool: 0, value: 1}}", "one action per item"),
    ("- {after: 1, wave: hello}", "unknown key 'wave'"),
    ("- {after: 1, guide: {joints: [0, 0, 0]}}", "six joint angles"),
    ("- {after: x, object: on}", "after must be a number"),
])
def test_bad_script_is_exit_2_and_names_the_item(lite6, tmp_path, text, message):
    f = tmp_path / "inputs.yaml"
    f.write_text(text)
    r = lite6("sim", "script", str(f))
    assert r.returncode == 2 and message in r.stderr, r.stderr


def test_a_bad_script_schedules_nothing(lite6, served, tmp_path):
    f = tmp_path / "inputs.yaml"
    f.write_text("- {after: 1, object: on}\n- {after: 2, analog: {controller: 0, volts: 11}}\n")
    assert lite6("sim", "script", str(f), "--target", served.target).returncode == 2
    assert served.call(lambda c: len(c.scheduled)) == 0


@pytest.mark.parametrize("args", [
    ["input", "controller", "2", "1"], ["input", "analog", "tool", "0", "1"], ["object", "on"],
    ["guide", "joint", "0", "0", "0", "0", "0", "0"], ["fault", "estop"],
])
def test_refused_against_a_controller_that_is_no_simulator(lite6, standin, args):
    r = lite6("sim", *args, "--target", standin.target)
    assert r.returncode == 2 and "is not a lite6 simulator" in r.stderr and "real arm" in r.stderr, r.stderr
    assert standin.frames == []  # nothing was sent to the arm


def test_the_commands_target_is_the_default(lite6, standin, served):
    r = lite6("-r", standin.target, "sim", "object", "on")
    assert r.returncode == 2 and "is not a lite6 simulator" in r.stderr
    assert lite6("-r", served.target, "sim", "object", "on").returncode == 0
    assert served.call(lambda c: c.s.io.object_present) == 1


def test_nothing_there_is_a_connection_failure(lite6):
    port = free_control_port()
    r = lite6("sim", "input", "tool", "0", "1", "--target", f"tcp://127.0.0.1:{port}")
    assert r.returncode == 3 and "nothing answers" in r.stderr
