"""gpio and analog: digital and analog outputs, now, after a delay, or when the TCP passes a point.

`gpio` sets a tool or controller digital output; `analog` a controller analog output (volts;
the Lite 6's tool has analog inputs only). `delay: S` makes the controller change the output S
seconds later, `at: [x, y, z]` (with `radius:`) when the TCP passes within radius mm of that
point during the moves that follow, as `lite6 gpio ... delayed|at-position` do (the same calls).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ...app import values as A
from ...protocol import toolio, units
from .. import fields as F
from ..actions import Context
from ..loader import Map, Node, Scalar
from ..model import Op
from ..steps import level, pin, seconds
from ..vocabulary import NOT_RECORDABLE, Action, instant, register

if TYPE_CHECKING:
    from ..validate import Expander, Frame

MAX_DELAY = 3600.0  # s, as `lite6 gpio ... delayed` takes
RADIUS = units.Range(0.0, 1000.0, "mm")
DEFAULT_RADIUS = 1.0  # mm, as `lite6 gpio ... at-position`
TRIGGERS = ("delay", "at", "radius")


def _trigger(x: Expander, frame: Frame, m: Map, delay_allowed: bool = True) -> dict[str, Any] | None:
    """{} (now), {"delay": s} or {"at": [x, y, z], "radius": mm}; None after a problem."""
    p = x.problems
    if "delay" in m.entries and "at" in m.entries:
        p.add(m.entries["at"][0].mark, "delay and at are two different triggers: choose one")
        return None
    if "radius" in m.entries and "at" not in m.entries:
        p.add(m.entries["radius"][0].mark, "radius belongs to at: (the point the TCP passes)")
        return None
    if "delay" in m.entries:
        if not delay_allowed:
            p.add(m.entries["delay"][0].mark, "delay: the controller delays digital outputs only")
            return None
        d = seconds(x, frame, m.get("delay"), "delay", None, high=MAX_DELAY)
        return None if d is None else {"delay": d}
    if "at" not in m.entries:
        return {}
    got = F.numbers(p, m.get("at"), frame.scope, "at", (3,))
    if got is None:
        return None
    xyz, marks = got
    for name, value, mark, rng in zip("XYZ", xyz, marks, (units.WORKSPACE_XY, units.WORKSPACE_XY, units.WORKSPACE_Z)):
        if F.checked(p, mark, A.check, rng, name, value) is None:
            return None
    radius = DEFAULT_RADIUS
    if "radius" in m.entries:
        r = F.number(p, m.get("radius"), frame.scope, "radius")
        radius = F.checked(p, m.get("radius").mark, A.check, RADIUS, "radius", r) if r is not None else None
        if radius is None:
            return None
    return {"at": xyz, "radius": float(radius)}


def _when(t: dict[str, Any]) -> str:
    if "delay" in t:
        return f" in {t['delay']:g} s"
    if "at" in t:
        return f" at [{', '.join(f'{v:g}' for v in t['at'])}] (+-{t['radius']:g} mm)"
    return ""


def read_gpio(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """gpio: {tool: 0, value: 1} or {controller: 3, value: 0}, with delay: S or at: [x, y, z], radius: mm."""
    m = F.mapping(x.problems, node, "gpio", ("value",), ("tool", "controller", *TRIGGERS))
    if m is None or "value" not in m.entries:
        return
    where, value = pin(x, frame, m, "gpio"), level(x, frame, m.get("value"), "value")
    trigger = _trigger(x, frame, m)
    if where is not None and value is not None and trigger is not None:
        name = f"TO{where[1]}" if where[0] == "tool" else f"controller {where[1]}"
        x.emit(frame, Op("gpio", {"io": where[0], "pin": where[1], "value": value, **trigger}, key.mark,
                         f"gpio {name} = {value}{_when(trigger)}"))


def gpio(ctx: Context, op: Op) -> None:
    a, arm = op.args, ctx.arm
    if "delay" in a:
        arm.set_output_delayed(a["io"], a["pin"], a["value"], a["delay"])
    elif "at" in a:
        arm.set_output_at(a["io"], a["pin"], a["value"], tuple(a["at"]), a["radius"])
    elif a["io"] == "tool":
        arm.set_tool_output(a["pin"], a["value"])
    else:
        arm.set_controller_output(a["pin"], a["value"])


def write_gpio(io: str, pin: int, value: int) -> dict[str, int]:
    """io: "tool" or "controller"."""
    return {io: pin, "value": value}


def read_analog(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """analog: {controller: 0, volts: 5}, optionally at: [x, y, z], radius: mm."""
    p = x.problems
    m = F.mapping(p, node, "analog", ("volts",), ("controller", "tool", *TRIGGERS))
    if m is None or "volts" not in m.entries:
        return
    if "tool" in m.entries:
        p.add(m.entries["tool"][0].mark, "analog: the Lite 6's tool has analog inputs only "
              "(read them with tool_analog(N)); the controller has AO0 and AO1")
        return
    if "controller" not in m.entries:
        p.add(m.mark, "analog names the output: controller: 0 or 1 (AO0, AO1)")
        return
    channel = F.integer(p, m.get("controller"), frame.scope, "controller analog output", 0,
                        toolio.CONTROLLER_ANALOG_OUTPUTS - 1)
    v = F.number(p, m.get("volts"), frame.scope, "volts")
    volts = F.checked(p, m.get("volts").mark, A.check, units.ANALOG_OUT_V, "volts", v) if v is not None else None
    trigger = _trigger(x, frame, m, delay_allowed=False)
    if channel is None or volts is None or trigger is None:
        return
    x.emit(frame, Op("analog", {"channel": channel, "volts": float(volts), **trigger}, key.mark,
                     f"analog AO{channel} = {volts:g} V{_when(trigger)}"))


def analog(ctx: Context, op: Op) -> None:
    a = op.args
    if "at" in a:
        ctx.arm.set_analog_output_at(a["channel"], a["volts"], tuple(a["at"]), a["radius"])
    else:
        ctx.arm.set_analog_output(a["channel"], a["volts"])


register(
    Action("gpio", read_gpio, gpio, instant, queued=True, motion=False, write=write_gpio, switch=True),
    # the shell records digital outputs only
    Action("analog", read_analog, analog, instant, queued=False, motion=False, write=NOT_RECORDABLE),
)
