"""on_error's `resume` after a relative step failed partway: the step finishes at the absolute
target it had when it started, instead of running its whole offset again from where the arm stopped.

The fault (a collision) comes halfway through the step, on the rehearsal simulator's clock.
"""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from lite6cli.recipe.runner import Options, Runner
from lite6cli.recipe.simcheck import connect, sleep, throwaway_sim, wait_motion
from lite6cli.recipe.validate import validate
from lite6cli.sim import faults

from .test_control import Log

RECIPE = """
    version: 1
    on_error: [recover, {log: "recovered at y = {pose(2)}"}, resume]
    steps:
      - move_joint: {pose: [250, 0, 200, 180, 0, 0]}
      - MOVE
      - log: "done at y = {pose(2)}"
    """


def run_with_collision(write, move: str) -> tuple[Log, object]:
    plan = validate(write("r.yaml", RECIPE.replace("MOVE", move)))
    sim = throwaway_sim()
    fired = []

    def on_tick():
        task = sim.controller.current
        if not fired and task is not None and getattr(task, "register", None) in (21, 83) and task.elapsed > 1.5:
            fired.append(faults.inject(sim.controller, "collision"))

    ticks = SimpleNamespace(on_tick=on_tick, on_moves=None)  # tick by tick: the collision comes mid-move
    log = Log()
    runner = Runner(connect(sim), plan, log, Options(allow_recover=True),
                    wait=lambda on_poll: wait_motion(sim, runner.arm, on_poll, ticks), clock=lambda: sim.now,
                    sleep=lambda seconds: sleep(sim, seconds))
    runner.run()
    assert fired, "the collision never came"
    return log, sim


@pytest.mark.parametrize("move", ["move_line: {to: [0, 40, 0, 0, 0, 0], relative: true, speed: 10}",
                                  "move_line: {to: [0, 40, 0, 0, 0, 0], tool: true, speed: 10}"])
def test_resume_after_a_relative_step_failed_partway_finishes_at_its_target(write, move):
    log, sim = run_with_collision(write, move)
    stopped_y = float(log.messages[0].split("= ")[1])
    assert 5 < abs(stopped_y) < 35  # it did stop partway
    end = sim.tcp_pose()
    goal_y = 40.0 if "relative" in move else -40.0  # the tool frame is turned about x (roll 180)
    assert end[1] == pytest.approx(goal_y, abs=0.1), (stopped_y, end)  # not stopped_y + 40
    assert end[0] == pytest.approx(250, abs=0.1) and end[2] == pytest.approx(200, abs=0.1)
    assert log.messages[-1] == f"done at y = {goal_y:g}"
    assert log.steps == [1, 2, 3]
