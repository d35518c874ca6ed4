"""Global options: --trace, --dry-run, --radians, --timeout, the config file, NO_COLOR."""

from __future__ import annotations

import json
import math

import pytest

from lite6cli.client.connection import parse_version

from ..inprocess import invoke


def test_trace_shows_every_frame_hex_and_decoded(lite6):
    r = lite6("--trace", "get", "joints")
    assert r.returncode == 0
    lines = [ln for ln in r.stderr.splitlines() if ln.startswith(("->", "<-"))]
    assert lines[0].startswith("-> 00 01 00 02 00 01 01  get_version")
    assert any(ln.startswith("<- ") and "get_joint_pos" in ln and "joints=0, 0" in ln for ln in lines)
    assert r.stdout.strip() == "0, 0, 0, 0, 0, 0"  # the trace stays off stdout


def test_dry_run_shows_frames_and_touches_nothing(lite6, lite6_env, tmp_path):
    r = lite6("--dry-run", "move", "joint", "60", "0", "0", "0", "0", "0")
    assert r.returncode == 0
    assert "move_joint joints=1.047198" in r.stderr and "92 0a 86 3f" in r.stderr
    assert not (tmp_path / "state").exists()  # the simulator was never opened


def test_radians_flag_and_env(lite6):
    lite6("enable")
    lite6("--radians", "move", "joint", "0.5", "0", "0", "0", "0", "0")
    deg = json.loads(lite6("--json", "get", "joints").stdout)["joints"][0]
    rad = json.loads(lite6("--json", "get", "joints", env={"LITE6_RADIANS": "1"}).stdout)["joints"][0]
    assert deg == pytest.approx(math.degrees(0.5), abs=1e-3) and rad == pytest.approx(0.5, abs=1e-6)
    r = lite6("--radians", "move", "joint", "0", "0", "-0.2", "0", "0", "0")
    assert r.returncode == 2 and "rad" in r.stderr  # the range is shown in the unit typed


def test_bad_config_file_is_a_warning_not_a_crash(lite6, tmp_path):
    cfg = tmp_path / "config" / "lite6" / "config.yaml"
    cfg.parent.mkdir(parents=True)
    cfg.write_text("robot: [unclosed\n")
    r = lite6("status")
    assert r.returncode == 0 and "warning: ignoring" in r.stderr
    cfg.write_text("colour: blue\n")
    r = lite6("status")
    assert r.returncode == 0 and "unknown setting 'colour'" in r.stderr


def test_corrupt_simulator_state_warns_and_starts_fresh(lite6, tmp_path):
    state = tmp_path / "state" / "lite6" / "sim" / "default.json"
    state.parent.mkdir(parents=True)
    state.write_text("{broken")
    r = lite6("status")
    assert r.returncode == 0 and "corrupt" in r.stderr and "freshly powered-on" in r.stderr


def test_version_parsing():
    v = parse_version("6,9,LI1006,DL1000,v2.5.5")
    assert (v["axis"], v["device_type"], v["firmware"]) == (6, 9, (2, 5, 5))
    assert parse_version("v1.2.3")["firmware"] == (1, 2, 3) and "axis" not in parse_version("v1.2.3")


def test_help_has_examples_for_every_command(tmp_path, capsys):
    from lite6cli.cli.main import COMMANDS

    for name in COMMANDS:
        result, env = invoke([name, "--help"], {"XDG_STATE_HOME": str(tmp_path)})
        text = capsys.readouterr().out  # Click prints help itself
        assert result.exit_code == 0, name
        assert f"Usage: lite6 {name}" in text and "Example" in text, name
