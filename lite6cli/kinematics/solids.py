"""The Lite 6 as capsules: each link a segment with a radius, for many joint vectors at once.

The segments run between the origins of the modified-DH frames (docs/KINEMATICS.md §2), so
they follow the arm exactly; the radii are round figures from the Lite 6's published outline
drawing (docs/KINEMATICS.md §8), each a little larger than the housing it stands for, so a
capsule contains its link. The tool is one more capsule from the flange to the TCP (the TCP
offset), with a radius the user sets (a gripper is wider than a pen).

Lengths mm, angles rad; numpy arrays for many joint vectors, plain floats for one
(:func:`segments_at`: the same formulas, no numpy import). No I/O.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from .arm import A2, A3, D1, D4, _flange_of, _offset_parts
from .rotations import _rotv

if TYPE_CHECKING:
    import numpy as np

Point = tuple[float, float, float]

#: The links as capsules: name and radius (mm). "base" is fixed to the mounting face.
LINKS: tuple[tuple[str, float], ...] = (
    ("base", 60.0),        # mounting face to the J2 axis: the round base and the shoulder housing
    ("upper arm", 45.0),   # J2 axis to the elbow (J3 axis), 200 mm
    ("elbow", 45.0),       # the elbow's 87 mm forward offset
    ("forearm", 40.0),     # down the forearm to the wrist centre, 227.6 mm
    ("wrist", 38.0),       # wrist centre to the flange, 61.5 mm
    ("tool", 20.0),        # flange to the TCP: the default; `tool_radius` overrides it
)
NAMES: tuple[str, ...] = tuple(name for name, _ in LINKS)
BASE, TOOL = 0, len(LINKS) - 1
TOOL_RADIUS = LINKS[TOOL][1]


def segments(joints: Sequence[Sequence[float]] | np.ndarray,
             tcp_offset: Sequence[float] | None = None) -> np.ndarray:
    """(N, 6, 2, 3): each link's segment (start, end) in the base frame for N joint vectors (rad).

    `tcp_offset` is (x, y, z, roll, pitch, yaw) in mm and rad in the flange frame; without one
    the tool capsule has no length (a sphere at the flange). The points are the DH frames'
    origins (docs/KINEMATICS.md §2), worked out in closed form: the upper arm and the forearm
    move in the vertical plane at azimuth q1, the forearm's offset turned q3 - q2 from the
    horizontal; the flange and the TCP as batch.fk_many gives them."""
    import numpy as np

    from .batch import fk_many

    q = np.atleast_2d(np.asarray(joints, dtype=float))
    if q.shape[1] != 6:
        raise ValueError("expected 6 joint angles per row")
    n = len(q)
    b = q[:, 2] - q[:, 1]
    elbow, tip, wrist = _chain(np.cos(q[:, 0]), np.sin(q[:, 0]), np.cos(q[:, 1]), np.sin(q[:, 1]),
                               np.cos(b), np.sin(b))
    out = np.empty((n, 6, 2, 3))
    out[:, 0, 0] = 0.0
    out[:, 0, 1] = (0.0, 0.0, D1)  # the mounting face to the shoulder
    out[:, 1, 0] = (0.0, 0.0, D1)
    out[:, 1, 1] = out[:, 2, 0] = np.stack(elbow, axis=1)
    out[:, 2, 1] = out[:, 3, 0] = np.stack(tip, axis=1)
    out[:, 3, 1] = out[:, 4, 0] = np.stack(wrist, axis=1)
    R, flange = fk_many(q)
    out[:, 4, 1] = out[:, 5, 0] = flange
    off = _offset_parts(tcp_offset)  # the TCP: the offset turned by the flange's rotation
    out[:, 5, 1] = flange if off is None else flange + np.stack(_rotv(R.T, off[1]), axis=1)
    return out


def segments_at(joints: Sequence[float], tcp_offset: Sequence[float] | None = None) -> list[tuple[Point, Point]]:
    """segments() of one joint vector (rad) in plain floats: each link's (start, end)."""
    return segments_with(joints, _offset_parts(tcp_offset))


def segments_with(joints: Sequence[float], offset: Any) -> list[tuple[Point, Point]]:
    """segments_at with the TCP offset already split (arm._offset_parts: once for a whole path)."""
    q1, q2, q3, q4, q5, q6 = joints
    b = q3 - q2
    c1, s1, c2, s2, cb, sb = math.cos(q1), math.sin(q1), math.cos(q2), math.sin(q2), math.cos(b), math.sin(b)
    elbow, tip, wrist = _chain(c1, s1, c2, s2, cb, sb)
    R, flange = _flange_of(c1, s1, cb, sb, c2, s2, math.cos(q4), math.sin(q4), math.cos(q5), math.sin(q5),
                           math.cos(q6), math.sin(q6))
    if offset is None:
        tcp = flange
    else:
        d = _rotv(R, offset[1])
        tcp = (flange[0] + d[0], flange[1] + d[1], flange[2] + d[2])
    shoulder = (0.0, 0.0, D1)
    return [((0.0, 0.0, 0.0), shoulder), (shoulder, elbow), (elbow, tip), (tip, wrist), (wrist, flange),
            (flange, tcp)]


def _chain(c1: Any, s1: Any, c2: Any, s2: Any, cb: Any, sb: Any) -> tuple[Any, Any, Any]:
    """The elbow, the end of the forearm's offset and the wrist centre (each (x, y, z)) from the
    cosines and sines of q1, q2 and b = q3 - q2: plain arithmetic, for floats or numpy arrays.
    The upper arm and the forearm move in the vertical plane at azimuth q1, the forearm's offset
    turned b from the horizontal (docs/KINEMATICS.md §2)."""
    radial = A2 * s2  # the elbow: A2 along the upper arm, q2 from the vertical in the arm's plane
    ex, ey, ez = radial * c1, radial * s1, D1 + A2 * c2
    tx, ty, tz = ex + A3 * (cb * c1), ey + A3 * (cb * s1), ez + A3 * sb  # the forearm's offset
    wx, wy, wz = tx + D4 * (sb * c1), ty + D4 * (sb * s1), tz + D4 * -cb  # down the forearm
    return (ex, ey, ez), (tx, ty, tz), (wx, wy, wz)


def radii(tool_radius: float | None = None) -> np.ndarray:
    """(6,): each capsule's radius (mm), the tool's as given."""
    import numpy as np

    r = np.array([radius for _, radius in LINKS])
    if tool_radius is not None:
        r[TOOL] = tool_radius
    return r
