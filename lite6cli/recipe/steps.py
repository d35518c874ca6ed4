"""What the step readers share: on/off options, seconds, IO pins and levels, `lite6 set` settings.

Each action's own reader lives with the rest of the action in `recipe/vocab/`
(see vocabulary.py). A reader records problems and emits nothing for a step
it cannot read; validation carries on with the next one.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..app.pins import pin_range
from ..app.settings import SETTINGS
from ..errors import BadInput
from . import fields as F
from .loader import Map, Node, Scalar, Seq, flag, kind_of

if TYPE_CHECKING:
    from .validate import Expander, Frame


def flag_option(x: Expander, m: Map | None, name: str) -> bool:
    node = m.get(name) if m is not None else None
    return bool(F.switch(x.problems, node, name)) if node is not None else False


MAX_TIMEOUT = 24 * 3600.0  # a wait for an input, at most a day


def seconds(x: Expander, frame: Frame, node: Node | None, what: str, default: float | None,
            positive: bool = False, high: float = MAX_TIMEOUT) -> float | None:
    """A duration in seconds, finite, at least (or with `positive` above) 0, at most `high`."""
    if node is None:
        return default
    v = F.number(x.problems, node, frame.scope, what)
    if v is None:
        return None
    if v < 0 or (positive and v == 0):
        x.problems.add(node.mark, f"{what} = {v:g} must be {'more than' if positive else 'at least'} 0 seconds")
        return None
    if v > high:
        x.problems.add(node.mark, f"{what} = {v:g} is outside the allowed range 0 .. {high:g} s")
        return None
    return float(v)


def pin(x: Expander, frame: Frame, m: Map, what: str, inputs: bool = False) -> tuple[str, int] | None:
    """{tool: N} or {controller: N}: which IO and the pin number, range-checked (an output's,
    or with `inputs` an input's)."""
    p = x.problems
    kinds = [k for k in ("tool", "controller") if k in m.entries]
    if len(kinds) != 1:
        p.add(m.mark, f"{what} names one of tool: or controller: (a pin number)")
        return None
    kind = kinds[0]
    pins = pin_range(kind, inputs)
    number = F.integer(p, m.entries[kind][1], frame.scope, f"{kind} pin", pins[0], pins[-1])
    return None if number is None else (kind, number)


def level(x: Expander, frame: Frame, node: Node | None, what: str) -> int | None:
    if node is None:
        return None
    word = flag(node)
    if word is not None:
        return int(word)
    return F.integer(x.problems, node, frame.scope, what, 0, 1)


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
        if setting.confirm:  # a recipe cannot ask: `lite6 set` does
            x.problems.add(key.mark, f"'{name}' is not a recipe setting ({setting.confirm}): use `lite6 set`")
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
