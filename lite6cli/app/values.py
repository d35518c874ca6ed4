"""Value checks against the arm's ranges (docs/PROTOCOL.md §10), before anything is sent.

Every failure is a BadInput (exit 2) naming the argument, its value and the
allowed range; conversions to wire units (radians) happen here too.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from ..errors import BadInput
from ..protocol import units as arm_units
from ..protocol.units import OutOfRange, Range
from ..records import Record

JOINT_NAMES = ("J1", "J2", "J3", "J4", "J5", "J6")
POSE_NAMES = ("X", "Y", "Z", "ROLL", "PITCH", "YAW")


class Units(Record):
    """The angle unit values are typed in (degrees unless --radians): all a check needs to know."""

    __slots__ = ("radians",)

    def __init__(self, radians: bool = False):
        self.radians = radians


DEGREES = Units(radians=False)
RADIANS = Units(radians=True)


def units_for(radians: bool) -> Units:
    return RADIANS if radians else DEGREES


# the sane ranges of the numbers that are not the arm's (docs/DESIGN.md §3, "Numbers")
MIN_TIMEOUT, MAX_TIMEOUT = 0.05, 3600.0  # --timeout, LITE6_TIMEOUT, the config file's timeout
MAX_SIM_SPEED = 10000.0  # --speed of `sim serve`, LITE6_SIM_SPEED, the config file's sim_speed
MAX_PAUSE = arm_units.MAX_PAUSE  # pause-for, a recipe's wait, delayed outputs, G-code's G4


def setting_number(name: str, raw: object, low: float, high: float, unit: str = "",
                   low_open: bool = False) -> float:
    """A number from the environment or the config file (text or a number), finite and within
    [low, high] (above low when `low_open`), or BadInput (exit 2) naming where it came from."""
    if isinstance(raw, bool):
        raise BadInput(f"{name} = {raw!r} is not a number")
    try:
        value = float(raw)  # type: ignore[arg-type]
    except (TypeError, ValueError, OverflowError):
        raise BadInput(f"{name} = {raw!r} is not a number") from None
    if not math.isfinite(value) or not low <= value <= high or (low_open and value == low):
        shown = f"{'more than ' if low_open else ''}{low:g} .. {high:g}{' ' + unit if unit else ''}"
        raise BadInput(f"{name} = {raw!r} is outside the allowed range {shown}")
    return value


def _finite(name: str, value: float) -> float:
    if not math.isfinite(value):
        raise BadInput(f"{name} = {value} is not a finite number")
    return value


def check(rng: Range, name: str, value: float) -> float:
    try:
        return rng.check(name, value)
    except OutOfRange as exc:
        raise BadInput(str(exc)) from None


def angle_unit(units: Units) -> str:
    return "rad" if units.radians else "deg"


def joints_to_wire(units: Units, values: Sequence[float], relative: bool = False) -> list[float]:
    """Six joint angles as typed (deg unless --radians) -> radians, limit-checked unless relative."""
    if len(values) != 6:
        raise BadInput(f"six joint angles are needed, got {len(values)}")
    deg = [_finite(n, v) if not units.radians else math.degrees(_finite(n, v)) for n, v in zip(JOINT_NAMES, values)]
    if not relative:
        try:
            arm_units.check_joints_deg(deg, JOINT_NAMES)
        except OutOfRange as exc:
            rng = exc.range if not units.radians else exc.range.scaled(arm_units.DEG, "rad")
            shown = exc.value if not units.radians else math.radians(exc.value)
            raise BadInput(f"{exc.name} = {shown:g} is outside the allowed range {rng.describe()}") from None
    return [math.radians(d) for d in deg]


def pose_to_wire(units: Units, values: Sequence[float], *, absolute: bool = True,
                 axis_angle: bool = False, near_origin_ok: bool = False) -> list[float]:
    """x, y, z (mm) and three angles as typed -> wire pose; absolute poses checked against the
    workspace and, unless `near_origin_ok` (the user said so), refused (TooSmall) when they look
    typed in metres (check_not_metres): one check for every front end."""
    if len(values) != 6:
        raise BadInput(f"a pose is six numbers (X Y Z ROLL PITCH YAW), got {len(values)}")
    for n, v in zip(POSE_NAMES, values):
        _finite(n, v)
    if absolute:
        check(arm_units.WORKSPACE_XY, "X", values[0])
        check(arm_units.WORKSPACE_XY, "Y", values[1])
        check(arm_units.WORKSPACE_Z, "Z", values[2])
        reach = math.hypot(values[0], values[1])
        if reach > arm_units.REACH_MM:
            raise BadInput(f"X, Y = {values[0]:g}, {values[1]:g} is {reach:.1f} mm from the base axis; "
                           f"the Lite 6 reaches {arm_units.REACH_MM:g} mm")
        if not near_origin_ok:
            check_not_metres(values)
        if not axis_angle:
            rng = arm_units.ORIENTATION_DEG if not units.radians else arm_units.ORIENTATION_DEG.scaled(arm_units.DEG, "rad")
            for n, v in zip(POSE_NAMES[3:], values[3:]):
                check(rng, n, v)
    return list(arm_units.pose_to_wire(values, radians=units.radians))


TINY_MM = 1.0  # a target this close to the base's origin on every axis was most likely typed in metres


class TooSmall(BadInput):
    """A target whose X, Y and Z are all within TINY_MM of the origin: a front end with a person
    at a terminal may ask and go on; anything else refuses it."""


def check_not_metres(values: Sequence[float], what: str = "the target") -> None:
    """Refuse (TooSmall) an absolute position (mm) that looks typed in metres: `move line 0.25 0 0.2`
    would put the tool a fraction of a millimetre from the centre of the base. The one check
    every front end makes on an absolute target (the CLI and shell ask; a recipe refuses)."""
    if all(abs(v) < TINY_MM for v in values[:3]):
        xyz = ", ".join(f"{v:g}" for v in values[:3])
        raise TooSmall(f"{what} X, Y, Z = {xyz} mm is within {TINY_MM:g} mm of the base's origin on every "
                       "axis: lengths are millimetres (250, not 0.25)",
                       hint="write the position in mm; add --yes if you do mean this point")


def positive(rng: Range, name: str, value: float) -> float:
    """Within `rng` and above zero (a zero speed would never arrive)."""
    check(rng, name, _finite(name, value))
    if value <= 0:
        raise BadInput(f"{name} = {value:g} must be above 0 (allowed range {rng.describe()})")
    return value


def tcp_speed(value: float | None, name: str = "--speed") -> float:
    return positive(arm_units.TCP_SPEED, name, arm_units.DEFAULT_TCP_SPEED if value is None else value)


def tcp_acc(value: float | None, name: str = "--acc") -> float:
    return positive(arm_units.TCP_ACC, name, arm_units.DEFAULT_TCP_ACC if value is None else value)


def _joint_rate(units: Units, value: float | None, name: str, rng_deg: Range, default_deg: float,
                rad_unit: str) -> float:
    """A joint speed or acceleration as typed (degrees unless --radians) -> radians."""
    if value is None:
        return math.radians(default_deg)
    positive(rng_deg if not units.radians else rng_deg.scaled(arm_units.DEG, rad_unit), name, value)
    return value if units.radians else math.radians(value)


def joint_speed(units: Units, value: float | None, name: str = "--speed") -> float:
    """Joint speed as typed (deg/s unless --radians) -> rad/s."""
    return _joint_rate(units, value, name, arm_units.JOINT_SPEED_DEG, arm_units.DEFAULT_JOINT_SPEED_DEG, "rad/s")


def joint_acc(units: Units, value: float | None, name: str = "--acc") -> float:
    """Joint acceleration as typed (deg/s^2 unless --radians) -> rad/s^2."""
    return _joint_rate(units, value, name, arm_units.JOINT_ACC_DEG, arm_units.DEFAULT_JOINT_ACC_DEG, "rad/s^2")


def radius(value: float | None, name: str = "--radius") -> float:
    """A blend radius in mm, or -1 (no blending) when not given."""
    if value is None:
        return -1.0
    return check(Range(0.0, 1000.0, "mm"), name, _finite(name, value))


def angle_to_wire(units: Units, value: float) -> float:
    return value if units.radians else math.radians(value)


def angle_from_wire(units: Units, value: float) -> float:
    return value if units.radians else math.degrees(value)


def joints_from_wire(units: Units, joints: Sequence[float]) -> list[float]:
    return [angle_from_wire(units, j) for j in joints]


def pose_from_wire(units: Units, pose: Sequence[float]) -> list[float]:
    return list(arm_units.pose_from_wire(pose, radians=units.radians))


def blank_non_finite(data: dict) -> list[str]:
    """Replace every NaN or infinity in `data` (numbers, or lists of them) by None, in place: a
    report value no arm has is shown as missing, never as a number (docs/DESIGN.md §3). The
    names of the fields that held one."""
    bad = []
    for key, value in data.items():
        if type(value) is float and value - value != 0.0:
            data[key] = None
            bad.append(key)
        elif type(value) is list and any(type(v) is float and v - v != 0.0 for v in value):
            data[key] = [None if type(v) is float and v - v != 0.0 else v for v in value]
            bad.append(key)
    return bad
