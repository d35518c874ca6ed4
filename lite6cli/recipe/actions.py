"""What every step's executor shares: the run's `Context`, targets as poses or joints.

Each action's executor lives with the rest of the action in `recipe/vocab/`
(see vocabulary.py); `execute` runs a step through it. Targets given as
joints are turned into poses (and poses into joints) by the controller's own
FK/IK, so TCP and world offsets are honoured.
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

@dataclass
class Context:
    arm: Arm
    scale: float = 1.0  # --speed-scale: every speed is multiplied by this
    simulated: bool = False  # a throwaway simulator: inputs from outside are not waited for
    log: Callable[[Op, str], None] = field(default=lambda op, text: None)
    allow_recover: bool = False  # `recover` steps may clear an error (lite6 run --allow-recover)
    # where the motion queued so far ends ("pose", mm/rad) or ("joints", rad), when known: a
    # relative move or an arc queued behind a blended move starts there, not where the arm is now
    planned: tuple[str, list[float]] | None = None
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


def queue_empty(arm: Arm) -> bool:
    return arm.request("get_cmdnum").params["cmdnum"] == 0


def start_pose(ctx: Context) -> list[float]:
    """The TCP pose the next queued move starts from (motion_checks resolves offsets against it)."""
    arm, planned = ctx.arm, ctx.planned
    if planned is None or queue_empty(arm):
        return arm.pose()
    return list(planned[1]) if planned[0] == "pose" else arm.fk(planned[1])


def start_joints(ctx: Context) -> list[float]:
    arm, planned = ctx.arm, ctx.planned
    if planned is not None and planned[0] == "joints" and not queue_empty(arm):
        return list(planned[1])
    if planned is not None and planned[0] == "pose" and not queue_empty(arm):
        q = arm.ik(planned[1], reference=arm.joints())
        if q is not None:
            return q
    return arm.joints()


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
