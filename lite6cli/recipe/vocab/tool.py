"""gripper and vacuum: the end effector, through the controller's queue."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ...errors import ControllerError
from .. import fields as F
from ..actions import Context, wait_input
from ..loader import Map, Node, Scalar
from ..model import Op
from ..steps import flag_option, seconds
from ..vocabulary import Action, instant, register

if TYPE_CHECKING:
    from ..validate import Expander, Frame

GRIPPER = ("open", "close", "stop")
VACUUM_TIMEOUT = 3.0  # s the object sensor is waited for, unless timeout: says otherwise


def read_gripper(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    action = F.choice(x.problems, node, "gripper", GRIPPER)
    if action is not None:
        x.emit(frame, Op("gripper", {"action": action}, key.mark, f"gripper {action}"))


def gripper(ctx: Context, op: Op) -> None:
    ctx.arm.gripper(op.args["action"])


def write_gripper(action: str) -> str:
    return action


def read_vacuum(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """vacuum: on|off, or {state: on|off, wait: true (object sensor TI0), timeout: s}."""
    p = x.problems
    if isinstance(node, Map):
        m = F.mapping(p, node, "vacuum", ("state",), ("wait", "timeout"))
        if m is None or "state" not in m.entries:
            return
        state = F.switch(p, m.entries["state"][1], "vacuum state")
        wait = flag_option(x, m, "wait")
        timeout = seconds(x, frame, m.get("timeout"), "timeout", VACUUM_TIMEOUT, positive=True)
    else:
        state, wait, timeout = F.switch(p, node, "vacuum"), False, VACUUM_TIMEOUT
    if state is None or timeout is None:
        return
    word = "on" if state else "off"
    x.emit(frame, Op("vacuum", {"on": state, "wait": wait, "timeout": timeout}, key.mark, f"vacuum {word}"))


def vacuum(ctx: Context, op: Op) -> None:
    a, arm = op.args, ctx.arm
    arm.gripper("on" if a["on"] else "off")
    if a["wait"]:  # the queue is empty: the suction is on now
        if not wait_input(ctx, "tool", 0, int(a["on"]), a["timeout"]):
            raise ControllerError(f"the object sensor (TI0) did not read {'held' if a['on'] else 'released'} "
                                  f"within {a['timeout']:g} s", hint="check the suction cup and the object")


def write_vacuum(on: bool, *, wait: bool = False, timeout: float = VACUUM_TIMEOUT) -> Any:
    word = "on" if on else "off"
    return {"state": word, "wait": True, "timeout": timeout} if wait else word


register(
    Action("gripper", read_gripper, gripper, instant, queued=True, motion=False, write=write_gripper,
           switch=True),
    Action("vacuum", read_vacuum, vacuum, instant, queued=True, motion=False, write=write_vacuum,
           switch=True),
)
