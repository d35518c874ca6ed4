"""A checkpoint per arm: `run RECIPE -r @GROUP` stopped part-way resumes each arm from its own
step (docs/AUTOMATION.md §2), not from whichever arm wrote a shared checkpoint last."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from lite6cli.recipe.checkpoint import default_path
from lite6cli.sim.clock import SimClock
from lite6cli.sim.store import serials_for

from ..helpers import eventually
from . import test_fleet
from .test_fleet import lite6_json
from .test_jobs import TURNS, joint1

cell = test_fleet.cell  # the fixture: three served arms a, b, c in group `cell`

def serial(sim) -> str:
    return serials_for(":" + sim.target.rsplit(":", 1)[1])[0]


@pytest.mark.parametrize("cell", [1], indirect=True)  # real time: a, c; b runs 5x, so it is ahead
def test_a_group_stopped_part_way_resumes_each_arm_from_its_own_step(cell, tmp_path: Path) -> None:
    sims, env = cell
    recipe = tmp_path / "turns.yaml"
    recipe.write_text(TURNS)
    sims[1].call(lambda ctl: setattr(ctl, "clock", SimClock(5, start=ctl.tick_time)))
    assert lite6_json(env, "-r", "@cell", "enable")["exit"] == 0
    proc = subprocess.Popen([sys.executable, "-m", "lite6cli", "-r", "@cell", "run", str(recipe)], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    with proc:  # b in its third step, a and c still in their first: stop them all
        reached = eventually(lambda: joint1(sims[1]) >= 25 or proc.poll() is not None, 60)
        proc.send_signal(signal.SIGINT)  # (a no-op if it has ended)
        out, err = proc.communicate(timeout=60)
    assert reached and "RECAP" in out, out + err
    assert proc.returncode == 130, out + err
    for sim in sims:  # every arm stopped (state 4), none still turning
        assert sim.call(lambda c: c.s.state) == 4
    steps = {name: json.loads(default_path(recipe, env, serial(sim)).read_text())["next_step"]
             for name, sim in zip("abc", sims)}
    assert steps["b"] >= 3 and steps["a"] < steps["b"] and steps["c"] < steps["b"], steps
    assert lite6_json(env, "-r", "@cell", "enable")["exit"] == 0
    doc = lite6_json(env, "-r", "@cell", "run", str(recipe), "--resume")
    assert {a["name"]: a["result"]["start_at"] for a in doc["arms"]} == steps  # each from its own step
    for sim in sims:  # and every arm ends where the recipe does
        assert joint1(sim) == pytest.approx(40, abs=0.01)
        assert not default_path(recipe, env, serial(sim)).exists()  # a completed run clears its own
