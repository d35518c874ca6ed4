"""Targets (named poses, inline lists, {joints:}/{pose:} forms), offsets and motion parameters.

Values are read in the recipe's units, checked with the command line's own
range checks (app/values.py) and converted to wire units (mm, rad).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from ..app import values as A
from ..app.values import DEGREES, Units
from ..errors import BadInput
from .expr import Number
from .fields import Problems, checked, number, numbers, suggest
from .loader import Map, Node, Scalar, Seq, kind_of
from .model import Mark

FORMS = ("joints", "pose")
_ELEMENT = {name: i for i, name in enumerate(A.JOINT_NAMES)} | {name: i for i, name in enumerate(A.POSE_NAMES)}


@dataclass
class Target:
    form: str  # "joints" | "pose"
    values: list[float]  # in the recipe's units
    marks: list[Mark]  # of each value, for pointing at the one out of range
    label: str


def _fmt(values: list[float]) -> str:
    return "[" + ", ".join(f"{v:g}" for v in values) + "]"


def element_mark(message: str, marks: list[Mark], fallback: Mark) -> Mark:
    """The mark of the value a range message names ('J2 = ...', 'Z = ...', 'X, Y = ...')."""
    head = message.split(" ", 1)[0].rstrip(",")
    i = _ELEMENT.get(head)
    return marks[i] if i is not None and i < len(marks) else fallback


def explicit_form(problems: Problems, node: Map, scope: Mapping[str, Number], what: str,
                  label: str) -> Target | None:
    """{joints: [6]} or {pose: [6]}."""
    keys = list(node.entries)
    if len(keys) != 1 or keys[0] not in FORMS:
        bad = next((k for k in keys if k not in FORMS), keys[1] if len(keys) > 1 else None)
        mark = node.entries[bad][0].mark if bad else node.mark
        problems.add(mark, f"{what}: a target is {{joints: [6 angles]}} or {{pose: [x, y, z, roll, pitch, yaw]}}"
                     + (suggest(bad, FORMS) if bad and bad not in FORMS else ""))
        return None
    form = keys[0]
    got = numbers(problems, node.entries[form][1], scope, what if label else f"{what} {form}", (6,))
    return Target(form, *got, label or _fmt(got[0])) if got else None


class PoseTable:
    """A file's named poses, each read and checked once."""

    def __init__(self, problems: Problems, node: Node | None, scope: Mapping[str, Number], units: Units):
        self.targets: dict[str, Target | None] = {}
        if node is None:
            return
        if not isinstance(node, Map):
            problems.add(node.mark, f"poses: expected a mapping of names to targets, got {kind_of(node)}")
            return
        for name, (_, value) in node.entries.items():
            if not isinstance(value, Map):
                problems.add(value.mark, f"pose '{name}': expected {{joints: [...]}} or {{pose: [...]}}, "
                             f"got {kind_of(value)}")
                self.targets[name] = None
                continue
            target = explicit_form(problems, value, scope, f"pose '{name}'", name)
            if target is not None and to_wire(problems, target, None, None, units, value.mark) is None:
                target = None
            self.targets[name] = target


def read_target(problems: Problems, node: Node, scope: Mapping[str, Number], poses: PoseTable,
                what: str, default_form: str) -> Target | None:
    """A pose name, a list of six numbers (in `default_form`), or an explicit form."""
    if isinstance(node, Scalar) and isinstance(node.value, str) and not node.value.strip().startswith("{"):
        name = node.value
        if name not in poses.targets:
            hint = suggest(name, poses.targets) or ("" if poses.targets else " (no poses are defined)")
            problems.add(node.mark, f"unknown pose '{name}'{hint}")
            return None
        return poses.targets[name]  # None when the pose itself is broken (reported there)
    if isinstance(node, Seq):
        got = numbers(problems, node, scope, what, (6,))
        return Target(default_form, *got, _fmt(got[0])) if got else None
    if isinstance(node, Map):
        return explicit_form(problems, node, scope, what, "")
    problems.add(node.mark, f"{what}: expected a pose name, a list of 6 numbers, {{joints: [...]}} "
                 f"or {{pose: [...]}}, got {kind_of(node)}")
    return None


def read_offset(problems: Problems, node: Node | None, scope: Mapping[str, Number]) -> list[float] | None:
    """[dx, dy, dz] or [dx, dy, dz, droll, dpitch, dyaw], padded to six."""
    if node is None:
        return None
    got = numbers(problems, node, scope, "offset", (3, 6))
    if got is None:
        return None
    return (got[0] + [0.0, 0.0, 0.0])[:6]


def to_wire(problems: Problems, target: Target, offset: list[float] | None, offset_mark: Mark | None,
            units: Units, fallback: Mark) -> dict[str, Any] | None:
    """{"pose": wire} or {"joints": rad} (with "offset" in wire units for a joint target)."""
    try:
        if target.form == "pose":
            values = target.values if offset is None else [a + b for a, b in zip(target.values, offset)]
            return {"pose": A.pose_to_wire(units, values)}  # refuses a pose typed in metres
        out: dict[str, Any] = {"joints": A.joints_to_wire(units, target.values)}
        if offset is not None:
            out["offset"] = A.pose_to_wire(units, offset, absolute=False)
        return out
    except BadInput as exc:
        message = str(exc)
        if offset is not None and offset_mark is not None:
            mark = offset_mark
            message += f" (target {target.label} with offset {_fmt(offset)})"
        else:
            mark = element_mark(message, target.marks, fallback)
        problems.add(mark, message)
        return None


@dataclass
class Defaults:
    """A file's motion defaults in wire units."""

    speed: float = A.tcp_speed(None)
    acc: float = A.tcp_acc(None)
    joint_speed: float = A.joint_speed(DEGREES, None)
    joint_acc: float = A.joint_acc(DEGREES, None)
    radius: float = -1.0


def speed_checks(units: Units, joint: bool):
    """(speed, acc) checkers for a joint move (deg/s or rad/s as the recipe says) or a TCP move."""
    if joint:
        return (lambda v, name: A.joint_speed(units, v, name)), (lambda v, name: A.joint_acc(units, v, name))
    return A.tcp_speed, A.tcp_acc


def motion_values(problems: Problems, m: Map | None, scope: Mapping[str, Number], units: Units,
                  defaults: Defaults, joint: bool) -> tuple[float, float, float] | None:
    """speed, acc and radius of a move (wire units; radius -1 = no blending)."""
    speed_of, acc_of = speed_checks(units, joint)
    speed = defaults.joint_speed if joint else defaults.speed
    acc = defaults.joint_acc if joint else defaults.acc
    radius = defaults.radius
    ok = True
    for key in ("speed", "acc", "radius"):
        node = m.get(key) if m is not None else None
        if node is None:
            continue
        v = number(problems, node, scope, key)
        if v is None:
            ok = False
            continue
        fn = {"speed": speed_of, "acc": acc_of, "radius": A.radius}[key]
        wire = checked(problems, node.mark, fn, v, key)
        if wire is None:
            ok = False
        elif key == "speed":
            speed = wire
        elif key == "acc":
            acc = wire
        else:
            radius = wire
    return (float(speed), float(acc), float(radius)) if ok else None
