"""gpio: a digital output (tool or controller), through the controller's queue."""

from __future__ import annotations

from typing import TYPE_CHECKING

from .. import fields as F
from ..actions import Context
from ..loader import Node, Scalar
from ..model import Op
from ..steps import level, pin
from ..vocabulary import Action, instant, register

if TYPE_CHECKING:
    from ..validate import Expander, Frame

def read_gpio(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """gpio: {tool: 0, value: 1} or {controller: 3, value: 0} (digital outputs)."""
    m = F.mapping(x.problems, node, "gpio", ("value",), ("tool", "controller"))
    if m is None or "value" not in m.entries:
        return
    where, value = pin(x, frame, m, "gpio"), level(x, frame, m.get("value"), "value")
    if where is not None and value is not None:
        name = f"TO{where[1]}" if where[0] == "tool" else f"controller {where[1]}"
        x.emit(frame, Op("gpio", {"io": where[0], "pin": where[1], "value": value}, key.mark,
                         f"gpio {name} = {value}"))


def gpio(ctx: Context, op: Op) -> None:
    a = op.args
    if a["io"] == "tool":
        ctx.arm.set_tool_output(a["pin"], a["value"])
    else:
        ctx.arm.set_controller_output(a["pin"], a["value"])


def write_gpio(io: str, pin: int, value: int) -> dict[str, int]:
    """io: "tool" or "controller"."""
    return {io: pin, "value": value}



register(
    Action("gpio", read_gpio, gpio, instant, queued=True, motion=False, write=write_gpio),
)
