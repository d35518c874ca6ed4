"""One-off commands chain across processes on the embedded default, and work against `sim serve`."""

from __future__ import annotations

import json

import pytest


def test_embedded_state_persists_between_commands(lite6):
    assert lite6("enable").returncode == 0
    r = lite6("move", "joint", "30", "0", "60", "0", "60", "0")
    assert r.returncode == 0, r.stderr
    joints = json.loads(lite6("--json", "get", "joints").stdout)["joints"]
    assert joints == pytest.approx([30, 0, 60, 0, 60, 0], abs=1e-3)
    status = json.loads(lite6("--json", "status").stdout)
    assert set(status) >= {"state", "mode", "error_code", "warn_code", "joints", "pose", "cmdnum"}
    assert status["state"] == 2 and status["joints"] == pytest.approx(joints, abs=1e-6)


def test_no_wait_motion_is_completed_before_the_process_exits(lite6):
    lite6("enable")
    r = lite6("move", "joint", "-20", "10", "20", "0", "10", "0", "--no-wait")
    assert r.returncode == 0 and "queued" in r.stdout
    joints = json.loads(lite6("--json", "get", "joints").stdout)["joints"]
    assert joints == pytest.approx([-20, 10, 20, 0, 10, 0], abs=1e-3)


def test_named_simulators_are_separate(lite6):
    lite6("-r", "sim://left", "enable")
    lite6("-r", "sim://left", "move", "joint", "10", "0", "0", "0", "0", "0")
    left = json.loads(lite6("-r", "sim://left", "--json", "get", "joints").stdout)["joints"]
    right = json.loads(lite6("-r", "sim://right", "--json", "get", "joints").stdout)["joints"]
    assert left[0] == pytest.approx(10, abs=1e-3) and right[0] == 0


def test_env_var_and_config_file_pick_the_target(lite6, lite6_env, tmp_path):
    lite6("-r", "sim://cfg", "enable")
    lite6("-r", "sim://cfg", "move", "joint", "5", "0", "0", "0", "0", "0")
    by_env = json.loads(lite6("--json", "get", "joints", env={"LITE6_ROBOT": "sim://cfg"}).stdout)
    assert by_env["joints"][0] == pytest.approx(5, abs=1e-3)
    cfg = tmp_path / "config" / "lite6" / "config.yaml"
    cfg.parent.mkdir(parents=True)
    cfg.write_text("robot: sim://cfg\nradians: true\n")
    by_file = json.loads(lite6("--json", "get", "joints").stdout)
    assert by_file["joints"][0] == pytest.approx(0.0872665, abs=1e-5)  # radians from the config file
    over = json.loads(lite6("-r", "sim://other", "--json", "get", "joints").stdout)
    assert over["joints"][0] == 0  # the command line wins


def test_same_commands_against_sim_serve(lite6, served):
    t = served.target
    assert lite6("-r", t, "enable").returncode == 0
    r = lite6("-r", t, "move", "line", "250", "0", "200", "180", "0", "0", "--speed", "200")
    assert r.returncode == 0, r.stderr
    pose = json.loads(lite6("-r", t, "--json", "get", "position").stdout)["position"]
    assert pose[:3] == pytest.approx([250, 0, 200], abs=0.01)
    assert json.loads(lite6("-r", t, "--json", "status").stdout)["state"] == 2
    info = json.loads(lite6("-r", t, "--json", "info").stdout)
    assert info["model"] == "Lite 6" and info["axis"] == 6


def test_reports_over_tcp_and_embedded(lite6, served):
    lines = lite6("-r", served.target, "--json", "report", "--count", "3", "--stream", "develop").stdout.splitlines()
    assert len(lines) == 3 and all(json.loads(x)["stream"] == "develop" for x in lines)
    lines = lite6("--json", "report", "--count", "2").stdout.splitlines()
    assert [json.loads(x)["stream"] for x in lines] == ["rich", "rich"]


def test_fault_injection_command_against_a_served_simulator(lite6, served):
    r = lite6("sim", "fault", "collision", "--target", served.target)
    assert r.returncode == 0 and "31" in r.stdout
    errors = json.loads(lite6("-r", served.target, "--json", "errors").stdout)
    assert errors["error_code"] == 31 and "collision" in errors["error"]
    rec = json.loads(lite6("-r", served.target, "--json", "recover").stdout)
    assert rec["recovered"] and rec["before"]["error_code"] == 31


def test_recover_explains_each_step(lite6):
    lite6("enable")
    lite6("sim", "fault", "estop")
    pressed = lite6("recover")  # refused while the e-stop is pressed, as on the controller
    assert pressed.returncode == 4 and "error 1" in pressed.stderr
    assert "released" in lite6("sim", "fault", "clear").stdout
    r = lite6("recover")
    assert r.returncode == 0, r.stderr
    assert "error 1:" in r.stdout and "clear the error" in r.stdout and "state 2 standby" in r.stdout
