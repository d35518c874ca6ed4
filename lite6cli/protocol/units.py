"""Unit helpers and the Lite 6 ranges that arguments are checked against (docs/PROTOCOL.md §10).

The wire carries radians; people type degrees. Ranges here are in the units
the user types (degrees unless stated) and are checked before anything is sent.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from ..records import Record
from . import toolio

DEG = math.pi / 180.0


def to_rad(deg: float) -> float:
    return deg * DEG


def to_deg(rad: float) -> float:
    return rad / DEG


def mount_gravity(tilt: float, rotation: float) -> tuple[float, float, float]:
    """The gravity direction (SET_GRAVITY_DIR, 51) of an arm mounted with its base tilted by `tilt`
    and turned by `rotation` (rad): the floor's (0, 0, -1) turned by -tilt about y, then by
    -rotation about z, as the SDK's set_mount_direction computes it (docs/PROTOCOL.md §6.6)."""
    s = math.sin(tilt)
    return (s * math.cos(rotation), -s * math.sin(rotation), -math.cos(tilt))


def gravity_mount(g: Sequence[float]) -> tuple[float, float]:
    """(tilt, rotation) in rad back from a gravity direction; the rotation of an untilted (or
    upside-down) arm is undefined and given as 0."""
    n = math.sqrt(sum(v * v for v in g)) or 1.0
    x, y, z = (v / n for v in g)
    tilt = math.acos(max(-1.0, min(1.0, -z)))
    rotation = math.atan2(-y, x) if math.hypot(x, y) > 1e-9 else 0.0
    return tilt, rotation


def pose_to_wire(pose: Sequence[float], radians: bool = False) -> tuple[float, ...]:
    """(x, y, z mm, roll, pitch, yaw in degrees or radians) -> wire pose (radians)."""
    if radians:
        return tuple(float(v) for v in pose)
    return (*map(float, pose[:3]), *(v * DEG for v in pose[3:]))


def pose_from_wire(pose: Sequence[float], radians: bool = False) -> tuple[float, ...]:
    if radians:
        return tuple(pose)
    return (*pose[:3], *(v / DEG for v in pose[3:]))


class OutOfRange(ValueError):
    """An argument outside the arm's range; nothing was sent."""

    def __init__(self, name: str, value: float, rng: Range):
        self.name, self.value, self.range = name, value, rng
        super().__init__(f"{name} = {value:g} is outside the allowed range {rng.describe()}")


class Range(Record):
    """An allowed interval of values, with its unit, for argument checks."""

    __slots__ = ("low", "high", "unit")

    def __init__(self, low: float, high: float, unit: str = ""):
        self.low = low
        self.high = high
        self.unit = unit

    def __contains__(self, value: float) -> bool:
        return self.low <= value <= self.high

    def describe(self) -> str:
        unit = f" {self.unit}" if self.unit else ""
        return f"{self.low:g} .. {self.high:g}{unit}"

    def check(self, name: str, value: float) -> float:
        if not (math.isfinite(value) and value in self):
            raise OutOfRange(name, value, self)
        return value

    def scaled(self, factor: float, unit: str) -> Range:
        return Range(self.low * factor, self.high * factor, unit)


# 10.1 joint limits (degrees); the wire values are these in radians
JOINT_LIMITS_DEG: tuple[Range, ...] = (
    Range(-360.0, 360.0, "deg"),
    Range(-150.0, 150.0, "deg"),
    Range(-3.5, 300.0, "deg"),
    Range(-360.0, 360.0, "deg"),
    Range(-124.0, 124.0, "deg"),
    Range(-360.0, 360.0, "deg"),
)
JOINT_LIMITS_RAD: tuple[Range, ...] = tuple(r.scaled(DEG, "rad") for r in JOINT_LIMITS_DEG)
# the vendor SDK accepts joint targets up to 0.1 deg past a limit
JOINT_LIMIT_TOLERANCE_DEG = 0.1

# 10.2 speed / acceleration / jerk
TCP_SPEED = Range(0.0, 500.0, "mm/s")
TCP_ACC = Range(0.0, 50000.0, "mm/s^2")
TCP_JERK = Range(0.0, 10000.0, "mm/s^3")
JOINT_SPEED_DEG = Range(0.0, 180.0, "deg/s")
JOINT_ACC_DEG = Range(0.0, 1145.0, "deg/s^2")
JOINT_JERK_DEG = Range(0.0, 28647.0, "deg/s^3")
# the controller's joint acceleration cap, rad/s^2 (1145 deg/s^2), and its default joint_maxacc
JOINT_MAX_ACC = 20.0

# defaults the vendor SDK uses (10.2)
DEFAULT_TCP_SPEED = 100.0
DEFAULT_TCP_ACC = 2000.0
DEFAULT_JOINT_SPEED_DEG = 20.0
DEFAULT_JOINT_ACC_DEG = 500.0

# 10.3 workspace (mm) and orientation
WORKSPACE_XY = Range(-440.0, 440.0, "mm")
WORKSPACE_Z = Range(-165.0, 683.5, "mm")
ORIENTATION_DEG = Range(-180.0, 180.0, "deg")
MOUNT_TILT_DEG = Range(-180.0, 180.0, "deg")  # the base's tilt from the floor (90: on a wall)
MOUNT_ROTATION_DEG = Range(-360.0, 360.0, "deg")  # and its turn about the vertical
REACH_MM = 440.0
MAX_PAUSE = 3600.0  # s: the longest pause lite6 queues (pause-for, a recipe's wait:, G-code's G4)

# other argument ranges (docs/PROTOCOL.md §6)
COLLISION_SENSITIVITY = Range(0, 5)
TEACH_SENSITIVITY = Range(1, 5)
ANALOG_OUT_V = Range(0.0, toolio.CONTROLLER_ANALOG_FULL_SCALE, "V")
TOOL_ANALOG_V = Range(0.0, toolio.TOOL_ANALOG_FULL_SCALE, "V")


def check_joints_deg(joints: Sequence[float], names: Sequence[str] | None = None) -> None:
    """Raise OutOfRange for the first joint outside its limit (with the SDK's tolerance)."""
    for i, (value, rng) in enumerate(zip(joints, JOINT_LIMITS_DEG)):
        tol = JOINT_LIMIT_TOLERANCE_DEG
        if not (math.isfinite(value) and rng.low - tol <= value <= rng.high + tol):
            raise OutOfRange(names[i] if names else f"J{i + 1}", value, rng)

