"""Argument checks against the arm's ranges (docs/PROTOCOL.md §10), before anything is sent.

Every failure is a BadInput (exit 2) naming the argument, its value and the
allowed range; conversions to wire units (radians) happen here too.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from ..errors import BadInput
from ..protocol import units
from ..protocol.units import OutOfRange, Range
from .env import Environment

JOINT_NAMES = ("J1", "J2", "J3", "J4", "J5", "J6")
POSE_NAMES = ("X", "Y", "Z", "ROLL", "PITCH", "YAW")


def _finite(name: str, value: float) -> float:
    if not math.isfinite(value):
        raise BadInput(f"{name} = {value} is not a finite number")
    return value


def check(rng: Range, name: str, value: float) -> float:
    try:
        return rng.check(name, value)
    except OutOfRange as exc:
        raise BadInput(str(exc)) from None


def angle_unit(env: Environment) -> str:
    return "rad" if env.radians else "deg"


def joints_to_wire(env: Environment, values: Sequence[float], relative: bool = False) -> list[float]:
    """Six joint angles as typed (deg unless --radians) -> radians, limit-checked unless relative."""
    if len(values) != 6:
        raise BadInput(f"six joint angles are needed, got {len(values)}")
    deg = [_finite(n, v) if not env.radians else math.degrees(_finite(n, v)) for n, v in zip(JOINT_NAMES, values)]
    if not relative:
        try:
            units.check_joints_deg(deg, JOINT_NAMES)
        except OutOfRange as exc:
            rng = exc.range if not env.radians else exc.range.scaled(units.DEG, "rad")
            shown = exc.value if not env.radians else math.radians(exc.value)
            raise BadInput(f"{exc.name} = {shown:g} is outside the allowed range {rng.describe()}") from None
    return [math.radians(d) for d in deg]


def pose_to_wire(env: Environment, values: Sequence[float], *, absolute: bool = True,
                 axis_angle: bool = False) -> list[float]:
    """x, y, z (mm) and three angles as typed -> wire pose; absolute poses checked against the workspace."""
    if len(values) != 6:
        raise BadInput(f"a pose is six numbers (X Y Z ROLL PITCH YAW), got {len(values)}")
    for n, v in zip(POSE_NAMES, values):
        _finite(n, v)
    if absolute:
        check(units.WORKSPACE_XY, "X", values[0])
        check(units.WORKSPACE_XY, "Y", values[1])
        check(units.WORKSPACE_Z, "Z", values[2])
        reach = math.hypot(values[0], values[1])
        if reach > units.REACH_MM:
            raise BadInput(f"X, Y = {values[0]:g}, {values[1]:g} is {reach:.1f} mm from the base axis; "
                           f"the Lite 6 reaches {units.REACH_MM:g} mm")
        if not axis_angle:
            rng = units.ORIENTATION_DEG if not env.radians else units.ORIENTATION_DEG.scaled(units.DEG, "rad")
            for n, v in zip(POSE_NAMES[3:], values[3:]):
                check(rng, n, v)
    return list(units.pose_to_wire(values, radians=env.radians))


def positive(rng: Range, name: str, value: float) -> float:
    """Within `rng` and above zero (a zero speed would never arrive)."""
    check(rng, name, _finite(name, value))
    if value <= 0:
        raise BadInput(f"{name} = {value:g} must be above 0 (allowed range {rng.describe()})")
    return value


def tcp_speed(value: float | None, name: str = "--speed") -> float:
    return positive(units.TCP_SPEED, name, units.DEFAULT_TCP_SPEED if value is None else value)


def tcp_acc(value: float | None, name: str = "--acc") -> float:
    return positive(units.TCP_ACC, name, units.DEFAULT_TCP_ACC if value is None else value)


def _joint_rate(env: Environment, value: float | None, name: str, rng_deg: Range, default_deg: float,
                rad_unit: str) -> float:
    """A joint speed or acceleration as typed (degrees unless --radians) -> radians."""
    if value is None:
        return math.radians(default_deg)
    positive(rng_deg if not env.radians else rng_deg.scaled(units.DEG, rad_unit), name, value)
    return value if env.radians else math.radians(value)


def joint_speed(env: Environment, value: float | None, name: str = "--speed") -> float:
    """Joint speed as typed (deg/s unless --radians) -> rad/s."""
    return _joint_rate(env, value, name, units.JOINT_SPEED_DEG, units.DEFAULT_JOINT_SPEED_DEG, "rad/s")


def joint_acc(env: Environment, value: float | None, name: str = "--acc") -> float:
    """Joint acceleration as typed (deg/s^2 unless --radians) -> rad/s^2."""
    return _joint_rate(env, value, name, units.JOINT_ACC_DEG, units.DEFAULT_JOINT_ACC_DEG, "rad/s^2")


def radius(value: float | None, name: str = "--radius") -> float:
    """A blend radius in mm, or -1 (no blending) when not given."""
    if value is None:
        return -1.0
    return check(Range(0.0, 1000.0, "mm"), name, _finite(name, value))


def angle_to_wire(env: Environment, value: float) -> float:
    return value if env.radians else math.radians(value)


def angle_from_wire(env: Environment, value: float) -> float:
    return value if env.radians else math.degrees(value)


def joints_from_wire(env: Environment, joints: Sequence[float]) -> list[float]:
    return [angle_from_wire(env, j) for j in joints]


def pose_from_wire(env: Environment, pose: Sequence[float]) -> list[float]:
    return list(units.pose_from_wire(pose, radians=env.radians))
