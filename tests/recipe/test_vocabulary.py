"""The step vocabulary: every action is complete, and recipes/README.md documents exactly these."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from lite6cli.recipe import vocab, vocabulary  # noqa: F401  (importing vocab registers every action)
from lite6cli.recipe.validate import STRUCTURE

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("name", sorted(vocabulary.ACTIONS))
def test_every_action_is_complete(name):
    action = vocabulary.get(name)
    assert action.name == name
    for part in (action.read, action.execute, action.estimate):
        assert callable(part), f"{name}: {part!r}"
    assert isinstance(action.queued, bool) and isinstance(action.motion, bool)
    assert action.queued or not action.motion, f"{name}: motion goes through the queue"
    assert action.write is vocabulary.NOT_RECORDABLE or callable(action.write)


def test_queued_and_motion_actions():
    queued = {n for n, a in vocabulary.ACTIONS.items() if a.queued}
    motion = {n for n, a in vocabulary.ACTIONS.items() if a.motion}
    assert motion == {"move_joint", "move_line", "move_home", "move_arc", "move_circle"}
    assert queued == motion | {"gripper", "vacuum", "gpio", "wait"}
    assert {n for n, a in vocabulary.ACTIONS.items() if a.write is vocabulary.NOT_RECORDABLE} == {
        "wait_for", "log", "recover", "analog", "traj", "servo_stream", "velocity"}  # the shell has no recorder for these


def test_an_action_registers_once_and_an_unknown_one_is_named():
    with pytest.raises(RuntimeError, match="wait is registered twice"):
        vocabulary.register(vocabulary.get("wait"))
    with pytest.raises(KeyError, match="'jump'"):
        vocabulary.get("jump")


def readme_actions() -> list[str]:
    text = (ROOT / "recipes" / "README.md").read_text()
    section = re.search(r"^## The format\n(.*?)(?=^## |\Z)", text, re.S | re.M).group(1)
    table = re.search(r"^\| action \| value \|\n\|[-|]+\|\n((?:\|.*\n)+)", section, re.M).group(1)
    return re.findall(r"^\| `(\w+)` \|", table, re.M)


def test_the_readme_documents_every_action_and_no_other():
    documented = readme_actions()
    assert len(documented) == len(set(documented)) > 10  # the table was found, each action once
    assert set(documented) == set(vocabulary.ACTIONS) | set(STRUCTURE)
    assert not set(vocabulary.ACTIONS) & set(STRUCTURE)


def test_a_step_is_written_in_flow_style():
    assert vocabulary.get("move_line").step_text(vocabulary.get("move_line").write(
        [0, 0, 20.00000001, 0, 0, 0], relative=True, speed=50)) == \
        "  - move_line: {to: [0, 0, 20, 0, 0, 0], relative: true, speed: 50}"
    assert vocabulary.get("move_joint").step_text(vocabulary.get("move_joint").write("p1")) == "  - move_joint: p1"
    assert vocabulary.get("gpio").step_text(vocabulary.get("gpio").write("tool", 1, 0)) == \
        "  - gpio: {tool: 1, value: 0}"
    assert vocabulary.flow({"name": "two words", "x": -0.0}) == '{name: "two words", x: 0}'


@pytest.mark.parametrize("module", ["runner.py", "progress.py", "checkpoint.py", "estimate.py"])
def test_the_runner_and_its_readers_ask_the_action_not_its_name(module):
    """What an action switches, where it ends, whether it recovers: attributes of its record."""
    source = (ROOT / "lite6cli" / "recipe" / module).read_text()
    named = [name for name in vocabulary.ACTIONS if f'"{name}"' in source or f"'{name}'" in source]
    assert named == [], f"recipe/{module} names {named}"
