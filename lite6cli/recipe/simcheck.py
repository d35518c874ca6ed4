"""`recipe check`'s simulated run: the plan on a throwaway simulated arm, in simulated time.

The simulator is the embedded target's own (sim/embedded.py), on a ManualClock
that moves only when the checker runs it, one control tick at a time, so a
minute of motion takes as long as computing it and every step's duration is
exact. Reach, joint limits, speed limits, the safety boundary: whatever the
simulator refuses, the check reports, with the step.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from ..app.startpoint import Start, seed
from ..client.arm import Arm, describe_error
from ..client.connection import Connection
from ..client.transport import EmbeddedTransport
from ..errors import BadInput, ControllerError, Lite6Error
from ..protocol import codes
from ..protocol.reports import decode_report
from ..sim.embedded import TICK, EmbeddedSim
from .model import Op, Plan
from .runner import Events, Options, Runner

MAX_SIM_SECONDS = 24 * 3600.0  # a step that has not finished after a simulated day never will


def throwaway_sim(joints: Sequence[float] | None = None) -> EmbeddedSim:
    """A freshly powered-on simulated arm in memory (at `joints`, if given), saved nowhere."""
    return EmbeddedSim.throwaway(joints)


def connect(sim: EmbeddedSim) -> Arm:
    """A client on the simulator, connected as `lite6` connects to an arm."""
    return Arm(Connection(EmbeddedTransport(sim), 3.0)).connect()


def wait_motion(sim: EmbeddedSim, arm: Arm, on_poll: Callable[[Arm, int], None],
                events: _Collect | None = None) -> None:
    """Run simulated time until the queue is done (sampled into `events`' trace, if given);
    errors as Arm.wait_motion raises them."""
    finished = sim.run_until_idle(lambda: on_poll(arm, sim.arm_state), limit=MAX_SIM_SECONDS,
                                  on_tick=events.on_tick if events else None,
                                  on_moves=events.on_moves if events else None)
    if sim.error_code:
        message, hint = describe_error(sim.error_code, 0)
        raise ControllerError(f"motion stopped: {message}", hint=hint, code=sim.error_code)
    if sim.arm_state in (4, 5):
        raise ControllerError(f"motion stopped: the arm is {codes.STATES[sim.arm_state].name}")
    if not finished:
        raise ControllerError("a step did not finish within a simulated day")


def sleep(sim: EmbeddedSim, seconds: float, on_tick: Callable[[], None] | None = None) -> None:
    """Run simulated time on by `seconds` (a velocity move, a servo stream, polling an input)."""
    if on_tick is None:
        sim.run_for(seconds)
        return
    end = sim.now + seconds
    while sim.now < end - 1e-9:  # tick by tick: the trace samples the path
        sim.run_for(min(TICK, end - sim.now))
        on_tick()


def schedule(sim: EmbeddedSim, script: Sequence[dict]) -> None:
    """An input script's actions (app/siminputs.py), each `after` seconds from now."""
    answer = sim.admin({"script": list(script)})
    if not answer.get("ok"):
        raise BadInput(f"the input script: {answer.get('error')}")


class _Drained(Exception):
    """Rehearsal.wait: the queue is down to what the caller wanted left."""


class Rehearsal:
    """The throwaway simulator `recipe check` rehearses on, for a front end that sends its own
    requests (`lite6 gcode --check` runs its Sender here): started as `start` (the target's
    joints and settings, app/startpoint.py) or freshly powered on, with a client on it;
    `wait` runs simulated time, so a check takes as long as computing the motion."""

    def __init__(self, start: Start | None = None, scene: Any = None):
        self.sim = throwaway_sim(start.joints if start is not None else None)
        self.arm = connect(self.sim)
        if start is not None:
            seed(self.arm, start)
        if scene is not None and scene.objects:  # each request checked as on the target (app/scene.py)
            from ..app.scene import SceneGuard

            self.arm.motion_guard = SceneGuard(lambda: scene)
        self.t0 = self.sim.now

    def wait(self, leave: int = 0) -> None:
        """Until at most `leave` motion commands are queued (0: the queue done); a fault or a
        refused move raises as Arm.wait_motion does."""
        def drained(arm: Arm, state: int) -> None:
            if leave and self.sim.cmdnum <= leave:
                raise _Drained

        try:
            wait_motion(self.sim, self.arm, drained)
        except _Drained:
            pass

    @property
    def elapsed(self) -> float:
        """Simulated seconds since the rehearsal started."""
        return self.sim.now - self.t0


@dataclass
class Trace:
    """What the rehearsal's arm did, sampled at every control tick in which it moved: the path
    `recipe plot` draws is this, not a line between the targets."""

    t: list[float] = field(default_factory=list)  # simulated seconds from the first step
    joints: list[tuple[float, ...]] = field(default_factory=list)  # rad
    pose: list[list[float]] = field(default_factory=list)  # TCP, user frame: mm, rad
    step: list[int] = field(default_factory=list)  # the step moving the arm (-1: the start)
    ends: dict[int, tuple[float, list[float]]] = field(default_factory=dict)  # step -> (t, TCP pose) at its end
    fence: tuple[int, ...] | None = None  # the safety boundary (x max/min, y, z; mm) when it is on
    with_poses: bool = True  # False: joints only (the keep-out check needs no poses: cheaper)


@dataclass
class CheckResult:
    durations: dict[int, float] = field(default_factory=dict)  # step index -> simulated seconds, every run summed
    runs: dict[int, int] = field(default_factory=dict)  # step index -> how often it ran (absent: never)
    failure: Lite6Error | None = None
    failed_step: int | None = None
    total: float = 0.0
    loops: dict[str, int] = field(default_factory=dict)  # "file:line kind" -> iterations rehearsed
    notes: list[str] = field(default_factory=list)
    trace: Trace | None = None  # check(..., trace=True)
    end_joints: tuple[float, ...] = ()  # where the rehearsal left the arm (rad)
    end_pose: list[float] = field(default_factory=list)  # its TCP pose then (mm, rad; user frame)
    failed_target: dict[str, list[float]] | None = None  # the failed step's record (actions.Planned.target)
    contacts: list[tuple[int, Any]] = field(default_factory=list)  # (step, keepout.Contact) in path order
    world_offset: list[float] = field(default_factory=lambda: [0.0] * 6)  # the frames the scene is drawn in


class _Collect(Events):
    def __init__(self, result: CheckResult, sim: EmbeddedSim):
        self.result, self.sim = result, sim
        self.running: list[int] = []  # steps sent and not finished, oldest first
        self.last = -1
        self.t0 = 0.0

    def begin(self, plan: Plan, start: int, estimates: list[float]) -> None:
        self.t0 = self.sim.now
        if self.result.trace is not None:
            self._sample(-1)

    def started(self, index: int, op: Op) -> None:
        self.running.append(index)

    def finished(self, index: int, op: Op, duration: float) -> None:
        self.result.durations[index] = self.result.durations.get(index, 0.0) + duration
        self.result.runs[index] = self.result.runs.get(index, 0) + 1
        if index in self.running:
            self.running.remove(index)
        self.last = index
        trace = self.result.trace
        if trace is not None:
            trace.ends[index] = (self.sim.now - self.t0, self.sim.tcp_pose())

    def stopped(self, index: int, op: Op, reason: str, arm_stopped: bool) -> None:
        self.result.failed_step = index

    def _sample(self, step: int) -> None:
        trace = self.result.trace
        trace.t.append(self.sim.now - self.t0)
        trace.joints.append(self.sim.joints)
        if trace.with_poses:
            trace.pose.append(self.sim.tcp_pose())
        trace.step.append(step)

    def on_tick(self) -> None:
        """After every control tick: a sample when the arm moved (a wait adds none)."""
        if self.sim.joints != self.result.trace.joints[-1]:
            self._sample(self.running[0] if self.running else self.last)

    def on_moves(self, times: list[float], rows) -> None:
        """A stretch of a move run at once: the samples on_tick would have taken, tick by tick."""
        import numpy as np

        trace = self.result.trace
        step = self.running[0] if self.running else self.last
        moved = np.concatenate(([True], (rows[1:] != rows[:-1]).any(axis=1)))
        moved[0] = tuple(rows[0].tolist()) != trace.joints[-1]
        if not moved.all():  # a tick that left the arm where it was adds no sample
            rows = rows[moved]
            times = [t for t, keep in zip(times, moved) if keep]
        trace.t.extend((np.asarray(times) - self.t0).tolist())
        trace.joints.extend(map(tuple, rows.tolist()))
        if trace.with_poses:
            trace.pose.extend(self.sim.tcp_poses(rows).tolist())
        trace.step.extend([step] * len(rows))


def contacts_along(scene: Any, trace: Trace, arm: Arm) -> list[tuple[int, Any]]:
    """Each step's contacts with the scene along the rehearsed path (the trace's joints), the
    TCP offset the rehearsal ended with (app/scene.py's check, on a dense path)."""
    from ..app.calibration import current_offsets
    from ..app.scene import contacts_dense

    if not trace.joints:
        return []
    tcp, _ = current_offsets(arm)
    return contacts_dense(scene, trace.joints, tcp, trace.step)


def contacts_error(plan: Plan, contacts: Sequence[tuple[int, Any]]) -> BadInput:
    """Every contact the rehearsed path makes with the scene, each with its step: `lite6 run`
    refuses such a recipe before sending anything, `recipe check` reports it (exit 2)."""
    total = len(plan.steps)
    lines = []
    for index, contact in contacts:
        op = plan.steps[index] if 0 <= index < total else None
        where = f"step {index + 1} of {total} ({op.where}, {op.label})" if op else "the start"
        lines.append(f"{where}: {contact.describe()}")
    return BadInput(f"{len(contacts)} contact{'s' if len(contacts) != 1 else ''} with the scene:\n  "
                    + "\n  ".join(lines), hint="move the objects in the scene or change the steps")


def set_inputs(sim: EmbeddedSim, inputs: Mapping[tuple[str, int], int]) -> None:
    """`--input controller.3=1`: the rehearsal's simulator reads these levels."""
    for (kind, pin), level in inputs.items():
        sim.set_input(kind, pin, level)


def check(plan: Plan, scale: float = 1.0, joints: Sequence[float] | None = None,
          inputs: Mapping[tuple[str, int], int] | None = None, trace: bool = False,
          start: Start | None = None, script: Sequence[dict] | None = None,
          scene: Any = None) -> CheckResult:
    """Run every step on a throwaway simulator; the durations, and the first failure if any;
    with `trace`, the path the arm took (CheckResult.trace). The throwaway starts as `start`
    (an arm's joints and settings, app/startpoint.py), else at `joints`, else freshly
    powered on. A loop that ends on a condition is taken at most runner.REHEARSAL_LOOPS times.
    With an input `script` (timed actions, as app/siminputs.py reads them) the inputs change on
    the simulator's clock: `wait_for` waits for them, and a loop on a condition runs until the
    script has nothing more to change. With a keep-out `scene` (kinematics.keepout.Scene) the
    rehearsed path is checked against it afterwards, step by step: every contact, in
    CheckResult.contacts (the rehearsal itself does not stop at one, so all are found)."""
    with_scene = scene is not None and bool(scene.objects)
    sim = throwaway_sim(start.joints if start is not None else joints)
    set_inputs(sim, inputs or {})
    arm = connect(sim)
    if start is not None:
        seed(arm, start)
    if script:
        schedule(sim, script)
    result = CheckResult(trace=Trace() if trace else Trace(with_poses=False) if with_scene else None)
    events = _Collect(result, sim)
    sampled = events if result.trace is not None else None
    runner = Runner(arm, plan, events, Options(scale=scale, simulated=True),
                    wait=lambda on_poll: wait_motion(sim, arm, on_poll, sampled), clock=lambda: sim.now,
                    sleep=lambda seconds: sleep(sim, seconds, sampled.on_tick if sampled else None),
                    inputs_pending=(lambda: sim.inputs_pending) if script else None)
    try:
        result.total = runner.run()
    except Lite6Error as exc:
        result.failure = exc
    for info in plan.loops:
        result.loops[f"{info.mark.where} {info.kind}"] = runner.loop_counts.get(info.key, 0)
    result.notes = list(runner.notes)
    index, target, _ = runner.stopped_at
    if result.failure is not None and index == result.failed_step:
        result.failed_target = target  # where the step was queued to end, in the frames in force
    result.end_joints, result.end_pose = sim.joints, sim.tcp_pose()
    if with_scene:
        result.contacts = contacts_along(scene, result.trace, arm)
        if trace:  # recipe plot draws the scene (base frame) beside the path (user frame)
            from ..app.calibration import current_offsets

            result.world_offset = current_offsets(arm)[1]
    if trace:
        frame = arm.report_once("rich")
        if frame is not None:  # the boundary as the controller reports it (docs/PROTOCOL.md §7)
            rep = decode_report(frame)
            if rep.fence_on and rep.reduced_boundary:
                result.trace.fence = tuple(rep.reduced_boundary)
    return result
