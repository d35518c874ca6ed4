"""Each step's action on an `Arm`: the frames a step sends, in wire units, speeds scaled.

Targets given as joints are turned into poses (and poses into joints) by
the controller's own FK/IK, so TCP and world offsets are honoured.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from ..client.arm import Arm, WaitTimeout
from ..errors import ControllerError
from .model import Op

POLL = 0.1  # s between input reads while waiting for one


@dataclass
class Context:
    arm: Arm
    scale: float = 1.0  # --speed-scale: every speed is multiplied by this
    simulated: bool = False  # a throwaway simulator: inputs from outside are not waited for
    log: Callable[[Op, str], None] = field(default=lambda op, text: None)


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


def _relative(ctx: Context, a: dict[str, Any], joint: bool) -> None:
    ctx.arm.move_relative(list(a["delta"]), a["speed"] * ctx.scale, a["acc"], a["radius"], joint=joint)


def move_joint(ctx: Context, op: Op) -> None:
    a = op.args
    if a.get("relative"):
        _relative(ctx, a, joint=True)
        return
    ctx.arm.move_joint(joints_of(ctx.arm, a), a["speed"] * ctx.scale, a["acc"], a["radius"])


def move_line(ctx: Context, op: Op) -> None:
    a = op.args
    if a.get("relative"):
        _relative(ctx, a, joint=False)
        return
    pose = a["delta"] if a.get("tool") else pose_of(ctx.arm, a)
    ctx.arm.move_line(list(pose), a["speed"] * ctx.scale, a["acc"], a["radius"], tool=bool(a.get("tool")))


def move_home(ctx: Context, op: Op) -> None:
    ctx.arm.move_home(op.args["speed"] * ctx.scale, op.args["acc"])


def move_circle(ctx: Context, op: Op) -> None:
    """move_circle: through pose1 and pose2, `percent` of the circle; move_arc: from here via `via` to `to`."""
    a, arm = op.args, ctx.arm
    first, second = (a["pose1"], a["pose2"]) if op.action == "move_circle" else (a["via"], a["to"])
    p1, p2 = pose_of(arm, first), pose_of(arm, second)
    percent = a.get("percent")
    if percent is None:
        percent = arm.arc_percent(p1, p2)
    arm.move_circle(p1, p2, a["speed"] * ctx.scale, a["acc"], percent)


def gripper(ctx: Context, op: Op) -> None:
    ctx.arm.gripper(op.args["action"])


def vacuum(ctx: Context, op: Op) -> None:
    a, arm = op.args, ctx.arm
    arm.gripper("on" if a["on"] else "off")
    if a["wait"] and not (arm.dry_run or ctx.simulated):  # the queue is empty: the suction is on now
        if not arm.wait_tool_input(0, int(a["on"]), a["timeout"]):
            raise ControllerError(f"the object sensor (TI0) did not read {'held' if a['on'] else 'released'} "
                                  f"within {a['timeout']:g} s", hint="check the suction cup and the object")


def gpio(ctx: Context, op: Op) -> None:
    a = op.args
    if a["io"] == "tool":
        ctx.arm.set_tool_output(a["pin"], a["value"])
    else:
        ctx.arm.set_controller_output(a["pin"], a["value"])


def wait(ctx: Context, op: Op) -> None:
    ctx.arm.move("sleep_instt", {"seconds": op.args["seconds"]})  # the controller's queued pause


def wait_for(ctx: Context, op: Op) -> None:
    a, arm = op.args, ctx.arm
    if arm.dry_run or ctx.simulated:
        return
    timeout = a["timeout"] if a["timeout"] is not None else math.inf
    deadline = time.monotonic() + timeout
    while arm.digital_input(a["io"], a["pin"]) != a["value"]:
        if time.monotonic() > deadline:
            raise WaitTimeout(f"the input did not read {a['value']} within {timeout:g} s",
                              hint="check the sensor, or raise timeout: in the recipe")
        time.sleep(POLL)


def settings(ctx: Context, op: Op) -> None:
    for _name, register, params, resets in op.args["settings"]:
        ctx.arm.call(register, params)
        if resets:  # the controller leaves state 5 after this setting: ready again
            ctx.arm.call("set_state", {"state": 0})


def log(ctx: Context, op: Op) -> None:
    ctx.log(op, op.args["message"])


EXECUTORS: dict[str, Callable[[Context, Op], None]] = {
    "move_joint": move_joint, "move_line": move_line, "move_home": move_home, "move_arc": move_circle,
    "move_circle": move_circle, "gripper": gripper, "vacuum": vacuum, "gpio": gpio, "wait": wait,
    "wait_for": wait_for, "set": settings, "log": log,
}
# actions that go through the controller's queue: the runner waits for the queue after them
QUEUED = frozenset({"move_joint", "move_line", "move_home", "move_arc", "move_circle", "gripper", "vacuum",
                    "gpio", "wait"})


def execute(ctx: Context, op: Op) -> None:
    EXECUTORS[op.action](ctx, op)
