"""gripper and vacuum: the end effector, through the controller's queue."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ...errors import ControllerError
from ...protocol.toolio import VACUUM_SENSOR, VACUUM_VERSIONS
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
    """vacuum: on|off, or {state: on|off, wait: true (the object sensor), timeout: s, hardware_version: 1|2}
    (1: TO0/TO1 and TI0; 2: the contact pins TO3/TO4 and TI3, as the SDK's hardware_version)."""
    p = x.problems
    version: int | None = 1
    if isinstance(node, Map):
        m = F.mapping(p, node, "vacuum", ("state",), ("wait", "timeout", "hardware_version"))
        if m is None or "state" not in m.entries:
            return
        state = F.switch(p, m.entries["state"][1], "vacuum state")
        wait = flag_option(x, m, "wait")
        timeout = seconds(x, frame, m.get("timeout"), "timeout", VACUUM_TIMEOUT, positive=True)
        hw = m.get("hardware_version")
        if hw is not None:
            version = F.integer(p, hw, frame.scope, "hardware_version", min(VACUUM_VERSIONS), max(VACUUM_VERSIONS))
    else:
        state, wait, timeout = F.switch(p, node, "vacuum"), False, VACUUM_TIMEOUT
    if state is None or timeout is None or version is None:
        return
    word = "on" if state else "off"
    x.emit(frame, Op("vacuum", {"on": state, "wait": wait, "timeout": timeout, "hardware_version": version},
                     key.mark, f"vacuum {word}" + (f" (hardware version {version})" if version != 1 else "")))


def vacuum(ctx: Context, op: Op) -> None:
    a, arm = op.args, ctx.arm
    version = a.get("hardware_version", 1)
    arm.vacuum(bool(a["on"]), hardware_version=version)
    if a["wait"]:  # the queue is empty: the suction is on now
        sensor = VACUUM_SENSOR[version]
        if not wait_input(ctx, "tool", sensor, int(a["on"]), a["timeout"]):
            raise ControllerError(f"the object sensor (TI{sensor}) did not read {'held' if a['on'] else 'released'} "
                                  f"within {a['timeout']:g} s", hint="check the suction cup and the object")


def write_vacuum(on: bool, *, wait: bool = False, timeout: float = VACUUM_TIMEOUT, hardware_version: int = 1) -> Any:
    word = "on" if on else "off"
    if hardware_version != 1:
        return {"state": word, **({"wait": True, "timeout": timeout} if wait else {}),
                "hardware_version": hardware_version}
    return {"state": word, "wait": True, "timeout": timeout} if wait else word


register(
    Action("gripper", read_gripper, gripper, instant, queued=True, motion=False, write=write_gripper,
           switch=True),
    Action("vacuum", read_vacuum, vacuum, instant, queued=True, motion=False, write=write_vacuum,
           switch=True),
)
