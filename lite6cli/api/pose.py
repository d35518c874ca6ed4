"""`Pose` and `Joints`: immutable values in the user's units, always mm and degrees (docs/API.md).

Plain named tuples: `np.array(pose)` is a six-vector, `x, y, z, *_ = pose` unpacks, and they
compare, hash and print as tuples. Radians only through the explicit `from_radians` / `radians()`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import NamedTuple


class Pose(NamedTuple):
    """A TCP pose: x, y, z in mm, roll, pitch, yaw in degrees (the controller's RPY)."""

    x: float
    y: float
    z: float
    roll: float = 0.0
    pitch: float = 0.0
    yaw: float = 0.0

    @classmethod
    def of(cls, values: Iterable[float]) -> Pose:
        """From any six numbers (a list, a numpy array) in mm and degrees."""
        return cls(*(float(v) for v in values))

    @classmethod
    def from_radians(cls, x: float, y: float, z: float, roll: float, pitch: float, yaw: float) -> Pose:
        """From mm and radians."""
        return cls(float(x), float(y), float(z), math.degrees(roll), math.degrees(pitch), math.degrees(yaw))

    def radians(self) -> tuple[float, float, float, float, float, float]:
        """(x, y, z) in mm and (roll, pitch, yaw) in radians."""
        return (self.x, self.y, self.z, math.radians(self.roll), math.radians(self.pitch), math.radians(self.yaw))

    def offset(self, dx: float = 0.0, dy: float = 0.0, dz: float = 0.0, droll: float = 0.0,
               dpitch: float = 0.0, dyaw: float = 0.0) -> Pose:
        """This pose moved by mm and turned by degrees in the base frame (angles added as numbers)."""
        return Pose(self.x + dx, self.y + dy, self.z + dz, self.roll + droll, self.pitch + dpitch,
                    self.yaw + dyaw)

    def distance(self, other: Iterable[float]) -> float:
        """Straight-line distance between the two positions, mm (the orientation is not counted)."""
        ox, oy, oz = tuple(other)[:3]
        return math.dist((self.x, self.y, self.z), (ox, oy, oz))

    def to_axis_angle(self) -> tuple[float, float, float, float, float, float]:
        """(x, y, z) mm and the orientation as an axis-angle vector (rx, ry, rz), in degrees
        (its length is the angle), as `move line --axis-angle` takes it."""
        from ..kinematics.rotations import rpy_to_axis_angle

        r = rpy_to_axis_angle(*self.radians()[3:])
        return (self.x, self.y, self.z, *(math.degrees(v) for v in r))  # type: ignore[return-value]

    def __repr__(self) -> str:
        return "Pose(" + ", ".join(f"{v:.3f}" for v in self) + ")"


class Joints(NamedTuple):
    """Six joint angles in degrees."""

    j1: float
    j2: float
    j3: float
    j4: float
    j5: float
    j6: float

    @classmethod
    def of(cls, values: Iterable[float]) -> Joints:
        return cls(*(float(v) for v in values))

    @classmethod
    def from_radians(cls, *values: float) -> Joints:
        if len(values) == 1 and not isinstance(values[0], (int, float)):
            values = tuple(values[0])
        return cls(*(math.degrees(v) for v in values))

    def radians(self) -> tuple[float, ...]:
        return tuple(math.radians(v) for v in self)

    def offset(self, *deltas: float) -> Joints:
        """These angles with `deltas` (degrees, J1 first; fewer than six leave the rest) added."""
        d = list(deltas) + [0.0] * (6 - len(deltas))
        return Joints(*(a + b for a, b in zip(self, d)))

    def distance(self, other: Iterable[float]) -> float:
        """The largest difference of one joint, degrees (what a joint move's length depends on)."""
        return max(abs(a - b) for a, b in zip(self, other))

    def __repr__(self) -> str:
        return "Joints(" + ", ".join(f"{v:.3f}" for v in self) + ")"
