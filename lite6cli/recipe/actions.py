"""What every step's executor shares: the run's `Context`, targets as poses or joints, and
`Planned`, the one record of where a queued motion step ends.

Each action's executor lives with the rest of the action in `recipe/vocab/`
(see vocabulary.py); `execute` runs a step through it. Targets given as
joints are turned into poses (and poses into joints) by the controller's own
FK/IK, so TCP and world offsets are honoured.

A motion step is resolved once, when it is queued (`resolved`): from where the
motion queued before it ends (`Context.planned`), or from the arm when the
queue is empty, to the absolute end it leads to in the frames in force. The
workspace check, the next step's start, the checkpoint (resume) and the
rehearsal's picture all read that record (docs/DESIGN.md §3).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from ..client.arm import Arm, WaitTimeout
from ..errors import ControllerError
from . import vocabulary
from .model import Op

POLL = 0.1  # s between input reads while waiting for one
TARGETS = ("joints", "pose", "arc_start")  # the kinds of target a checkpoint carries


@dataclass(frozen=True, slots=True)
class Planned:
    """Where one queued motion step ends, resolved when it was queued (wire units: mm, rad).

    `end` is {"pose": [...]} or {"joints": [...]}, as the step names its target; `start` is
    where a step given from where it starts (an offset, an arc) was resolved from, the same
    form; `arc` marks an arc, which a resumed run must begin where it began."""

    end: dict[str, list[float]]
    start: dict[str, list[float]] | None = None
    arc: bool = False

    @property
    def target(self) -> dict[str, list[float]]:
        """What the checkpoint carries: the end, or where an arc is drawn from."""
        if self.arc and self.start is not None:
            return {"arc_start": list(self.start["pose"])}
        return {k: list(v) for k, v in self.end.items()}


@dataclass
class Context:
    arm: Arm
    scale: float = 1.0  # --speed-scale: every speed is multiplied by this
    simulated: bool = False  # a throwaway simulator: inputs from outside are not waited for
    log: Callable[[Op, str], None] = field(default=lambda op, text: None)
    allow_recover: bool = False  # `recover` steps may clear an error (lite6 run --allow-recover)
    # where the motion queued so far ends, when known (None: the queue is empty, or only the
    # arm knows): a step queued behind a blended move starts there, not where the arm is now
    planned: Planned | None = None
    step: tuple[Op, Planned | None] | None = None  # the step being queued and its record (resolved)
    # time as the run sees it: the arm's (real) or the rehearsal's simulated clock, which only
    # moves when `sleep` runs the simulator on
    clock: Callable[[], float] = time.monotonic
    sleep: Callable[[float], None] = time.sleep
    wait: Callable[[], None] = field(default=lambda: None)  # until the controller's queue is done
    note: Callable[[str], None] = field(default=lambda text: None)  # a rehearsal's finding
    # a rehearsal with an input script: whether scripted inputs are still to come (None: no script,
    # so inputs waited for are taken as arrived)
    inputs_pending: Callable[[], bool] | None = None
    reads: Any = None  # what an expression that reads the arm calls (reads.ArmReads)


def resolved(ctx: Context, op: Op) -> Planned | None:
    """The step's record, resolved once: from `ctx.planned`, or the arm when nothing is queued.
    None for a step that is not motion, and on a dry run (there is no arm to resolve against)."""
    if ctx.step is not None and ctx.step[0] is op:
        return ctx.step[1]
    action = vocabulary.get(op.action)
    record = None if action.resolve is None or ctx.arm.dry_run else action.resolve(ctx, op, ctx.planned)
    ctx.step = (op, record)
    return record


def start_pose(ctx: Context, start: Planned | None) -> list[float]:
    """The TCP pose a step starts from: where `start` ends, or the arm's pose."""
    if start is None:
        return ctx.arm.pose()
    end = start.end
    return list(end["pose"]) if "pose" in end else ctx.arm.fk(list(end["joints"]))


def start_joints(ctx: Context, start: Planned | None) -> list[float]:
    """The joints a step starts from: where `start` ends (by IK for a pose), or the arm's."""
    if start is None:
        return ctx.arm.joints()
    if "joints" in start.end:
        return list(start.end["joints"])
    q = ctx.arm.ik(list(start.end["pose"]), reference=ctx.arm.joints())
    if q is None:
        raise ControllerError("the previous target has no IK solution within the joint limits")
    return q


def pose_of(arm: Arm, target: dict[str, Any]) -> list[float]:
    pose = list(target["pose"]) if "pose" in target else arm.fk(target["joints"])
    if "offset" in target:
        pose = [p + o for p, o in zip(pose, target["offset"])]
    return pose


def joints_of(arm: Arm, target: dict[str, Any]) -> list[float]:
    if "joints" in target and "offset" not in target:
        return list(target["joints"])
    q = arm.ik(pose_of(arm, target), reference=arm.joints())
    if q is None:
        raise ControllerError("the target has no IK solution within the joint limits (out of reach)",
                              hint="re-teach the pose, or check the TCP offset")
    return q


def execute(ctx: Context, op: Op) -> None:
    vocabulary.get(op.action).execute(ctx, op)


def wait_input(ctx: Context, io: str, pin: int, level: int, timeout: float | None) -> bool:
    """Poll a digital input until it reads `level` (True) or `timeout` s pass (False; None: for ever).

    A rehearsal without an input script takes the input as arrived; with one, it waits on
    simulated time, and once the script has nothing more to change the level cannot come.
    """
    arm = ctx.arm
    if arm.dry_run or (ctx.simulated and ctx.inputs_pending is None):
        return True
    deadline = ctx.clock() + (timeout if timeout is not None else math.inf)
    while arm.digital_input(io, pin) != level:
        if ctx.clock() > deadline:
            return False
        if ctx.inputs_pending is not None and not ctx.inputs_pending():
            if timeout is None:
                raise WaitTimeout(f"the {io} input {pin} never reads {level}: the input script does not set it, "
                                  "and the step waits for ever", hint="add it to the input script, or give timeout:")
            ctx.sleep(max(0.0, deadline - ctx.clock()) + POLL)
            continue
        ctx.sleep(POLL)
    return True
