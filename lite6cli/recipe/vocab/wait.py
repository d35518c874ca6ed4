"""wait (the controller's queued pause) and wait_for (a digital input, polled by the runner)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ...app.values import MAX_PAUSE
from ...client.arm import WaitTimeout
from .. import fields as F
from ..actions import Context, wait_input
from ..loader import Node, Scalar
from ..model import Op
from ..steps import level, pin, seconds
from ..vocabulary import NOT_RECORDABLE, Action, instant, register

if TYPE_CHECKING:
    from ..estimate import Predictor
    from ..validate import Expander, Frame


def read_wait(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    value = seconds(x, frame, node, "wait", None, high=MAX_PAUSE)  # as `lite6 pause-for`
    if value is not None:
        x.emit(frame, Op("wait", {"seconds": value}, key.mark, f"wait {value:g} s"))


def wait(ctx: Context, op: Op) -> None:
    ctx.arm.move("sleep_instt", {"seconds": op.args["seconds"]})  # the controller's queued pause


def estimate_wait(m: Predictor, op: Op, scale: float) -> float:
    return op.args["seconds"]


def write_wait(seconds: float) -> float:
    return seconds


def read_wait_for(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """wait_for: {input: {controller: 2} | {tool: 0}, value: 1, timeout: 5} (no timeout: forever)."""
    p = x.problems
    m = F.mapping(p, node, "wait_for", ("input", "value"), ("timeout",))
    if m is None or "input" not in m.entries or "value" not in m.entries:
        return
    io = F.mapping(p, m.entries["input"][1], "wait_for input", (), ("tool", "controller"))
    known = io is not None and set(io.entries) <= {"tool", "controller"}  # else reported as unknown keys
    where = pin(x, frame, io, "wait_for input", inputs=True) if known else None
    value = level(x, frame, m.get("value"), "value")
    timeout = seconds(x, frame, m.get("timeout"), "timeout", None, positive=True)
    if where is None or value is None or ("timeout" in m.entries and timeout is None):
        return
    name = f"TI{where[1]}" if where[0] == "tool" else f"controller input {where[1]}"
    x.emit(frame, Op("wait_for", {"io": where[0], "pin": where[1], "value": value, "timeout": timeout},
                     key.mark, f"wait for {name} = {value}"))


def wait_for(ctx: Context, op: Op) -> None:
    a = op.args
    if not wait_input(ctx, a["io"], a["pin"], a["value"], a["timeout"]):
        raise WaitTimeout(f"the input did not read {a['value']} within {a['timeout']:g} s",
                          hint="check the sensor, or raise timeout: in the recipe")


register(
    Action("wait", read_wait, wait, estimate_wait, queued=True, motion=False, write=write_wait),
    # the shell has no command that waits for an input: nothing to record
    Action("wait_for", read_wait_for, wait_for, instant, queued=False, motion=False, write=NOT_RECORDABLE),
)
