"""The runner against a throwaway simulator: blending, timing, speed scale, and stopping safely."""

from __future__ import annotations

import pytest

from lite6cli.client.arm import Arm
from lite6cli.errors import ConnectionFailed, ControllerError, Interrupted
from lite6cli.recipe.estimate import estimate
from lite6cli.recipe.runner import Events, Options, Runner
from lite6cli.recipe.simcheck import check, connect, throwaway_sim, wait_motion
from lite6cli.recipe.validate import validate
from lite6cli.sim.embedded import EmbeddedSim

from .conftest import RECIPES

SQUARE = """
    version: 1
    poses:
      home: {joints: [0, 10, 40, 0, 30, 0]}
    steps:
      - move_joint: home
      - move_line: [210, -40, 150, 180, 0, 0]
      - move_line: {to: [290, -40, 150, 180, 0, 0], radius: RADIUS}
      - move_line: {to: [290, 40, 150, 180, 0, 0], radius: RADIUS}
      - move_line: {to: [210, 40, 150, 180, 0, 0], radius: RADIUS}
      - move_line: [210, -40, 150, 180, 0, 0]
      - gripper: open
      - move_joint: {to: home, speed: 60}
    """


def square(radius: float | None = None) -> str:
    return SQUARE.replace(", radius: RADIUS", "" if radius is None else f", radius: {radius}")


class Recorder(Events):
    def __init__(self, log: list):
        self.log = log

    def started(self, index, op):
        self.log.append(("started", index + 1))

    def finished(self, index, op, duration):
        self.log.append(("finished", index + 1, duration))

    def stopped(self, index, op, reason, arm_stopped):
        self.log.append(("report", index + 1, reason, arm_stopped))


def run_on(sim: EmbeddedSim, plan, log: list, *, arm: Arm | None = None, wait=None, **kw):
    arm = arm or connect(sim)
    runner = Runner(arm, plan, Recorder(log), Options(simulated=True, **kw.pop("options", {})),
                    wait=wait or (lambda on_poll: wait_motion(sim, runner.arm, on_poll)), clock=sim.clock.now, **kw)
    return runner, runner.run


def test_blended_moves_are_queued_together_and_finish_in_order(write):
    plan = validate(write("r.yaml", square(10)))
    sim, log = throwaway_sim(), []
    _, run = run_on(sim, plan, log)
    run()
    # steps 3-5 blend: all three are sent before the first of them is reported finished
    assert [e[:2] for e in log[4:12]] == [("started", 3), ("started", 4), ("started", 5), ("started", 6),
                                          ("finished", 3), ("finished", 4), ("finished", 5), ("finished", 6)]
    assert all(e[2] > 0.1 for e in log if e[0] == "finished" and 2 <= e[1] <= 6)
    assert sim.controller.s.joints == pytest.approx(plan.steps[-1].args["joints"])


def test_blending_saves_time(write):
    blended = check(validate(write("a.yaml", square(15)))).total
    sharp = check(validate(write("b.yaml", square()))).total
    assert 0.1 < sharp - blended < 1.0


def test_speed_scale_slows_every_move(write):
    plan = validate(write("r.yaml", square()))
    full, half = check(plan), check(plan, scale=0.5)
    for i, op in enumerate(plan.steps):
        if op.action.startswith("move"):
            assert half.durations[i] > 1.5 * full.durations[i], op.label


@pytest.mark.parametrize("name", ["pick_and_place.yaml", "draw_square_circle.yaml", "palletize.yaml"])
def test_the_estimate_agrees_with_the_simulator(name):
    plan = validate(RECIPES / name)
    simulated = check(plan).total
    estimated = sum(estimate(plan.steps, [0.0] * 6, plan.setup))
    assert estimated == pytest.approx(simulated, rel=0.08)


def test_a_fault_stops_the_arm_first_then_reports_then_checkpoints(write):
    plan = validate(write("r.yaml", square()))
    sim, log = throwaway_sim(), []
    arm = connect(sim)
    real_stop = arm.stop

    def stop():
        log.append(("stop", sim.controller.s.state))
        return real_stop()

    arm.stop = stop

    def wait(on_poll):
        if runner.current is plan.steps[3]:  # step 4 is moving: a collision
            sim.clock.advance(0.2)
            sim.controller.advance()
            sim.controller.fault(31)
        wait_motion(sim, arm, on_poll)

    def on_stop(index, op, reason):
        log.append(("checkpoint", index + 1, op.where))
        return "resume hint"

    runner, run = run_on(sim, plan, log, arm=arm, wait=wait, on_stop=on_stop)
    with pytest.raises(ControllerError) as info:
        run()
    tail = [e[0] for e in log[-3:]]
    assert tail == ["stop", "report", "checkpoint"]
    assert log[-2][1] == 4 and "collision" in log[-2][2]
    assert log[-1] == ("checkpoint", 4, "r.yaml:8")
    message = str(info.value)
    assert message.startswith("step 4 of 8 (r.yaml:8, move_line [290, 40, 150, 180, 0, 0]): ")
    assert "the arm is stopped" in message and info.value.exit_code == 4
    assert "resume hint" in info.value.hint
    assert sim.controller.s.state == 4 and sim.controller.cmdnum == 0


def test_a_lost_connection_stops_the_arm_over_a_new_one(write):
    plan = validate(write("r.yaml", square()))
    sim, log = throwaway_sim(), []
    arm = connect(sim)
    fresh = []

    def dead(*a, **k):
        raise ConnectionFailed("tcp://arm closed the connection")

    def wait(on_poll):  # as Arm.wait_motion would find it: the next poll fails
        if runner.current is plan.steps[2]:
            arm.conn.request = dead
            sim.clock.advance(0.1)
            sim.controller.advance()
            assert sim.controller.s.state == 1  # still moving when the connection goes
            dead()
        wait_motion(sim, arm, on_poll)

    def reconnect():
        fresh.append(connect(sim))
        return fresh[-1]

    runner, run = run_on(sim, plan, log, arm=arm, wait=wait, reconnect=reconnect)
    with pytest.raises(ConnectionFailed) as info:
        run()
    assert len(fresh) == 1 and info.value.exit_code == 3
    assert sim.controller.s.state == 4 and sim.controller.cmdnum == 0
    assert log[-1][:2] == ("report", 3) and log[-1][3] is True
    assert "closed the connection; the arm is stopped" in str(info.value)


def test_no_reconnection_means_no_confirmed_stop(write):
    plan = validate(write("r.yaml", square()))
    sim, log = throwaway_sim(), []
    arm = connect(sim)

    def wait(on_poll):
        def dead(*a, **k):
            raise ConnectionFailed("gone")
        arm.conn.request = dead
        dead()

    _, run = run_on(sim, plan, log, arm=arm, wait=wait)
    with pytest.raises(ConnectionFailed) as info:
        run()
    assert "could not be reached to stop it and may still be moving: check it now!" in str(info.value)


def test_ctrl_c_is_interrupted_after_the_stop(write):
    plan = validate(write("r.yaml", square()))
    sim, log = throwaway_sim(), []

    def wait(on_poll):
        if runner.current is plan.steps[1]:
            sim.clock.advance(0.1)
            sim.controller.advance()
            raise KeyboardInterrupt
        wait_motion(sim, runner.arm, on_poll)

    runner, run = run_on(sim, plan, log, wait=wait)
    with pytest.raises(Interrupted) as info:
        run()
    assert info.value.exit_code == 130
    assert sim.controller.s.state == 4 and sim.controller.cmdnum == 0
    assert log[-1][:3] == ("report", 2, "interrupted (Ctrl-C)")


def test_start_and_skip(write):
    plan = validate(write("r.yaml", square()))
    sim, log = throwaway_sim(), []
    answers = iter(["run", "skip", "run", "quit"])
    _, run = run_on(sim, plan, log, options={"start": 2, "confirm": lambda i, op: next(answers)})
    with pytest.raises(Interrupted):
        run()
    assert [e[:2] for e in log if e[0] == "finished"] == [("finished", 3), ("finished", 5)]
    assert log[-1][:3] == ("report", 6, "stopped by the operator")


def test_an_arm_in_error_is_refused_before_anything_moves(write):
    plan = validate(write("r.yaml", square()))
    sim, log = throwaway_sim(), []
    sim.controller.fault(31)
    _, run = run_on(sim, plan, log)
    with pytest.raises(ControllerError, match="the arm is not ready: controller error 31"):
        run()
    assert log == []
