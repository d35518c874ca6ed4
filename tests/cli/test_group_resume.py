"""A checkpoint per arm: `run RECIPE -r @GROUP` stopped part-way resumes each arm from its own
step (docs/AUTOMATION.md §2), not from whichever arm wrote a shared checkpoint last."""

from __future__ import annotations

import json
import math
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from lite6cli.recipe.checkpoint import default_path
from lite6cli.sim.clock import SimClock
from lite6cli.sim.store import serials_for

from .test_fleet import cell, lite6_json  # noqa: F401  (the fixture: three served arms a, b, c)

STEPS = """version: 1
name: Four turns
units: {angles: deg}
steps:
  - move_joint: {to: [10, 0, 0, 0, 0, 0], speed: 10}
  - move_joint: {to: [20, 0, 0, 0, 0, 0], speed: 10}
  - move_joint: {to: [30, 0, 0, 0, 0, 0], speed: 10}
  - move_joint: {to: [40, 0, 0, 0, 0, 0], speed: 10}
"""


def serial(sim) -> str:
    return serials_for(":" + sim.target.rsplit(":", 1)[1])[0]


def joint1(sim) -> float:
    return math.degrees(sim.call(lambda ctl: ctl.s.joints[0]))


@pytest.mark.parametrize("cell", [1], indirect=True)  # real time: a, c; b runs 5x, so it is ahead
def test_a_group_stopped_part_way_resumes_each_arm_from_its_own_step(cell, tmp_path: Path) -> None:
    sims, env = cell
    recipe = tmp_path / "turns.yaml"
    recipe.write_text(STEPS)
    sims[1].call(lambda ctl: setattr(ctl, "clock", SimClock(5, start=ctl.tick_time)))
    assert lite6_json(env, "-r", "@cell", "enable")["exit"] == 0
    proc = subprocess.Popen([sys.executable, "-m", "lite6cli", "-r", "@cell", "run", str(recipe)], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while joint1(sims[1]) < 25:  # b is in its third step; a and c in their first
            assert time.monotonic() < deadline and proc.poll() is None, "b never reached step 3"
            time.sleep(0.02)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert proc.returncode == 130, out + err
    steps = {name: json.loads(default_path(recipe, env, serial(sim)).read_text())["next_step"]
             for name, sim in zip("abc", sims)}
    assert steps["b"] >= 3 and steps["a"] < steps["b"] and steps["c"] < steps["b"], steps
    assert lite6_json(env, "-r", "@cell", "enable")["exit"] == 0
    doc = lite6_json(env, "-r", "@cell", "run", str(recipe), "--resume")
    assert {a["name"]: a["result"]["start_at"] for a in doc["arms"]} == steps  # each from its own step
    for sim in sims:  # and every arm ends where the recipe does
        assert joint1(sim) == pytest.approx(40, abs=0.01)
        assert not default_path(recipe, env, serial(sim)).exists()  # a completed run clears its own
