"""Joint and line moves, checked and sent: the one implementation behind `lite6 move` and the
Python API (docs/API.md). The values are checked before anything is sent (app/values.py), a
relative or tool-frame target is resolved against the arm's pose now and checked against the
workspace (app/motion_checks.py), and how long the move should take is estimated, so that a
wait has a finite default (docs/API.md §8).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from ..errors import BadInput
from ..records import Record
from . import values as A
from .motion_checks import check_relative, check_relative_joints

TYPE_CHECKING = False
if TYPE_CHECKING:
    from typing import Any

    from ..client.arm import Arm
    from .values import Units


class Move(Record):
    """A move whose values passed the checks, in wire units (rad, mm); nothing sent yet."""

    __slots__ = ("kind", "target", "speed", "acc", "radius", "relative", "tool", "axis_angle", "motion_type")

    def __init__(self, kind: str, target: list[float], speed: float, acc: float, radius: float,
                 relative: bool = False, tool: bool = False, axis_angle: bool = False, motion_type: int = 0):
        self.kind = kind  # "joint" or "line"
        self.target = target
        self.speed = speed
        self.acc = acc
        self.radius = radius
        self.relative = relative
        self.tool = tool
        self.axis_angle = axis_angle
        self.motion_type = motion_type  # a line: 0 linear, 1 linear else joint, 2 joint (client/arm.py)


def joint_move(units: Units, joints: Sequence[float], speed: float | None = None, acc: float | None = None,
               radius: float | None = None, *, relative: bool = False) -> Move:
    """Six joint angles as typed (degrees unless `units` says radians), checked; nothing sent."""
    q = A.joints_to_wire(units, joints, relative=relative)
    return Move("joint", q, A.joint_speed(units, speed), A.joint_acc(units, acc), A.radius(radius),
                relative=relative)


def line_move(units: Units, pose: Sequence[float], speed: float | None = None, acc: float | None = None,
              radius: float | None = None, *, relative: bool = False, tool: bool = False,
              axis_angle: bool = False, motion_type: int = 0, near_origin_ok: bool = False) -> Move:
    """A TCP pose (mm and angles as typed), or an offset (`relative`: base frame, `tool`: tool
    frame), checked; nothing sent. An absolute pose within a millimetre of the base's origin looks
    typed in metres and is refused (values.TooSmall) unless `near_origin_ok`."""
    if relative and tool:
        raise BadInput("--relative and --tool are two different frames: choose one")
    p = A.pose_to_wire(units, pose, absolute=not (relative or tool), axis_angle=axis_angle,
                       near_origin_ok=near_origin_ok)
    return Move("line", p, A.tcp_speed(speed), A.tcp_acc(acc), A.radius(radius), relative=relative,
                tool=tool, axis_angle=axis_angle, motion_type=motion_type)


def resolve(arm: Arm, move: Move) -> list[float] | None:
    """Where a relative or tool-frame move ends, from where the arm is now, checked against the
    joint limits or the workspace (BadInput: nothing sent); the absolute target as it is; None
    where it cannot be known (a dry run)."""
    if not (move.relative or move.tool):
        return move.target
    if arm.dry_run:
        return None
    if move.kind == "joint":
        return check_relative_joints(arm.joints(), move.target)
    return check_relative(arm.pose(), move.target, tool=move.tool)


def send(arm: Arm, move: Move, check_only: bool | int = False) -> dict[str, Any]:
    """Send a checked move (resolve() it first); the controller's reply."""
    if move.kind == "joint":
        if move.relative:
            return arm.move_relative(move.target, move.speed, move.acc, move.radius, joint=True,
                                     check_only=check_only)
        return arm.move_joint(move.target, move.speed, move.acc, move.radius, check_only=check_only)
    if move.relative:
        return arm.move_relative(move.target, move.speed, move.acc, move.radius, axis_angle=move.axis_angle,
                                 check_only=check_only, motion_type=move.motion_type)
    return arm.move_line(move.target, move.speed, move.acc, move.radius, tool=move.tool,
                         axis_angle=move.axis_angle, check_only=check_only, motion_type=move.motion_type)


def expected_seconds(move: Move, start: Sequence[float] | None, end: Sequence[float] | None) -> float:
    """How long the move should take at its speed and acceleration (a trapezoid over its longest
    axis); for a line, the rotation counts at the default joint speed. Unknown ends: 0."""
    if start is None or end is None:
        return 0.0
    if move.kind == "joint":
        span = max(abs(a - b) for a, b in zip(start[:6], end[:6]))
    else:
        span = math.dist(start[:3], end[:3])
    t = span / move.speed + move.speed / move.acc
    if move.kind == "line":
        turn = max(abs(math.remainder(a - b, 2 * math.pi)) for a, b in zip(start[3:6], end[3:6]))
        t = max(t, turn / math.radians(A.arm_units.DEFAULT_JOINT_SPEED_DEG))
    return t


def default_timeout(seconds: float) -> float:
    """The finite wait a move gets unless told otherwise: three times its expected length and
    10 s more (the controller's own planning, a loaded machine); docs/API.md §8."""
    return 3.0 * seconds + 10.0
