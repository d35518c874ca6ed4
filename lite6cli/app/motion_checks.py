"""Where a move that is not an absolute pose will go, checked before it is sent.

A relative, tool-frame or axis-angle move, an arc and a circle are given as offsets or
through-points; the controller resolves them against the pose it starts from. These
functions resolve them the same way against the current TCP pose (which includes the TCP
offset and the world frame, as the targets do) and check the end, or for arcs and circles
every point of the path, against the workspace absolute targets are checked against
(docs/PROTOCOL.md §10.3). The CLI, the shell and the recipe runner all call these; the
recipe runner passes the pose its queued moves end at, the CLI the arm's pose now.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from ..client.arm import BadArc
from ..errors import BadInput
from ..kinematics.geometry import arc_points, circle_through, compose_tool
from ..protocol import units as arm_units

TWO_PI = 2.0 * math.pi


def _fmt(xyz: Sequence[float]) -> str:
    return ", ".join(f"{v:.1f}" for v in xyz[:3])


def check_point(xyz: Sequence[float], what: str) -> None:
    """A TCP position (mm) inside the workspace box and the reach, else BadInput naming `what`."""
    x, y, z = xyz[0], xyz[1], xyz[2]
    if not all(math.isfinite(v) for v in (x, y, z)):
        raise BadInput(f"{what} is not a finite position")
    for name, value, rng in (("X", x, arm_units.WORKSPACE_XY), ("Y", y, arm_units.WORKSPACE_XY),
                             ("Z", z, arm_units.WORKSPACE_Z)):
        if value not in rng:
            raise BadInput(f"{what} at X, Y, Z = {_fmt(xyz)} mm: {name} = {value:.1f} is outside the "
                           f"allowed range {rng.describe()}; nothing was sent")
    reach = math.hypot(x, y)
    if reach > arm_units.REACH_MM:
        raise BadInput(f"{what} at X, Y, Z = {_fmt(xyz)} mm is {reach:.1f} mm from the base axis; "
                       f"the Lite 6 reaches {arm_units.REACH_MM:g} mm; nothing was sent")


def _wrap(angle: float) -> float:
    return math.remainder(angle, TWO_PI)


def relative_end(start: Sequence[float], delta: Sequence[float], *, tool: bool = False) -> list[float]:
    """The pose (mm, rad) a relative move from `start` ends at: `delta`'s xyz and angles added in
    the base frame (angles wrapped), or, in the tool frame (`tool`), `delta` composed onto `start`
    as a transform, as the controller does. The one computation of an offset move's end: the
    workspace check, a recipe's record of its queued motion (resume) and the estimate use it."""
    if tool:
        return compose_tool(start, delta)
    pos = [s + d for s, d in zip(start[:3], delta[:3])]
    return [*pos, *(_wrap(s + d) for s, d in zip(start[3:6], delta[3:6]))]


def check_relative(start: Sequence[float], delta: Sequence[float], *, tool: bool = False,
                   what: str = "the move ends") -> list[float]:
    """relative_end, checked against the workspace; the end pose."""
    end = relative_end(start, delta, tool=tool)
    check_point(end, what)
    return end


def check_relative_joints(current: Sequence[float], delta: Sequence[float]) -> list[float]:
    """Joint angles (rad) after a relative joint move, checked against the joint limits."""
    return check_joints_end([c + d for c, d in zip(current[:6], delta[:6])])


def check_joints_end(end: Sequence[float]) -> list[float]:
    """Joint angles (rad) a move ends at, checked against the joint limits; as a list."""
    try:
        arm_units.check_joints_deg([math.degrees(q) for q in end], [f"J{i + 1}" for i in range(6)])
    except arm_units.OutOfRange as exc:
        raise BadInput(f"the move would end with {exc.name} = {exc.value:.1f} deg, outside the allowed "
                       f"range {exc.range.describe()}; nothing was sent") from None
    return list(end)


def circle_end(start: Sequence[float], p1: Sequence[float], p2: Sequence[float],
               percent: float | None) -> list[float]:
    """Check an arc (percent None: from `start` through p1 to p2) or a circle (`percent` of the
    full circle through start, p1 and p2): every point along it stays in the workspace. The
    position it ends at (p2's orientation)."""
    circle = circle_through(start[:3], p1[:3], p2[:3])
    if circle is None:
        raise BadArc("the start and the two points are on one line: no arc passes through them; "
                     "nothing was sent",
                     hint="move the middle point off the line")
    sweep = circle.angle_of(p2[:3]) if percent is None else percent / 100.0 * TWO_PI
    what = "the arc" if percent is None else "the circle"
    for point in arc_points(circle, min(sweep, TWO_PI)):
        check_point(point, f"{what} (radius {circle.radius:.1f} mm) passes")
    return [*circle.point(sweep), *p2[3:6]]


def circle_point(start: Sequence[float], p: Sequence[float], tool: bool) -> list[float]:
    """Where a circle's point is in the base frame (mm), as the controller resolves it from where
    the arm is: a tool-frame point is a displacement of the tool frame. Only the position: the
    workspace check of a circle looks at positions, so the orientation (RPY or axis-angle) stays
    as typed."""
    if not tool:
        return list(p)
    return [*compose_tool(start, [*p[:3], 0.0, 0.0, 0.0])[:3], *p[3:6]]
