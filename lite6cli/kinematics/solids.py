"""The Lite 6 as capsules: each link a segment with a radius, for many joint vectors at once.

The segments run between the origins of the modified-DH frames (docs/KINEMATICS.md §2), so
they follow the arm exactly; the radii are round figures from the Lite 6's published outline
drawing (docs/KINEMATICS.md §8), each a little larger than the housing it stands for, so a
capsule contains its link. The tool is one more capsule from the flange to the TCP (the TCP
offset), with a radius the user sets (a gripper is wider than a pen).

Lengths mm, angles rad, numpy arrays; no I/O.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .arm import A2, A3, D1, D4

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
    from .batch import fk_many

    q = np.atleast_2d(np.asarray(joints, dtype=float))
    if q.shape[1] != 6:
        raise ValueError("expected 6 joint angles per row")
    n = len(q)
    c1, s1 = np.cos(q[:, 0]), np.sin(q[:, 0])
    s2, c2 = np.sin(q[:, 1]), np.cos(q[:, 1])
    b = q[:, 2] - q[:, 1]
    cb, sb = np.cos(b), np.sin(b)
    out = np.empty((n, 6, 2, 3))
    out[:, 0, 0] = 0.0
    out[:, 0, 1] = (0.0, 0.0, D1)  # the mounting face to the shoulder
    out[:, 1, 0] = (0.0, 0.0, D1)
    # the elbow: A2 along the upper arm, q2 from the vertical in the arm's plane
    radial = A2 * s2
    elbow = np.stack((radial * c1, radial * s1, D1 + A2 * c2), axis=1)
    out[:, 1, 1] = out[:, 2, 0] = elbow
    tip = elbow + A3 * np.stack((cb * c1, cb * s1, sb), axis=1)  # the forearm's offset
    out[:, 2, 1] = out[:, 3, 0] = tip
    wrist = tip + D4 * np.stack((sb * c1, sb * s1, -cb), axis=1)  # down the forearm
    out[:, 3, 1] = out[:, 4, 0] = wrist
    _, flange = fk_many(q)
    out[:, 4, 1] = out[:, 5, 0] = flange
    out[:, 5, 1] = flange if tcp_offset is None else fk_many(q, list(tcp_offset))[1]
    return out


def radii(tool_radius: float | None = None) -> np.ndarray:
    """(6,): each capsule's radius (mm), the tool's as given."""
    r = np.array([radius for _, radius in LINKS])
    if tool_radius is not None:
        r[TOOL] = tool_radius
    return r
