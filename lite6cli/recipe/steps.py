"""The step vocabulary: one reader per action, each turning a marked node into an `Op`.

`repeat:` and `call:` shape the expansion and live in validate.py; every
other action is here. A reader records problems and emits nothing for a
step it cannot read; validation carries on with the next one.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ..app import values as A
from ..app.pins import pin_range
from ..app.settings import SETTINGS
from ..errors import BadInput
from ..protocol import units
from . import fields as F
from .loader import Map, Node, Scalar, Seq, flag, kind_of
from .model import Op
from .targets import FORMS, motion_values, read_offset, read_target, to_wire

if TYPE_CHECKING:
    from .validate import Expander, Frame

Reader = Callable[["Expander", "Frame", Node, Scalar], None]
PERCENT = units.Range(0.1, 1000.0, "%")
GRIPPER = ("open", "close", "stop")
MOVE_OPTIONS = {"move_joint": ("offset", "speed", "acc", "radius", "relative"),
                "move_line": ("offset", "speed", "acc", "radius", "relative", "tool")}


def _options_form(node: Node) -> bool:
    """`{to: ..., speed: ...}` rather than an inline `{joints: [...]}` / `{pose: [...]}` target."""
    return isinstance(node, Map) and not (node.entries and set(node.entries) <= set(FORMS))


def _flag_option(x: Expander, m: Map | None, name: str) -> bool:
    node = m.get(name) if m is not None else None
    return bool(F.switch(x.problems, node, name)) if node is not None else False


def move(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """move_joint / move_line: a target, or {to:, offset:, speed:, acc:, radius:, relative:, tool:}."""
    action, p = key.text, x.problems
    joint = action == "move_joint"
    m = F.mapping(p, node, action, ("to",), MOVE_OPTIONS[action]) if _options_form(node) else None
    to = m.get("to") if m is not None else (None if _options_form(node) else node)
    relative, tool = _flag_option(x, m, "relative"), _flag_option(x, m, "tool")
    if relative and tool and m is not None:
        p.add(m.entries["tool"][0].mark, "relative and tool are two different frames: choose one")
        return
    motion = motion_values(p, m, frame.scope, frame.units, frame.defaults, joint)
    if to is None or motion is None:
        return
    args: dict[str, Any]
    if relative or tool:
        if m is not None and "offset" in m.entries:
            p.add(m.entries["offset"][0].mark, "offset applies to a target, not to a relative or tool move")
            return
        got = F.numbers(p, to, frame.scope, f"{action} to", (6,))
        if got is None:
            return
        convert = ((lambda v: A.joints_to_wire(frame.units, v, relative=True)) if joint
                   else (lambda v: A.pose_to_wire(frame.units, v, absolute=False)))
        delta = F.checked(p, to.mark, convert, got[0])
        if delta is None:
            return
        args = {"delta": delta, "relative": relative, "tool": tool}
        label = f"{'by' if relative else 'tool'} [{', '.join(f'{v:g}' for v in got[0])}]"
    else:
        target = read_target(p, to, frame.scope, frame.poses, f"{action} to", "joints" if joint else "pose")
        offset_node = m.get("offset") if m is not None else None
        offset = read_offset(p, offset_node, frame.scope)
        if target is None or (offset_node is not None and offset is None):
            return
        wire = to_wire(p, target, offset, offset_node.mark if offset_node else None, frame.units, to.mark)
        if wire is None:
            return
        args = dict(wire)
        shown = offset[:3] if offset and not any(offset[3:]) else offset
        label = target.label + (f" + [{', '.join(f'{v:g}' for v in shown)}]" if shown else "")
    speed, acc, radius = motion
    args.update(speed=speed, acc=acc, radius=radius)
    x.emit(frame, Op(action, args, key.mark, f"{action} {label}", blend=radius >= 0))


def move_home(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    m = None
    if not (isinstance(node, Scalar) and node.value is None):
        m = F.mapping(x.problems, node, "move_home", (), ("speed", "acc"))
        if m is None:
            return
    motion = motion_values(x.problems, m, frame.scope, frame.units, frame.defaults, joint=True)
    if motion is not None:
        x.emit(frame, Op("move_home", {"speed": motion[0], "acc": motion[1]}, key.mark, "move_home"))


def arc(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """move_arc {via:, to:} (from here through via to to) or move_circle {pose1:, pose2:, percent:}."""
    action, p = key.text, x.problems
    names = ("via", "to") if action == "move_arc" else ("pose1", "pose2")
    optional = ("speed", "acc") + (("percent",) if action == "move_circle" else ())
    m = F.mapping(p, node, action, names, optional)
    if m is None or any(n not in m.entries for n in names):
        return
    points = []
    for name in names:
        sub = m.get(name)
        target = read_target(p, sub, frame.scope, frame.poses, f"{action} {name}", "pose")
        wire = to_wire(p, target, None, None, frame.units, sub.mark) if target is not None else None
        points.append((wire, target.label if target else ""))
    args: dict[str, Any] = {}
    if "percent" in m.entries:
        pct = F.number(p, m.entries["percent"][1], frame.scope, "percent")
        pct = F.checked(p, m.entries["percent"][1].mark, A.check, PERCENT, "percent", pct) if pct is not None else None
        if pct is None:
            return
        args["percent"] = pct
    elif action == "move_circle":
        args["percent"] = 100.0
    motion = motion_values(p, m, frame.scope, frame.units, frame.defaults, joint=False)
    if motion is None or any(w is None for w, _ in points):
        return
    args.update({names[0]: points[0][0], names[1]: points[1][0], "speed": motion[0], "acc": motion[1]})
    label = f"{action} {names[0]} {points[0][1]} {names[1]} {points[1][1]}"
    x.emit(frame, Op(action, args, key.mark, label))


def gripper(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    action = F.choice(x.problems, node, "gripper", GRIPPER)
    if action is not None:
        x.emit(frame, Op("gripper", {"action": action}, key.mark, f"gripper {action}"))


def vacuum(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """vacuum: on|off, or {state: on|off, wait: true (object sensor TI0), timeout: s}."""
    p = x.problems
    if isinstance(node, Map):
        m = F.mapping(p, node, "vacuum", ("state",), ("wait", "timeout"))
        if m is None or "state" not in m.entries:
            return
        state = F.switch(p, m.entries["state"][1], "vacuum state")
        wait = _flag_option(x, m, "wait")
        timeout = _seconds(x, frame, m.get("timeout"), "timeout", 3.0, positive=True)
    else:
        state, wait, timeout = F.switch(p, node, "vacuum"), False, 3.0
    if state is None or timeout is None:
        return
    word = "on" if state else "off"
    x.emit(frame, Op("vacuum", {"on": state, "wait": wait, "timeout": timeout}, key.mark, f"vacuum {word}"))


def _seconds(x: Expander, frame: Frame, node: Node | None, what: str, default: float | None,
             positive: bool = False) -> float | None:
    if node is None:
        return default
    v = F.number(x.problems, node, frame.scope, what)
    if v is None:
        return None
    if v < 0 or (positive and v == 0):
        x.problems.add(node.mark, f"{what} = {v:g} must be {'more than' if positive else 'at least'} 0 seconds")
        return None
    return float(v)


def _pin(x: Expander, frame: Frame, m: Map, what: str, inputs: bool = False) -> tuple[str, int] | None:
    """{tool: N} or {controller: N}: which IO and the pin number, range-checked (an output's,
    or with `inputs` an input's)."""
    p = x.problems
    kinds = [k for k in ("tool", "controller") if k in m.entries]
    if len(kinds) != 1:
        p.add(m.mark, f"{what} names one of tool: or controller: (a pin number)")
        return None
    kind = kinds[0]
    pins = pin_range(kind, inputs)
    pin = F.integer(p, m.entries[kind][1], frame.scope, f"{kind} pin", pins[0], pins[-1])
    return None if pin is None else (kind, pin)


def _level(x: Expander, frame: Frame, node: Node | None, what: str) -> int | None:
    if node is None:
        return None
    word = flag(node)
    if word is not None:
        return int(word)
    return F.integer(x.problems, node, frame.scope, what, 0, 1)


def gpio(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """gpio: {tool: 0, value: 1} or {controller: 3, value: 0} (digital outputs)."""
    m = F.mapping(x.problems, node, "gpio", ("value",), ("tool", "controller"))
    if m is None or "value" not in m.entries:
        return
    pin, level = _pin(x, frame, m, "gpio"), _level(x, frame, m.get("value"), "value")
    if pin is not None and level is not None:
        name = f"TO{pin[1]}" if pin[0] == "tool" else f"controller {pin[1]}"
        x.emit(frame, Op("gpio", {"io": pin[0], "pin": pin[1], "value": level}, key.mark,
                         f"gpio {name} = {level}"))


def wait(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    seconds = _seconds(x, frame, node, "wait", None)
    if seconds is not None:
        x.emit(frame, Op("wait", {"seconds": seconds}, key.mark, f"wait {seconds:g} s"))


def wait_for(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """wait_for: {input: {controller: 2} | {tool: 0}, value: 1, timeout: 5} (no timeout: forever)."""
    p = x.problems
    m = F.mapping(p, node, "wait_for", ("input", "value"), ("timeout",))
    if m is None or "input" not in m.entries or "value" not in m.entries:
        return
    io = F.mapping(p, m.entries["input"][1], "wait_for input", (), ("tool", "controller"))
    known = io is not None and set(io.entries) <= {"tool", "controller"}  # else reported as unknown keys
    pin = _pin(x, frame, io, "wait_for input", inputs=True) if known else None
    level = _level(x, frame, m.get("value"), "value")
    timeout = _seconds(x, frame, m.get("timeout"), "timeout", None, positive=True)
    if pin is None or level is None or ("timeout" in m.entries and timeout is None):
        return
    name = f"TI{pin[1]}" if pin[0] == "tool" else f"controller input {pin[1]}"
    x.emit(frame, Op("wait_for", {"io": pin[0], "pin": pin[1], "value": level, "timeout": timeout},
                     key.mark, f"wait for {name} = {level}"))


def _setting_values(x: Expander, frame: Frame, name: str, node: Node) -> list | None:
    """A setting's values as the settings table takes them (numbers, on/off, model names)."""
    if isinstance(node, Map):  # tcp_load: {mass: kg, center: [x, y, z]}
        m = F.mapping(x.problems, node, name, ("mass",), ("center",))
        if m is None or "mass" not in m.entries:
            return None
        mass = F.number(x.problems, m.entries["mass"][1], frame.scope, "mass")
        center = F.numbers(x.problems, m.get("center"), frame.scope, "center", (3,)) if "center" in m.entries \
            else ([0.0, 0.0, 0.0], [])
        return None if mass is None or center is None else [float(mass), *map(float, center[0])]
    items = node.items if isinstance(node, Seq) else [node]
    values: list = []
    for item in items:
        if isinstance(item, Scalar) and isinstance(item.value, (str, bool)) \
                and not str(item.value).strip().startswith("{"):
            values.append(item.value)
        else:
            v = F.number(x.problems, item, frame.scope, name)
            if v is None:
                return None
            values.append(v)
    return values


def settings(x: Expander, frame: Frame, node: Node, what: str) -> list[tuple] | None:
    """A mapping of settings (setup:, set:) -> [(name, register, params, resets)], via app/settings.py."""
    known = [k.replace("-", "_") for k in SETTINGS]
    if not isinstance(node, Map):
        x.problems.add(node.mark, f"{what}: expected a mapping of settings, got {kind_of(node)}")
        return None
    out = []
    for name, (key, value) in node.entries.items():
        setting = SETTINGS.get(name.replace("_", "-"))
        if setting is None:
            x.problems.add(key.mark, f"unknown setting '{name}'{F.suggest(name, known)}")
            continue
        values = _setting_values(x, frame, name, value)
        if values is None:
            continue
        try:
            register, params = setting.build(frame.units, values)
        except BadInput as exc:
            message = str(exc)
            if " " not in setting.metavar:  # "N = 9 is outside ..." -> "collision_sensitivity = 9 ..."
                message = message.replace(f"{setting.metavar} =", f"{name} =", 1)
            x.problems.add(value.mark, message)
            continue
        out.append((name, register, params, setting.resets))
    return out if len(out) == len(node.entries) else None


def set_step(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    built = settings(x, frame, node, "set")
    if built:
        x.emit(frame, Op("set", {"settings": built}, key.mark, "set " + ", ".join(s[0] for s in built)))


def log(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """log: "text with {expressions}" (a line in the progress output and a JSON event)."""
    if not isinstance(node, Scalar) or node.value is None:
        x.problems.add(node.mark, f"log: expected text, got {kind_of(node)}")
        return
    message = F.interpolate(x.problems, node, frame.scope)
    if message is not None:
        x.emit(frame, Op("log", {"message": message}, key.mark, f"log {message}"))


ACTIONS: dict[str, Reader] = {
    "move_joint": move, "move_line": move, "move_home": move_home, "move_arc": arc, "move_circle": arc,
    "gripper": gripper, "vacuum": vacuum, "gpio": gpio, "wait": wait, "wait_for": wait_for,
    "set": set_step, "log": log,
}
