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

from .arm import A3, D1, DH_MODIFIED
from .rotations import pose_to_matrix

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


def _chain(q: np.ndarray) -> np.ndarray:
    """(N, 6, 4, 4): base-to-frame-i transforms of the DH chain for N joint vectors (rad)."""
    n = len(q)
    out = np.empty((n, 6, 4, 4))
    T = np.broadcast_to(np.eye(4), (n, 4, 4))
    for i, (alpha, a, d, off) in enumerate(DH_MODIFIED):
        ca, sa = np.cos(alpha), np.sin(alpha)
        th = q[:, i] + off
        ct, st = np.cos(th), np.sin(th)
        L = np.zeros((n, 4, 4))
        # Rx(alpha) Tx(a) Rz(theta) Tz(d), as kinematics.arm.link_frames
        L[:, 0, 0], L[:, 0, 1], L[:, 0, 3] = ct, -st, a
        L[:, 1, 0], L[:, 1, 1], L[:, 1, 2], L[:, 1, 3] = st * ca, ct * ca, -sa, -sa * d
        L[:, 2, 0], L[:, 2, 1], L[:, 2, 2], L[:, 2, 3] = st * sa, ct * sa, ca, ca * d
        L[:, 3, 3] = 1.0
        T = T @ L
        out[:, i] = T
    return out


def segments(joints: Sequence[Sequence[float]] | np.ndarray,
             tcp_offset: Sequence[float] | None = None) -> np.ndarray:
    """(N, 6, 2, 3): each link's segment (start, end) in the base frame for N joint vectors (rad).

    `tcp_offset` is (x, y, z, roll, pitch, yaw) in mm and rad in the flange frame; without one
    the tool capsule has no length (a sphere at the flange)."""
    q = np.atleast_2d(np.asarray(joints, dtype=float))
    if q.shape[1] != 6:
        raise ValueError("expected 6 joint angles per row")
    T = _chain(q)
    n = len(q)
    elbow = T[:, 2, :3, 3]
    wrist = T[:, 3, :3, 3]  # frame 4's origin: the wrist centre
    elbow_tip = elbow + A3 * T[:, 2, :3, 0]  # a3 along x3, before d4 along z4
    flange = T[:, 5, :3, 3]
    if tcp_offset is None:
        tcp = flange
    else:
        off = pose_to_matrix(list(tcp_offset))
        tcp = (T[:, 5] @ np.asarray(off))[:, :3, 3]
    base_bottom = np.zeros((n, 3))
    shoulder = np.tile([0.0, 0.0, D1], (n, 1))
    ends = (
        (base_bottom, shoulder),
        (shoulder, elbow),
        (elbow, elbow_tip),
        (elbow_tip, wrist),
        (wrist, flange),
        (flange, tcp),
    )
    return np.stack([np.stack(pair, axis=1) for pair in ends], axis=1)


def radii(tool_radius: float | None = None) -> np.ndarray:
    """(6,): each capsule's radius (mm), the tool's as given."""
    r = np.array([radius for _, radius in LINKS])
    if tool_radius is not None:
        r[TOOL] = tool_radius
    return r
