"""Every example recipe passes `recipe check` and runs to completion on the embedded simulator."""

from __future__ import annotations

import json
import math

import pytest

from lite6cli.recipe.validate import validate

from .conftest import RECIPES, events

EXAMPLES = sorted(p.name for p in RECIPES.glob("*.yaml"))


def test_the_examples_are_there():
    assert {"pick_and_place.yaml", "palletize.yaml", "draw_square_circle.yaml", "tool_io_check.yaml",
            "main_cell.yaml"} <= set(EXAMPLES)
    assert any("call" in (RECIPES / name).read_text() for name in EXAMPLES)


@pytest.mark.parametrize("name", EXAMPLES)
def test_example_passes_check(cli, name):
    code, out, err = cli("--json", "recipe", "check", str(RECIPES / name))
    assert code == 0, out + err
    data = json.loads(out)
    plan = validate(RECIPES / name)
    assert data["valid"] and len(data["steps"]) == len(plan.steps)
    moves = [s for s in data["steps"] if s["action"].startswith("move")]
    assert moves and all(s["duration"] > 0 for s in moves)
    assert data["total"] == pytest.approx(sum(s["duration"] for s in data["steps"]), abs=0.05)


@pytest.mark.parametrize("name", EXAMPLES)
def test_example_runs_and_ends_where_its_last_step_says(cli, name):
    plan = validate(RECIPES / name)
    code, out, err = cli("--json", "run", str(RECIPES / name))
    assert code == 0, out + err
    evs = events(out)
    assert evs[0]["event"] == "start" and evs[-1]["event"] == "end" and evs[-1]["ok"]
    assert [e["step"] for e in evs if e["event"] == "step"] == list(range(1, len(plan.steps) + 1))
    last = plan.steps[-1]
    assert last.action.startswith("move") and "joints" in last.args
    assert evs[-1]["joints"] == pytest.approx([math.degrees(q) for q in last.args["joints"]], abs=0.05)
    # and the simulator's saved state agrees
    code, out, _ = cli("--json", "get", "joints")
    assert json.loads(out)["joints"] == pytest.approx(evs[-1]["joints"], abs=0.01)


def test_human_check_output_names_every_step(cli):
    code, out, _ = cli("recipe", "check", str(RECIPES / "draw_square_circle.yaml"))
    assert code == 0
    assert "valid; 15 steps" in out and "move_circle" in out and "move_arc" in out and "total" in out
