"""Meta-commands: :json, :units, :watch, :pose, :record, :teach, :help."""

from __future__ import annotations

import io
import json
from pathlib import Path

import pytest
import yaml

from lite6cli.app.env import Environment
from lite6cli.cli.main import run

from .conftest import Shell


def joints(shell: Shell) -> list[float]:
    shell.take()
    assert shell("--json get joints") == 0
    return json.loads(shell.out)["joints"]


def test_json_on_and_off(shell):
    assert shell(":json on") == 0
    shell.take()
    shell("state")
    assert json.loads(shell.out)["name"] == "stopped"
    shell(":json off")
    shell.take()
    shell("state")
    assert shell.out.startswith("4 stopped")
    shell(":json")
    assert "json output off" in shell.err


def test_units_rad_and_deg(shell):
    shell("enable")
    shell("move joint 90 0 0 0 0 0 --speed 120")
    assert shell(":units rad") == 0
    shell.take()
    shell("get joints")
    assert shell.out.startswith("1.5708,")
    assert shell("move joint 0 0 0 0 0 0 --speed 2") == 0  # radians per second now
    shell(":units deg")
    assert joints(shell)[0] == pytest.approx(0, abs=1e-6)


def test_watch_repeats_a_command(shell):
    assert shell(":watch -n 3 0.05 state") == 0
    assert shell.out.count("4 stopped") == 3
    assert shell.err.count("every 0.05 s: state") == 3


@pytest.mark.parametrize("line", [":watch", ":watch 1", ":watch x state", ":watch 0 state", ":watch -n 0 1 state",
                                  ":watch 1 :watch 1 state"])
def test_watch_usage_errors(shell, line):
    assert shell(line) == 2


def test_pose_save_list_go_delete_and_the_poses_file(shell, environ):
    shell("enable")
    shell("move joint 20 10 30 0 20 0 --speed 120")
    assert shell(":pose save work") == 0
    shell("move joint 0 0 0 0 0 0 --speed 120")
    shell.take()
    assert shell(":pose list") == 0
    assert "work" in shell.out and "20.0 10.0 30.0 0.0 20.0 0.0" in shell.out
    assert shell(":pose go work --speed 120") == 0
    assert joints(shell) == pytest.approx([20, 10, 30, 0, 20, 0], abs=1e-3)
    shell("move joint 0 0 0 0 0 0 --speed 120")
    assert shell(":pose go work --line") == 0  # a straight line to the saved TCP pose
    assert joints(shell) == pytest.approx([20, 10, 30, 0, 20, 0], abs=0.05)
    saved = json.loads((Path(environ["XDG_STATE_HOME"]) / "lite6" / "poses.json").read_text())
    assert saved["poses"]["work"]["joints"] == pytest.approx([20, 10, 30, 0, 20, 0], abs=1e-3)
    later = Shell(environ)  # a new session finds it
    assert later.session.poses.names() == ["work"]
    assert later(":pose delete work") == 0 and later.session.poses.names() == []
    later.close()
    assert shell(":pose save on") == 2  # a YAML word would not survive in a recipe
    assert shell(":pose") == 2 and shell(":pose go") == 2


def test_pose_go_in_radians(shell):
    shell("enable")
    shell("move joint 30 0 0 0 0 0 --speed 120")
    shell(":pose save a")
    shell("move joint 0 0 0 0 0 0 --speed 120")
    shell(":units rad")
    assert shell(":pose go a --speed 2") == 0
    shell(":units deg")
    assert joints(shell)[0] == pytest.approx(30, abs=1e-3)


def test_an_unwritable_poses_file_is_a_warning(environ, tmp_path):
    (tmp_path / "state" / "lite6" / "poses.json").mkdir(parents=True)  # a directory where the file should be
    s = Shell(environ)
    s("enable")
    assert s(":pose save here") == 0
    assert "cannot write the poses file" in s.err and s.session.poses.names() == ["here"]
    s.close()


def test_teach_on_and_off(shell):
    shell("enable")
    assert shell(":teach on") == 0
    shell.take()
    shell("--json mode")
    assert json.loads(shell.out)["mode"] == 2
    assert shell(":teach off") == 0
    shell.take()
    shell("--json mode")
    assert json.loads(shell.out)["mode"] == 0


def test_help_lists_commands_meta_commands_and_keys(shell):
    assert shell(":help") == 0
    for text in (":watch [-n COUNT] SECONDS COMMAND", ":record FILE", ":teach on|off", "move", "Ctrl-R", "F2"):
        assert text in shell.out


TYPED = [
    "move joint 10 0 20 0 20 0 --speed 120",
    "move line 0 0 20 0 0 0 --relative",
    ":pose save lifted",
    "move line 200 0 200 180 0 0 --speed 200",
    "move arc 200 50 200 180 0 0  200 100 150 180 0 0",
    "gripper close",
    "gpio tool set 1 1",
    "pause-for 0.1",
    "move home --speed 120",
    ":pose go lifted --speed 120",
]


def record(shell: Shell, path: Path) -> list[float]:
    shell("enable")
    assert shell(f":record {path}") == 0
    for line in TYPED:
        assert shell(line) == 0, (line, shell.err)
    shell("status")  # not motion: not recorded
    assert shell(":record stop") == 0
    assert f"recorded 9 steps to {path}" in shell.err
    return joints(shell)


def test_record_writes_the_typed_motion_as_a_recipe(shell, tmp_path):
    path = tmp_path / "job.yaml"
    end = record(shell, path)
    recipe = yaml.safe_load(path.read_text())
    assert recipe["version"] == 1 and recipe["units"] == {"angles": "deg"}
    assert recipe["poses"]["p1"] == {"joints": [10, 0, 20, 0, 20, 0]}
    assert recipe["poses"]["lifted"]["joints"] == pytest.approx(end, abs=1e-3)
    assert recipe["steps"] == [
        {"move_joint": {"to": "p1", "speed": 120}},
        {"move_line": {"to": [0, 0, 20, 0, 0, 0], "relative": True}},
        {"move_line": {"to": "p2", "speed": 200}},
        {"move_arc": {"via": "p3", "to": "p4"}},
        {"gripper": "close"},
        {"gpio": {"tool": 1, "value": 1}},
        {"wait": 0.1},
        {"move_home": {"speed": 120}},
        {"move_joint": {"to": "lifted", "speed": 120}},
    ]
    assert shell(":record stop") == 2  # not recording any more


def test_record_usage(shell, tmp_path):
    assert shell(f":record {tmp_path / 'no' / 'such' / 'dir.yaml'}") == 2
    assert shell(f":record {tmp_path}") == 2
    assert shell(f":record {tmp_path / 'a.yaml'}") == 0
    assert shell(f":record {tmp_path / 'b.yaml'}") == 2  # one recording at a time
    shell(":record")
    assert "recording to" in shell.err


def test_a_recording_still_open_is_written_when_the_shell_ends(environ, tmp_path):
    s = Shell(environ)
    s("enable")
    s(f":record {tmp_path / 'left.yaml'}")
    s("move joint 5 0 0 0 0 0 --speed 120")
    s.close()
    assert "move_joint" in (tmp_path / "left.yaml").read_text()


def test_lite6_run_accepts_the_recording_and_reproduces_the_motion(shell, environ, tmp_path):
    path = tmp_path / "job.yaml"
    end = record(shell, path)
    shell.close()
    fresh = {**environ, "XDG_STATE_HOME": str(tmp_path / "fresh")}
    for argv in (["enable"], ["run", str(path)]):
        env = Environment(stdout=io.StringIO(), stderr=io.StringIO(), environ=fresh)
        assert run(argv, env) == 0, env.stderr.getvalue()
    env = Environment(stdout=io.StringIO(), stderr=io.StringIO(), environ=fresh, json=True)
    run(["--json", "get", "joints"], env)
    assert json.loads(env.stdout.getvalue())["joints"] == pytest.approx(end, abs=1e-3)
