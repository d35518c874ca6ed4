"""What `lite6 sim input|object|guide|script` ask a simulator for: checked admin requests.

Each builder checks what the user typed (exit 2 on a bad value) and returns the JSON
request sim/admin.py answers; `script_requests` reads a timed schedule file into a list of
them. A schedule is a YAML list, each item one action and when (simulated seconds from
when the script is loaded):

    - {after: 2, input: {controller: 2, value: 1}}
    - {after: 2.5, object: on}
    - {after: 4, analog: {tool: 0, volts: 1.5}}
    - {after: 5, guide: {joints: [10, 0, 20, 0, 20, 0]}}     # or {pose: [X, Y, Z, R, P, Y]}
"""

from __future__ import annotations

import math
from typing import Any

from ..errors import BadInput
from ..protocol import toolio
from . import values as A
from .values import Units

DIGITAL_INPUTS = {"controller": toolio.CONTROLLER_INPUTS, "tool": toolio.TOOL_INPUTS}
ANALOG_INPUTS = {"controller": (2, toolio.CONTROLLER_ANALOG_FULL_SCALE), "tool": (2, toolio.TOOL_ANALOG_FULL_SCALE)}
MAX_AFTER = 7 * 24 * 3600.0  # s of simulated time (as sim/admin.py accepts)
ACTIONS = ("input", "analog", "object", "guide")


def digital(io: str, pin: int, value: int) -> dict[str, Any]:
    count = DIGITAL_INPUTS[io]
    if not 0 <= pin < count:
        raise BadInput(f"{io} input pin {pin} does not exist (0-{count - 1})")
    if value not in (0, 1):
        raise BadInput(f"a digital input is 0 or 1, not {value}")
    return {"input": {"io": io, "pin": pin, "value": value}}


def analog(io: str, pin: int, volts: float) -> dict[str, Any]:
    count, full = ANALOG_INPUTS[io]
    if not 0 <= pin < count:
        raise BadInput(f"{io} analog input {pin} does not exist (0-{count - 1})")
    if not (math.isfinite(volts) and 0 <= volts <= full):
        raise BadInput(f"{io} analog inputs take 0-{full:g} V, not {volts:g}")
    return {"analog": {"io": io, "pin": pin, "volts": float(volts)}}


def obj(present: bool) -> dict[str, Any]:
    return {"object": 1 if present else 0}


def guide_joints(units: Units, joints: list[float]) -> dict[str, Any]:
    return {"guide": A.joints_to_wire(units, joints)}


def guide_pose(units: Units, pose: list[float]) -> dict[str, Any]:
    return {"guide_pose": [float(v) for v in A.pose_to_wire(units, pose)]}


def input_levels(given: list[str] | tuple[str, ...]) -> dict[tuple[str, int], int]:
    """`--input controller.3=1` (repeatable) as {(io, pin): level}: the inputs a rehearsal starts with."""
    from .pins import pin_range

    out = {}
    for text in given:
        where, _, level = text.partition("=")
        kind, _, pin = where.partition(".")
        if kind not in DIGITAL_INPUTS or not pin.isdigit() or level not in ("0", "1") \
                or int(pin) not in pin_range(kind, True):
            raise BadInput(f"--input {text}: expected controller.N=0|1 or tool.N=0|1 (an input pin)")
        out[(kind, int(pin))] = int(level)
    return out


def timed(request: dict[str, Any], after: float | None) -> dict[str, Any]:
    if after is None:
        return request
    if not (math.isfinite(after) and 0 <= after <= MAX_AFTER):
        raise BadInput(f"--after is 0-{MAX_AFTER:g} simulated seconds, not {after:g}")
    return {**request, "after": float(after)}


def script_requests(text: str, source: str, units: Units) -> list[dict[str, Any]]:
    """The admin requests of a schedule file, each with its `after`; BadInput names the item."""
    import yaml

    try:
        items = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" line {mark.line + 1}" if mark is not None else ""
        raise BadInput(f"{source}:{where} not valid YAML ({getattr(exc, 'problem', None) or exc})") from None
    if not isinstance(items, list) or not items:
        raise BadInput(f"{source}: a script is a list of timed actions, e.g. "
                       "- {after: 2, input: {controller: 2, value: 1}}")
    nodes = yaml.compose(text, Loader=yaml.SafeLoader).value  # the same list, with where each item is
    out = []
    for i, (item, node) in enumerate(zip(items, nodes), 1):
        try:
            out.append(_item(item, units))
        except BadInput as exc:
            mark = _key_mark(node, getattr(exc, "key", None)) or node.start_mark
            raise BadInput(f"{source}:{mark.line + 1}:{mark.column + 1}: item {i}: {exc}") from None
    return out


def _key_mark(node: Any, key: str | None) -> Any:
    """Where `key` is written in a mapping node (an unknown key's own place), or None."""
    for k, _v in getattr(node, "value", ()) if key is not None and node.id == "mapping" else ():
        if k.value == key:
            return k.start_mark
    return None


def read_script(path: str, units: Units) -> list[dict[str, Any]]:
    """A schedule file's admin requests (`lite6 sim script`, `recipe check --input-script`)."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except (OSError, UnicodeDecodeError) as exc:
        raise BadInput(f"cannot read {path}: {getattr(exc, 'strerror', None) or exc}") from None
    return script_requests(text, path, units)


def _number(value: Any, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise BadInput(f"{what} must be a number, not {value!r}")
    return float(value)


def _pin(spec: Any, what: str, extra: str) -> tuple[str, int, Any]:
    """{controller: N, <extra>: V} or {tool: N, <extra>: V} -> (io, N, V)."""
    if not isinstance(spec, dict) or set(spec) not in ({"controller", extra}, {"tool", extra}):
        raise BadInput(f"{what} takes {{controller: N, {extra}: ...}} or {{tool: N, {extra}: ...}}")
    io = "controller" if "controller" in spec else "tool"
    pin = spec[io]
    if isinstance(pin, bool) or not isinstance(pin, int):
        raise BadInput(f"{what}: the pin must be an integer, not {pin!r}")
    return io, pin, spec[extra]


def _item(item: Any, units: Units) -> dict[str, Any]:
    if not isinstance(item, dict):
        raise BadInput("each item is a mapping like {after: 2, input: {controller: 2, value: 1}}")
    unknown = set(item) - {"after", *ACTIONS}
    if unknown:
        import difflib

        key = sorted(map(str, unknown))[0]
        close = difflib.get_close_matches(key, ("after", *ACTIONS), n=1, cutoff=0.6)
        error = BadInput(f"unknown key {key!r}" + (f" (did you mean {close[0]!r}?)" if close else
                                                    f" (after, {', '.join(ACTIONS)})"))
        error.key = key  # type: ignore[attr-defined]  # script_requests points at it
        raise error
    kinds = [k for k in ACTIONS if k in item]
    if len(kinds) != 1:
        raise BadInput(f"one action per item: {', '.join(ACTIONS)}")
    if "after" not in item:
        raise BadInput("'after: SECONDS' is needed")
    after = _number(item["after"], "after")
    kind, arg = kinds[0], item[kinds[0]]
    if kind == "input":
        io, pin, value = _pin(arg, "input", "value")
        if isinstance(value, bool):
            value = int(value)  # YAML 1.1 reads on/off as booleans
        if not isinstance(value, int):
            raise BadInput(f"input value must be 0 or 1, not {value!r}")
        request = digital(io, pin, value)
    elif kind == "analog":
        io, pin, volts = _pin(arg, "analog", "volts")
        request = analog(io, pin, _number(volts, "volts"))
    elif kind == "object":
        if arg not in (True, False, 0, 1) or isinstance(arg, float):
            raise BadInput(f"object is on or off, not {arg!r}")
        request = obj(bool(arg))
    else:
        if not isinstance(arg, dict) or len(arg) != 1 or not set(arg) <= {"joints", "pose"}:
            raise BadInput("guide takes {joints: [J1..J6]} or {pose: [X, Y, Z, ROLL, PITCH, YAW]}")
        (which, numbers), = arg.items()
        if not isinstance(numbers, list):
            raise BadInput(f"guide {which} is a list of six numbers")
        numbers = [_number(v, f"guide {which}") for v in numbers]
        request = guide_joints(units, numbers) if which == "joints" else guide_pose(units, numbers)
    return timed(request, after)
