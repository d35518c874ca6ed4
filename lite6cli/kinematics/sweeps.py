"""Where streamed and velocity motion takes the arm, as paths the keep-out check samples.

A move names where it ends; these do not, so their paths are worked out here (docs/KINEMATICS.md
§8, streams):

- servo targets: each target is reached from the one before (servo mode follows a target at
  once), so a stream is the joint path through its targets (a pose target as the joints the IK
  gives for it, seeded with the one before, as the controller follows it);
- a joint velocity runs straight in joint space for its duration, or, with none, until the first
  joint reaches its limit (where the controller stops it);
- a TCP velocity (base or tool frame) is integrated as the controller steps it: the position along
  the linear velocity, the orientation turning about the angular one; with no duration, until the
  TCP leaves the reach (where the controller stops it with error 21) or has gone `MAX_SWEEP_MM`;
- a recorded trajectory is its samples, from where the arm is to the first one and on.

Each is returned as joint rows that :func:`keepout.densify` keeps within the sampling bound.
Lengths mm, angles rad; no I/O.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from . import keepout

MAX_SWEEP_MM = 1500.0  # a TCP velocity with no duration is followed this far at most (the reach is less)
MAX_SWEEP_RAD = 2.0 * math.pi  # or turned this far
_STEP_MM, _STEP_RAD = 1.0, math.radians(0.25)  # integration steps of a TCP velocity (within the bound)


def servo_joints(start: Sequence[float], targets: Sequence[Sequence[float]],
                 tcp_offset: Sequence[float] | None = None) -> np.ndarray:
    """Joint servo targets (rad) followed from `start`, one after another."""
    rows = np.concatenate([np.asarray(start, dtype=float)[None, :6],
                           np.asarray(targets, dtype=float).reshape(-1, 6)], axis=0)
    return keepout.densify(rows, tcp_offset)


def servo_ik(start: Sequence[float], poses: Sequence[Sequence[float]],
             tcp_offset: Sequence[float] | None = None) -> np.ndarray | None:
    """[start, then the joints of each Cartesian servo target (mm, rad, base frame)], each the IK
    answer nearest the one before: the controller follows a pose target as the joints that reach
    it. None where a target has no answer (the controller refuses it)."""
    from .arm import JOINT_LIMITS
    from .batch import ik_path
    from .rotations import rpy_to_matrix

    q0 = np.asarray(start, dtype=float)[:6]
    if not len(poses):
        return q0[None, :]
    P = np.asarray(poses, dtype=float).reshape(-1, 6)
    R = np.stack([rpy_to_matrix(*row[3:6]) for row in P]).reshape(-1, 9)  # row-major, as ik_path takes them
    q = ik_path(R, P[:, :3], list(q0), tcp_offset, JOINT_LIMITS)
    if len(q) < len(P):
        return None
    return np.concatenate([q0[None, :], q], axis=0)


def joint_velocity(start: Sequence[float], speeds: Sequence[float], duration: float | None,
                   limits: Sequence[Sequence[float]] | None = None,
                   tcp_offset: Sequence[float] | None = None) -> np.ndarray:
    """A joint velocity (rad/s) from `start` for `duration` s, or (None, 0) until a joint's limit."""
    from .arm import JOINT_LIMITS

    limits = JOINT_LIMITS if limits is None else limits
    q0 = np.asarray(start, dtype=float)[:6]
    v = np.asarray(speeds, dtype=float)[:6]
    lo, hi = np.asarray(limits, dtype=float)[:6].T
    with np.errstate(divide="ignore", invalid="ignore"):
        reach = np.where(v > 0, (hi - q0) / v, np.where(v < 0, (lo - q0) / v, np.inf))
    t = float(max(0.0, reach.min()))
    if duration is not None and duration > 0:
        t = min(t, float(duration))
    if not math.isfinite(t):  # no joint moves
        t = 0.0
    return np.asarray(keepout.joint_path(q0.tolist(), (q0 + v * t).tolist(), tcp_offset))  # joint_path gives plain lists


def _rotations(w: np.ndarray, t: np.ndarray) -> np.ndarray:
    """exp([w] t) for each t: (N, 3, 3) (Rodrigues)."""
    angle = np.linalg.norm(w) * t
    axis = w / np.linalg.norm(w) if np.linalg.norm(w) > 0 else np.array([0.0, 0.0, 1.0])
    K = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    s, c = np.sin(angle)[:, None, None], np.cos(angle)[:, None, None]
    return np.eye(3)[None] + s * K[None] + (1.0 - c) * (K @ K)[None]


def tcp_velocity(start: Sequence[float], speeds: Sequence[float], tool: bool, duration: float | None,
                 limits: Sequence[Sequence[float]] | None = None,
                 tcp_offset: Sequence[float] | None = None) -> np.ndarray:
    """A TCP velocity (mm/s, rad/s) from `start` (joints) in the base frame, or the tool frame
    (`tool`), for `duration` s; with none, until the TCP leaves the reach. The rows the IK follows
    from the start (the controller stops where it cannot)."""
    from .arm import JOINT_LIMITS, fk_matrix
    from .batch import ik_path

    limits = JOINT_LIMITS if limits is None else limits
    v = np.asarray(speeds, dtype=float)[:3]
    w = np.asarray(speeds, dtype=float)[3:6]
    lin, ang = float(np.linalg.norm(v)), float(np.linalg.norm(w))
    q0 = np.asarray(start, dtype=float)[:6]
    if lin == 0.0 and ang == 0.0:
        return q0[None, :]
    if duration is not None and duration > 0:
        total = float(duration)
    else:
        total = min(MAX_SWEEP_MM / lin if lin else math.inf, MAX_SWEEP_RAD / ang if ang else math.inf)
    n = max(2, math.ceil(max(lin * total / _STEP_MM, ang * total / _STEP_RAD)) + 1)
    dt = total / (n - 1)
    t = np.arange(n) * dt
    T0 = np.asarray(fk_matrix(list(q0), None if tcp_offset is None else list(tcp_offset)), dtype=float)
    R0, p0 = T0[:3, :3], T0[:3, 3]
    turn = _rotations(w, t)
    if tool:  # as the controller steps it: along the tool's axes as they are, then turned
        R = R0[None] @ turn
        step = np.einsum("nij,j->ni", R[:-1], v * dt)
        p = p0[None] + np.concatenate([np.zeros((1, 3)), np.cumsum(step, axis=0)], axis=0)
    else:
        R = turn @ R0[None]
        p = p0[None] + t[:, None] * v[None]
    q = ik_path(R[1:].reshape(-1, 9), p[1:], list(q0), tcp_offset, limits)
    return keepout.densify(np.concatenate([q0[None, :], q], axis=0), tcp_offset)


def playback(start: Sequence[float], samples: Sequence[Sequence[float]],
             tcp_offset: Sequence[float] | None = None) -> np.ndarray:
    """A recorded trajectory's joint samples (rad) played from `start`: the way to the first sample
    (a joint move), then every sample."""
    return servo_joints(start, samples, tcp_offset)
