"""TCP and user-frame calibration from taught poses, as the controller computes it (registers
111-114, docs/PROTOCOL.md §6.16). Wire units: mm and radians; roll/pitch/yaw as in
docs/KINEMATICS.md §1.

- `tcp_position`: the four-point method. Each pose i puts the flange at p_i with rotation R_i and
  the tool tip on one fixed point c, so R_i t + p_i = c; t (the tip in the flange frame) and c
  are the least-squares solution of the stacked equations.
- `tcp_orientation`: the tool frame's rotation relative to the flange, R_be^T R_bt.
- `user_orientation`: origin, a point along +x and a point in the xy-plane (on the +y side)
  give the user frame's axes in the base frame; the answer is the base's rotation in the user
  frame (R_ub), the rotation the world offset takes (docs/PROTOCOL.md §15.15).
- `user_position`: the base's origin in the user frame, -R_ub p_uorg.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .rotations import matrix_to_rpy, rpy_to_matrix

MIN_SPREAD = 0.05  # smallest singular value of the stacked rotations: below it the poses are too alike
MIN_LENGTH = 1.0  # mm: two taught points closer than this give no direction


class CalibrationError(ValueError):
    """The poses do not determine the answer (too alike, on one line, not finite)."""


def _poses(poses: Sequence[Sequence[float]], n: int) -> np.ndarray:
    arr = np.asarray([list(p)[:6] for p in poses[:n]], dtype=float)
    if arr.shape != (n, 6):
        raise CalibrationError(f"{n} poses of six numbers are needed")
    if not np.all(np.isfinite(arr)):
        raise CalibrationError("a pose is not finite")
    return arr


def tcp_position(poses: Sequence[Sequence[float]]) -> tuple[list[float], list[float]]:
    """(t, c): the TCP in the flange frame and the common point in the base frame, both mm."""
    arr = _poses(poses, len(poses))
    if len(arr) < 4:
        raise CalibrationError("at least four poses are needed")
    rows, rhs = [], []
    for pose in arr:
        R = rpy_to_matrix(*pose[3:6])
        rows.append(np.hstack([R, -np.eye(3)]))
        rhs.append(-pose[:3])
    A, b = np.vstack(rows), np.concatenate(rhs)
    if np.linalg.svd(A, compute_uv=False)[-1] < MIN_SPREAD:
        raise CalibrationError("the poses' orientations differ too little to find the tool tip")
    x = np.linalg.lstsq(A, b, rcond=None)[0]
    return [float(v) for v in x[:3]], [float(v) for v in x[3:]]


def tcp_orientation(rpy_be: Sequence[float], rpy_bt: Sequence[float]) -> list[float]:
    """The tool frame's roll, pitch, yaw in the flange frame (rad)."""
    vals = np.asarray(list(rpy_be)[:3] + list(rpy_bt)[:3], dtype=float)
    if vals.shape != (6,) or not np.all(np.isfinite(vals)):
        raise CalibrationError("two finite roll/pitch/yaw triples are needed")
    R = rpy_to_matrix(*vals[:3]).T @ rpy_to_matrix(*vals[3:])
    return [float(v) for v in matrix_to_rpy(R)]


def _unit(v: np.ndarray, what: str) -> np.ndarray:
    n = float(np.linalg.norm(v))
    if n < MIN_LENGTH:
        raise CalibrationError(what)
    return v / n


def user_orientation(points: Sequence[Sequence[float]], trust_y: bool = False) -> list[float]:
    """R_ub as roll, pitch, yaw (rad) from origin, +x point, xy-plane point (positions used).

    The axis taught second is exact and the other is made perpendicular to it, unless
    `trust_y`: then the origin-to-third-point direction is the y axis and x is corrected.
    """
    arr = _poses(points, 3)
    o, px, py = arr[0, :3], arr[1, :3], arr[2, :3]
    x = _unit(px - o, "the +x point is on the origin")
    v = _unit(py - o, "the xy-plane point is on the origin")
    z = np.cross(x, v)
    if np.linalg.norm(z) < 1e-3:
        raise CalibrationError("the three points are on one line")
    z /= np.linalg.norm(z)
    if trust_y:
        y = v
        x = np.cross(y, z)
    else:
        y = np.cross(z, x)
    R_bu = np.column_stack([x, y, z])  # the user frame's axes in the base frame
    return [float(a) for a in matrix_to_rpy(R_bu.T)]


def user_position(rpy_ub: Sequence[float], origin: Sequence[float]) -> list[float]:
    """The base's origin in the user frame (mm), from R_ub and the user origin in the base."""
    vals = np.asarray(list(rpy_ub)[:3] + list(origin)[:3], dtype=float)
    if vals.shape != (6,) or not np.all(np.isfinite(vals)):
        raise CalibrationError("a finite rotation and origin are needed")
    return [float(v) for v in -(rpy_to_matrix(*vals[:3]) @ vals[3:])]
