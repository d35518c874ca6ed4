"""The recorder against the Click tree it reads, and recordings of every recordable command."""

from __future__ import annotations

import io

import click
import pytest
import yaml

from lite6cli.app.env import Environment
from lite6cli.cli.main import cli, run
from lite6cli.recipe import vocabulary
from lite6cli.recipe.validate import validate
from lite6cli.repl.recorder import HANDLERS, Params

from .test_meta import TYPED


def command_at(path: str) -> click.Command | None:
    command: click.Command | None = cli
    ctx = click.Context(cli)
    for word in path.split():
        if not isinstance(command, click.Group):
            return None
        command = command.get_command(ctx, word)
    return command


@pytest.mark.parametrize("path", sorted(HANDLERS))
def test_each_recorded_command_exists_and_every_parameter_is_read_or_ignored(path):
    command = command_at(path)
    assert command is not None and not isinstance(command, click.Group), f"no command `lite6 {path}`"
    names = {p.name for p in command.params if p.expose_value}
    handler = HANDLERS[path]
    assert set(handler.reads) <= names, f"`{path}` has no parameter {set(handler.reads) - names}"
    assert set(handler.ignores) <= names, f"`{path}` has no parameter {set(handler.ignores) - names}"
    assert not set(handler.reads) & set(handler.ignores)
    # a new option must be recorded or declared as not changing the step, never dropped unseen
    assert names <= set(handler.reads) | set(handler.ignores), f"`{path}`: {names - set(handler.reads)} unread"


def test_a_handler_sees_only_the_parameters_it_declares():
    p = Params({"pin": 1, "value": 0, "json_": True}, ("pin", "value"))
    assert p == {"pin": 1, "value": 0}
    with pytest.raises(KeyError, match="without declaring it"):
        p["json_"]


# one line per recorded command (the ones test_meta.py's TYPED has, and the rest), and the step it writes
LINES = [
    ("move circle 250 0 250 180 0 0  200 0 300 180 0 0 --percent 50 --speed 80",
     {"move_circle": {"pose1": "p3", "pose2": "p4", "percent": 50, "speed": 80}}),
    ("vacuum on", {"vacuum": True}),  # YAML 1.1 reads on/off as true/false; recipes accept both
    ("vacuum off --wait --wait-timeout 2", {"vacuum": {"state": False, "wait": True, "timeout": 2}}),
    ("gpio controller set 3 1", {"gpio": {"controller": 3, "value": 1}}),
    ("gripper open", {"gripper": "open"}),
    ("gripper stop", {"gripper": "stop"}),
    ("set tcp-offset 0 0 60 0 0 0", {"set": {"tcp_offset": [0, 0, 60, 0, 0, 0]}}),
    ("set tcp-load 0.3 0 0 30", {"set": {"tcp_load": {"mass": 0.3, "center": [0, 0, 30]}}}),
    ("move line 0 0 -20 0 0 0 --tool", {"move_line": {"to": [0, 0, -20, 0, 0, 0], "tool": True}}),
    ("vacuum on --hardware-version 2", {"vacuum": {"state": True, "hardware_version": 2}}),  # TO3/TO4
]
START = [("move joint 0 10 40 0 30 0 --speed 120", {"move_joint": {"to": "p1", "speed": 120}}),
         ("move line 200 0 200 180 0 0 --speed 200", {"move_line": {"to": "p2", "speed": 200}})]


def test_every_recorded_command_and_recordable_action_is_recorded_and_reads_back(shell, environ, tmp_path):
    typed = [line for line in TYPED if not line.startswith(":")] + [line for line, _ in START + LINES]
    assert {path for path in HANDLERS if any(line.startswith(path + " ") or line == path for line in typed)} \
        == set(HANDLERS)
    path = tmp_path / "more.yaml"
    shell("enable")
    assert shell(f":record {path}") == 0
    for line, _ in START + LINES:
        assert shell(line) == 0, (line, shell.err)
    assert shell(":record stop") == 0
    recipe = yaml.safe_load(path.read_text())
    assert recipe["steps"] == [step for _, step in START + LINES]
    plan = validate(path)  # the validator reads every recorded step back
    assert [op.action for op in plan.steps] == [next(iter(step)) for _, step in START + LINES]
    assert plan.steps[3].args == {"on": True, "wait": False, "timeout": 3.0, "hardware_version": 1}
    assert plan.steps[4].args == {"on": False, "wait": True, "timeout": 2.0, "hardware_version": 1}
    assert plan.steps[-1].args == {"on": True, "wait": False, "timeout": 3.0, "hardware_version": 2}
    assert plan.steps[5].args == {"io": "controller", "pin": 3, "value": 1}
    assert plan.steps[8].args["settings"][0][1:3] == ("set_tcp_offset", {"offset": (0.0, 0.0, 60.0, 0.0, 0.0, 0.0)})
    recordable = {a.name for a in vocabulary.ACTIONS.values() if a.write is not vocabulary.NOT_RECORDABLE}
    assert recordable <= {op.action for op in plan.steps} | {"move_arc", "move_home", "wait"}  # these: TYPED
    env = Environment(stdout=io.StringIO(), stderr=io.StringIO(),
                      environ={**environ, "XDG_STATE_HOME": str(tmp_path / "check")})
    assert run(["recipe", "check", str(path)], env) == 0, env.stderr.getvalue()


def test_a_setting_that_is_not_motion_is_not_recorded(shell, tmp_path):
    path = tmp_path / "fence.yaml"
    assert shell(f":record {path}") == 0
    assert shell("set fence off") == 0
    assert shell(":record stop") == 0
    assert yaml.safe_load(path.read_text())["steps"] == []


def test_a_recording_in_radians_is_written_in_degrees(shell, tmp_path):
    path = tmp_path / "rad.yaml"
    shell("enable")
    assert shell(f":record {path}") == 0
    assert shell("--radians set tcp-offset 0 0 60 0 0 1.5707963267948966") == 0
    assert shell("--radians move joint 0 0.5 0.5 0 0 0 --speed 1") == 0
    assert shell(":record stop") == 0
    steps = yaml.safe_load(path.read_text())["steps"]
    assert steps[0] == {"set": {"tcp_offset": [0, 0, 60, 0, 0, 90]}}
    assert steps[1]["move_joint"]["speed"] == pytest.approx(57.29578)


def test_a_check_only_move_is_not_recorded_and_a_delayed_vacuum_is_refused(shell, tmp_path):
    path = tmp_path / "checks.yaml"
    shell("enable")
    assert shell(f":record {path}") == 0
    assert shell("move line 250 0 150 180 0 0 --check-only") == 0
    assert shell("gpio controller set 3 1 --now") == 0  # a recipe's step switches when it runs anyway
    assert shell("vacuum on --delay 0.5") == 0  # done, and said not recorded
    assert "not recorded: a recording cannot hold `vacuum --delay`" in shell.err
    assert shell(":record stop") == 0
    assert yaml.safe_load(path.read_text())["steps"] == [{"gpio": {"controller": 3, "value": 1}}]


def test_a_recording_starts_with_the_tool_in_force_and_its_replay_sets_it_again(shell, tmp_path):
    import json

    path = tmp_path / "tool.yaml"
    shell("enable")
    assert shell("set tcp-offset 0 0 60 0 0 90") == 0 and shell("set tcp-load 0.5 0 0 20") == 0
    assert shell(f":record {path}") == 0
    assert shell("move joint 0 10 40 0 30 0 --speed 120") == 0
    assert shell(":record stop") == 0
    recipe = yaml.safe_load(path.read_text())
    assert recipe["setup"] == {"tcp_offset": [0, 0, 60, 0, 0, 90], "tcp_load": {"mass": 0.5, "center": [0, 0, 20]}}
    assert recipe["steps"] == [{"move_joint": {"to": "p1", "speed": 120}}]  # the setup is no step
    assert shell("set tcp-offset 0 0 0 0 0 0") == 0 and shell("set tcp-load 0 0 0 0") == 0  # another tool
    assert shell(f"run {path}") == 0, shell.err
    shell.take()
    assert shell("--json get tcp-offset") == 0 and shell("--json get tcp-load") == 0
    offset, load = (json.loads(line) for line in shell.out.splitlines())
    assert offset["tcp_offset"] == pytest.approx([0, 0, 60, 0, 0, 90], abs=1e-4)
    assert load["tcp_load"] == {"mass": pytest.approx(0.5), "center": pytest.approx([0, 0, 20])}
