"""Lite 6 kinematics: forward/inverse kinematics and motion generation.

Pure functions, no I/O.  Lengths are millimetres, angles radians.  A *pose* is
``(x, y, z, roll, pitch, yaw)`` in the base frame with
``R = Rz(yaw) @ Ry(pitch) @ Rx(roll)``.  The reference for every formula is
docs/KINEMATICS.md §2 (DH table), §3 (TCP offset), §6 (closed-form IK), §7 (motion).

The hot paths (:func:`fk`, :func:`ik`) are written with :mod:`math` on plain
floats; numpy is only used to hand back arrays and for the matrix helpers.
Internally a rotation is a row-major 9-tuple and a translation a 3-tuple.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from lite6cli.protocol import units as _units

__all__ = [
    "A2",
    "A3",
    "D1",
    "D4",
    "D6",
    "DH_MODIFIED",
    "JOINT_LIMITS",
    "L2",
    "L3",
    "MAX_JOINT_ACC",
    "MAX_JOINT_SPEED",
    "MAX_TCP_ACC",
    "MAX_TCP_SPEED",
    "PHI",
    "CartesianLine",
    "JointMove",
    "LineMove",
    "Trapezoid",
    "axis_angle_to_matrix",
    "axis_angle_to_rpy",
    "fk",
    "fk_matrix",
    "ik",
    "ik_all",
    "ik_matrix",
    "joint_step_ok",
    "link_frames",
    "matrix_to_axis_angle",
    "matrix_to_pose",
    "matrix_to_quat",
    "matrix_to_rpy",
    "pose_to_matrix",
    "quat_slerp",
    "quat_to_matrix",
    "rotation_angle",
    "rpy_to_axis_angle",
    "rpy_to_matrix",
    "trapezoid_duration",
    "within_limits",
    "wrap_to_limits",
]

# --------------------------------------------------------------------------
# Geometry (docs/KINEMATICS.md §2)

D1 = 243.3  #: base to shoulder (J2 axis height), mm
A2 = 200.0  #: upper arm, mm
A3 = 87.0  #: forearm forward offset, mm
D4 = 227.6  #: forearm length down to the wrist centre, mm
D6 = 61.5  #: wrist centre to flange, mm
L2 = A2
L3 = math.hypot(A3, D4)  #: elbow to wrist centre, mm (243.661...)
PHI = math.atan2(D4, A3)  #: 1.205685 rad

_PI = math.pi
_TWO_PI = 2.0 * math.pi
_HALF_PI = 0.5 * math.pi

#: Modified (Craig) DH rows: (alpha_{i-1}, a_{i-1}, d_i, theta_offset_i).
DH_MODIFIED: tuple[tuple[float, float, float, float], ...] = (
    (0.0, 0.0, D1, 0.0),
    (-_HALF_PI, 0.0, 0.0, -_HALF_PI),
    (_PI, A2, 0.0, -_HALF_PI),
    (_HALF_PI, A3, D4, 0.0),
    (_HALF_PI, 0.0, 0.0, 0.0),
    (-_HALF_PI, 0.0, D6, 0.0),
)

# --------------------------------------------------------------------------
# Limits (docs/PROTOCOL.md §10)

# The limit table lives in lite6cli.protocol.units (pure, numpy-free); this
# module only turns it into plain (low, high) radian pairs.
JOINT_LIMITS: tuple[tuple[float, float], ...] = tuple(
    (float(r.low), float(r.high)) for r in _units.JOINT_LIMITS_RAD
)
MAX_JOINT_SPEED = _units.to_rad(_units.JOINT_SPEED_DEG.high)  #: rad/s (180°/s = π)
MAX_JOINT_ACC = _units.to_rad(_units.JOINT_ACC_DEG.high)  #: rad/s² (1145°/s² ≈ 20)
MAX_TCP_SPEED = float(_units.TCP_SPEED.high)  #: mm/s (500)
MAX_TCP_ACC = float(_units.TCP_ACC.high)  #: mm/s² (50 000)

_LIMIT_TOL = 1e-9  # rad; IK accepts values this far outside a limit (then clamps)
_SHOULDER_EPS = 1e-9  # mm; wrist centre this close to the J1 axis -> q1 free
_WRIST_EPS = 1e-12  # |sin q5| below this -> wrist singular, q4 kept
_ELBOW_EPS = 1e-10  # |sin(q3 - phi)| may exceed 1 by this much (clamped)
_GIMBAL_EPS = 1e-12  # cos(pitch) below this -> gimbal lock rule

Rot9 = tuple[float, float, float, float, float, float, float, float, float]
Vec3 = tuple[float, float, float]

# --------------------------------------------------------------------------
# Small float helpers (rotation = row-major 9-tuple)

_sin = math.sin
_cos = math.cos
_atan2 = math.atan2
_sqrt = math.sqrt


def _floats(v: Sequence[float] | np.ndarray) -> list[float]:
    if isinstance(v, np.ndarray):
        return v.tolist()
    return [float(x) for x in v]


def _rpy9(roll: float, pitch: float, yaw: float) -> Rot9:
    cr, sr = _cos(roll), _sin(roll)
    cp, sp = _cos(pitch), _sin(pitch)
    cy, sy = _cos(yaw), _sin(yaw)
    return (
        cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
        sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
        -sp, cp * sr, cp * cr,
    )


def _rpy_of9(R: Sequence[float]) -> Vec3:
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = R
    cp = math.hypot(r00, r10)
    if cp < _GIMBAL_EPS:  # gimbal lock: only yaw -/+ roll is defined
        return 0.0, math.copysign(_HALF_PI, -r20), _atan2(-r01, r11)
    pitch = _atan2(-r20, cp)  # = asin(-R20), but accurate near ±pi/2
    roll = _atan2(r21, r22)
    # yaw = atan2(R10, R00) in exact arithmetic.  Near gimbal lock roll carries
    # an error ~eps/cos(pitch); taking yaw from R Rx(-roll) Ry(-pitch) = Rz(yaw)
    # lets yaw absorb it, so the triple still reproduces R to rounding.
    sp, cr, sr = _sin(pitch), _cos(roll), _sin(roll)
    m00 = cp * r00 + sp * (sr * r01 + cr * r02)
    m10 = cp * r10 + sp * (sr * r11 + cr * r12)
    return roll, pitch, _atan2(m10, m00)


def _mul9(a: Sequence[float], b: Sequence[float]) -> Rot9:
    a0, a1, a2, a3, a4, a5, a6, a7, a8 = a
    b0, b1, b2, b3, b4, b5, b6, b7, b8 = b
    return (
        a0 * b0 + a1 * b3 + a2 * b6, a0 * b1 + a1 * b4 + a2 * b7, a0 * b2 + a1 * b5 + a2 * b8,
        a3 * b0 + a4 * b3 + a5 * b6, a3 * b1 + a4 * b4 + a5 * b7, a3 * b2 + a4 * b5 + a5 * b8,
        a6 * b0 + a7 * b3 + a8 * b6, a6 * b1 + a7 * b4 + a8 * b7, a6 * b2 + a7 * b5 + a8 * b8,
    )


def _mul9t(a: Sequence[float], b: Sequence[float]) -> Rot9:
    """a @ b.T"""
    a0, a1, a2, a3, a4, a5, a6, a7, a8 = a
    b0, b1, b2, b3, b4, b5, b6, b7, b8 = b
    return (
        a0 * b0 + a1 * b1 + a2 * b2, a0 * b3 + a1 * b4 + a2 * b5, a0 * b6 + a1 * b7 + a2 * b8,
        a3 * b0 + a4 * b1 + a5 * b2, a3 * b3 + a4 * b4 + a5 * b5, a3 * b6 + a4 * b7 + a5 * b8,
        a6 * b0 + a7 * b1 + a8 * b2, a6 * b3 + a7 * b4 + a8 * b5, a6 * b6 + a7 * b7 + a8 * b8,
    )


def _rotv(R: Sequence[float], v: Sequence[float]) -> Vec3:
    x, y, z = v
    return (
        R[0] * x + R[1] * y + R[2] * z,
        R[3] * x + R[4] * y + R[5] * z,
        R[6] * x + R[7] * y + R[8] * z,
    )


def _quat_of9(R: Sequence[float]) -> tuple[float, float, float, float]:
    """Unit quaternion (w, x, y, z), w >= 0, from a rotation (Shepperd's method)."""
    m00, m01, m02, m10, m11, m12, m20, m21, m22 = R
    tr = m00 + m11 + m22
    if tr >= m00 and tr >= m11 and tr >= m22:
        t = _sqrt(max(1.0 + tr, 0.0)) * 2.0
        w, x, y, z = 0.25 * t, (m21 - m12) / t, (m02 - m20) / t, (m10 - m01) / t
    elif m00 >= m11 and m00 >= m22:
        t = _sqrt(max(1.0 + m00 - m11 - m22, 0.0)) * 2.0
        w, x, y, z = (m21 - m12) / t, 0.25 * t, (m01 + m10) / t, (m02 + m20) / t
    elif m11 >= m22:
        t = _sqrt(max(1.0 + m11 - m00 - m22, 0.0)) * 2.0
        w, x, y, z = (m02 - m20) / t, (m01 + m10) / t, 0.25 * t, (m12 + m21) / t
    else:
        t = _sqrt(max(1.0 + m22 - m00 - m11, 0.0)) * 2.0
        w, x, y, z = (m10 - m01) / t, (m02 + m20) / t, (m12 + m21) / t, 0.25 * t
    n = _sqrt(w * w + x * x + y * y + z * z)
    if w < 0.0:
        n = -n
    return w / n, x / n, y / n, z / n


def _rot9_of_quat(q: Sequence[float]) -> Rot9:
    w, x, y, z = q
    n = w * w + x * x + y * y + z * z
    s = 2.0 / n if n > 0.0 else 0.0
    xx, yy, zz = s * x * x, s * y * y, s * z * z
    xy, xz, yz = s * x * y, s * x * z, s * y * z
    wx, wy, wz = s * w * x, s * w * y, s * w * z
    return (
        1.0 - yy - zz, xy - wz, xz + wy,
        xy + wz, 1.0 - xx - zz, yz - wx,
        xz - wy, yz + wx, 1.0 - xx - yy,
    )


def _as9(R: Sequence[Sequence[float]] | np.ndarray) -> Rot9:
    a = np.asarray(R, dtype=float)
    if a.shape != (3, 3):
        raise ValueError(f"expected a 3x3 rotation matrix, got shape {a.shape}")
    return tuple(a.ravel().tolist())  # type: ignore[return-value]


def _mat3(R: Sequence[float]) -> np.ndarray:
    return np.array(R, dtype=float).reshape(3, 3)


def _mat4(R: Sequence[float], p: Sequence[float]) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = np.array(R, dtype=float).reshape(3, 3)
    T[:3, 3] = p
    return T


def _split4(T: Sequence[Sequence[float]] | np.ndarray) -> tuple[Rot9, Vec3]:
    a = np.asarray(T, dtype=float)
    if a.shape != (4, 4):
        raise ValueError(f"expected a 4x4 homogeneous matrix, got shape {a.shape}")
    m = a.tolist()
    r0, r1, r2 = m[0], m[1], m[2]
    return (r0[0], r0[1], r0[2], r1[0], r1[1], r1[2], r2[0], r2[1], r2[2]), (r0[3], r1[3], r2[3])


# --------------------------------------------------------------------------
# Orientation conversions (public)


def rpy_to_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """3x3 rotation ``Rz(yaw) @ Ry(pitch) @ Rx(roll)``."""
    return _mat3(_rpy9(float(roll), float(pitch), float(yaw)))


def matrix_to_rpy(R: Sequence[Sequence[float]] | np.ndarray) -> tuple[float, float, float]:
    """(roll, pitch, yaw) of a rotation matrix.

    At gimbal lock (pitch = ±pi/2) roll is set to 0 and
    yaw = atan2(-R[0,1], R[1,1]), as the controller does.
    """
    return _rpy_of9(_as9(R))


def axis_angle_to_matrix(rx: float, ry: float, rz: float) -> np.ndarray:
    """Rotation matrix of a rotation vector (unit axis × angle, rad)."""
    rx, ry, rz = float(rx), float(ry), float(rz)
    angle = math.sqrt(rx * rx + ry * ry + rz * rz)
    if angle == 0.0:
        return np.eye(3)
    h = 0.5 * angle
    s = _sin(h) / angle
    return _mat3(_rot9_of_quat((_cos(h), rx * s, ry * s, rz * s)))


def _axis_angle_of9(R: Sequence[float]) -> Vec3:
    w, x, y, z = _quat_of9(R)  # w >= 0 -> angle in [0, pi]
    vn = _sqrt(x * x + y * y + z * z)
    if vn == 0.0:
        return 0.0, 0.0, 0.0
    angle = 2.0 * _atan2(vn, w)
    k = angle / vn
    return x * k, y * k, z * k


def matrix_to_axis_angle(R: Sequence[Sequence[float]] | np.ndarray) -> tuple[float, float, float]:
    """Rotation vector (rx, ry, rz) of a rotation matrix; angle in [0, pi]."""
    return _axis_angle_of9(_as9(R))


def rpy_to_axis_angle(roll: float, pitch: float, yaw: float) -> tuple[float, float, float]:
    """Convert (roll, pitch, yaw) to a rotation vector (rx, ry, rz)."""
    return _axis_angle_of9(_rpy9(float(roll), float(pitch), float(yaw)))


def axis_angle_to_rpy(rx: float, ry: float, rz: float) -> tuple[float, float, float]:
    """Convert a rotation vector (rx, ry, rz) to (roll, pitch, yaw)."""
    return _rpy_of9(_as9(axis_angle_to_matrix(rx, ry, rz)))


def matrix_to_quat(R: Sequence[Sequence[float]] | np.ndarray) -> tuple[float, float, float, float]:
    """Unit quaternion (w, x, y, z) with w >= 0."""
    return _quat_of9(_as9(R))


def quat_to_matrix(q: Sequence[float]) -> np.ndarray:
    """Rotation matrix of a (not necessarily unit) quaternion (w, x, y, z)."""
    return _mat3(_rot9_of_quat(_floats(q)))


def _slerp_setup(q0: Sequence[float],
                 q1: Sequence[float]) -> tuple[list[float], list[float], float]:
    q0 = list(q0)
    q1 = list(q1)
    if sum(a * b for a, b in zip(q0, q1, strict=True)) < 0.0:  # shorter arc
        q1 = [-c for c in q1]
    d = _sqrt(sum((a - b) ** 2 for a, b in zip(q0, q1, strict=True)))
    s = _sqrt(sum((a + b) ** 2 for a, b in zip(q0, q1, strict=True)))
    return q0, q1, 2.0 * _atan2(d, s)  # angle between the unit quaternions


def _slerp_eval(q0: list[float], q1: list[float], omega: float, s: float) -> list[float]:
    if omega < 1e-9:
        w0, w1 = 1.0 - s, s
    else:
        so = _sin(omega)
        w0, w1 = _sin((1.0 - s) * omega) / so, _sin(s * omega) / so
    q = [w0 * a + w1 * b for a, b in zip(q0, q1, strict=True)]
    n = _sqrt(sum(c * c for c in q))
    return [c / n for c in q]


def quat_slerp(q0: Sequence[float], q1: Sequence[float],
               s: float) -> tuple[float, float, float, float]:
    """Spherical interpolation between unit quaternions along the shorter arc."""
    a, b, omega = _slerp_setup(_floats(q0), _floats(q1))
    return tuple(_slerp_eval(a, b, omega, float(s)))  # type: ignore[return-value]


def rotation_angle(Ra: Sequence[Sequence[float]] | np.ndarray,
                   Rb: Sequence[Sequence[float]] | np.ndarray) -> float:
    """Angle (rad, in [0, pi]) of ``Ra @ Rb.T``; accurate for tiny angles."""
    M = _mul9t(_as9(Ra), _as9(Rb))
    sx, sy, sz = M[7] - M[5], M[2] - M[6], M[3] - M[1]
    return _atan2(0.5 * _sqrt(sx * sx + sy * sy + sz * sz), 0.5 * (M[0] + M[4] + M[8] - 1.0))


# --------------------------------------------------------------------------
# Poses


def pose_to_matrix(pose6: Sequence[float] | np.ndarray) -> np.ndarray:
    """4x4 homogeneous transform of a pose (x, y, z mm, roll, pitch, yaw rad)."""
    x, y, z, r, p, w = _floats(pose6)
    return _mat4(_rpy9(r, p, w), (x, y, z))


def matrix_to_pose(T: Sequence[Sequence[float]] | np.ndarray) -> np.ndarray:
    """Pose (x, y, z, roll, pitch, yaw) of a 4x4 homogeneous transform."""
    R, p = _split4(T)
    return np.array((*p, *_rpy_of9(R)))


def _offset_parts(tcp_offset: Sequence[float] | np.ndarray | None) -> tuple[Rot9, Vec3] | None:
    if tcp_offset is None:
        return None
    x, y, z, r, p, w = _floats(tcp_offset)
    if x == 0.0 and y == 0.0 and z == 0.0 and r == 0.0 and p == 0.0 and w == 0.0:
        return None
    return _rpy9(r, p, w), (x, y, z)


# --------------------------------------------------------------------------
# Forward kinematics


def _fk_flange(q1: float, q2: float, q3: float,
               q4: float, q5: float, q6: float) -> tuple[Rot9, Vec3]:
    """Closed-form flange transform.

    R = Rz(q1) Ry(q2-q3) Rx(pi) Rz(q4) Ry(-q5) Rz(q6); the wrist centre lies in
    the arm plane at radius L2 sin q2 + A3 cos b + D4 sin b and height
    D1 + L2 cos q2 + A3 sin b - D4 cos b, with b = q3 - q2.
    """
    c1, s1 = _cos(q1), _sin(q1)
    b = q3 - q2
    cb, sb = _cos(b), _sin(b)
    c2, s2 = _cos(q2), _sin(q2)
    c4, s4 = _cos(q4), _sin(q4)
    c5, s5 = _cos(q5), _sin(q5)
    c6, s6 = _cos(q6), _sin(q6)
    # W = Rz(q4) Ry(-q5) Rz(q6)
    w00 = c4 * c5 * c6 - s4 * s6
    w01 = -c4 * c5 * s6 - s4 * c6
    w02 = -c4 * s5
    w10 = s4 * c5 * c6 + c4 * s6
    w11 = -s4 * c5 * s6 + c4 * c6
    w12 = -s4 * s5
    w20 = s5 * c6
    w21 = -s5 * s6
    w22 = c5
    # N = Ry(q2 - q3) Rx(pi) W; Rx(pi) negates rows 1 and 2 of W, and
    # Ry(-b) then mixes rows 0 and 2: row0 = cb W0 + sb W2, row2 = sb W0 - cb W2
    n00 = cb * w00 + sb * w20
    n01 = cb * w01 + sb * w21
    n02 = cb * w02 + sb * w22
    n10, n11, n12 = -w10, -w11, -w12
    n20 = sb * w00 - cb * w20
    n21 = sb * w01 - cb * w21
    n22 = sb * w02 - cb * w22
    R = (
        c1 * n00 - s1 * n10, c1 * n01 - s1 * n11, c1 * n02 - s1 * n12,
        s1 * n00 + c1 * n10, s1 * n01 + c1 * n11, s1 * n02 + c1 * n12,
        n20, n21, n22,
    )
    r = L2 * s2 + A3 * cb + D4 * sb
    z = D1 + L2 * c2 + A3 * sb - D4 * cb
    return R, (r * c1 + D6 * R[2], r * s1 + D6 * R[5], z + D6 * R[8])


def _fk_tcp(joints: Sequence[float] | np.ndarray, tcp_offset) -> tuple[Rot9, Vec3]:
    q1, q2, q3, q4, q5, q6 = _floats(joints)
    R, p = _fk_flange(q1, q2, q3, q4, q5, q6)
    off = _offset_parts(tcp_offset)
    if off is not None:
        Ro, po = off
        d = _rotv(R, po)
        R, p = _mul9(R, Ro), (p[0] + d[0], p[1] + d[1], p[2] + d[2])
    return R, p


def fk(joints6: Sequence[float] | np.ndarray,
       tcp_offset: Sequence[float] | np.ndarray | None = None) -> np.ndarray:
    """TCP pose (x, y, z, roll, pitch, yaw) for six joint angles (rad).

    ``tcp_offset`` is (x, y, z, roll, pitch, yaw) of the tool in the flange frame:
    ``T_tcp = T_flange @ T(offset)``.
    """
    R, p = _fk_tcp(joints6, tcp_offset)
    return np.array((*p, *_rpy_of9(R)))


def fk_matrix(joints6: Sequence[float] | np.ndarray,
              tcp_offset: Sequence[float] | np.ndarray | None = None) -> np.ndarray:
    """4x4 TCP transform for six joint angles (rad)."""
    R, p = _fk_tcp(joints6, tcp_offset)
    return _mat4(R, p)


def link_frames(joints6: Sequence[float] | np.ndarray) -> list[np.ndarray]:
    """Base-to-frame-i transforms (i = 1..6) from the literal modified-DH chain.

    Slower than :func:`fk_matrix`; meant for visualisation and checks.
    """
    q = _floats(joints6)
    if len(q) != 6:
        raise ValueError("expected 6 joint angles")
    T = np.eye(4)
    frames = []
    for (alpha, a, d, off), qi in zip(DH_MODIFIED, q, strict=True):
        ca, sa = _cos(alpha), _sin(alpha)
        ct, st = _cos(qi + off), _sin(qi + off)
        # Rx(alpha) Tx(a) Rz(theta) Tz(d)
        L = np.array((
            (ct, -st, 0.0, a),
            (st * ca, ct * ca, -sa, -sa * d),
            (st * sa, ct * sa, ca, ca * d),
            (0.0, 0.0, 0.0, 1.0),
        ))
        T = T @ L
        frames.append(T)
    return frames


# --------------------------------------------------------------------------
# Limits


def within_limits(joints: Sequence[float] | np.ndarray,
                  limits: Sequence[Sequence[float]] | None = JOINT_LIMITS,
                  tol: float = _LIMIT_TOL) -> bool:
    """True if every joint lies in [lo - tol, hi + tol]."""
    if limits is None:
        return True
    q = _floats(joints)
    if len(q) < len(limits):
        return False
    return all(lo - tol <= v <= hi + tol for v, (lo, hi) in zip(q, limits, strict=False))


def _fit(q: float, ref: float, lo: float, hi: float) -> float | None:
    """The value q + 2*pi*k inside [lo, hi] nearest to ref, or None."""
    if ref < lo:
        ref = lo
    elif ref > hi:
        ref = hi
    c = q + _TWO_PI * round((ref - q) / _TWO_PI)
    if c > hi + _LIMIT_TOL:
        c -= _TWO_PI
    elif c < lo - _LIMIT_TOL:
        c += _TWO_PI
    if c > hi:
        return hi if c <= hi + _LIMIT_TOL else None
    if c < lo:
        return lo if c >= lo - _LIMIT_TOL else None
    return c


def wrap_to_limits(joints: Sequence[float] | np.ndarray,
                   reference: Sequence[float] | np.ndarray | None = None,
                   limits: Sequence[Sequence[float]] | None = JOINT_LIMITS) -> np.ndarray | None:
    """Move each joint by multiples of 2*pi to the value nearest the reference
    inside its limits; None if some joint has no such value."""
    q = _floats(joints)
    ref = [0.0] * len(q) if reference is None else _floats(reference)
    out = []
    for i, v in enumerate(q):
        if limits is None:
            out.append(v + _TWO_PI * round((ref[i] - v) / _TWO_PI))
            continue
        lo, hi = limits[i]
        c = _fit(v, ref[i], lo, hi)
        if c is None:
            return None
        out.append(c)
    return np.array(out)


def joint_step_ok(q_prev: Sequence[float] | np.ndarray, q_next: Sequence[float] | np.ndarray,
                  dt: float, vmax: float = MAX_JOINT_SPEED, rel_tol: float = 1e-6) -> bool:
    """True if no joint moves faster than ``vmax`` over one tick of ``dt`` s
    (docs/KINEMATICS.md §7 step 6: catches singularities and branch flips)."""
    lim = vmax * dt * (1.0 + rel_tol)
    return all(abs(b - a) <= lim for a, b in zip(_floats(q_prev), _floats(q_next), strict=True))


# --------------------------------------------------------------------------
# Inverse kinematics (docs/KINEMATICS.md §6)

_L2SQ_L3SQ = L2 * L2 + L3 * L3
_2L2L3 = 2.0 * L2 * L3
_GAMMA = _HALF_PI - PHI  # q3 + GAMMA is the elbow angle used for q2


def _ik_solutions(px: float, py: float, pz: float, R: Sequence[float],
                  ref: Sequence[float], limits, best_only: bool):
    """Closed-form IK of a flange target.

    Returns the best (distance², joints) if best_only, else the list of all
    (distance², joints) that fit the limits (wrapped nearest ``ref``).
    """
    r00, _, r02, r10, _, r12, r20, _, r22 = R
    # wrist centre
    wx = px - D6 * r02
    wy = py - D6 * r12
    wz = pz - D6 * r22
    h = wz - D1
    rho = math.hypot(wx, wy)
    if rho < _SHOULDER_EPS:
        q1a = ref[0]
        rproj = wx * _cos(q1a) + wy * _sin(q1a)
    else:
        q1a = _atan2(wy, wx)
        rproj = rho
    s = (rproj * rproj + h * h - _L2SQ_L3SQ) / _2L2L3
    if s > 1.0:
        if s > 1.0 + _ELBOW_EPS:
            return None if best_only else []
        s = 1.0
    elif s < -1.0:
        if s < -1.0 - _ELBOW_EPS:
            return None if best_only else []
        s = -1.0
    asn = math.asin(s)
    elbows = (PHI + asn, PHI + _PI - asn)

    ref1, ref2, ref3, ref4, ref5, ref6 = ref
    if limits is None:
        lim = None
    else:
        (lo1, hi1), (lo2, hi2), (lo3, hi3), (lo4, hi4), (lo5, hi5), (lo6, hi6) = limits
        lim = True
    fit = _fit
    best = None
    best_d = math.inf
    found = []
    c1a, s1a = _cos(q1a), _sin(q1a)
    for shoulder in (0, 1):
        if shoulder:
            q1, r, c1, s1 = q1a + _PI, -rproj, -c1a, -s1a
        else:
            q1, r, c1, s1 = q1a, rproj, c1a, s1a
        if lim is None:
            q1 = q1 + _TWO_PI * round((ref1 - q1) / _TWO_PI)
        else:
            q1 = fit(q1, ref1, lo1, hi1)
            if q1 is None:
                continue
        d1 = (q1 - ref1) ** 2
        # M = Rz(-q1) R, columns 0 and 2
        m00 = c1 * r00 + s1 * r10
        m10 = -s1 * r00 + c1 * r10
        m20 = r20
        m02 = c1 * r02 + s1 * r12
        m12 = -s1 * r02 + c1 * r12
        m22 = r22
        for q3 in elbows:
            if lim is None:
                q3 = q3 + _TWO_PI * round((ref3 - q3) / _TWO_PI)
            else:
                q3 = fit(q3, ref3, lo3, hi3)
                if q3 is None:
                    continue
            delta = q3 + _GAMMA
            A = L2 - L3 * _cos(delta)
            B = L3 * _sin(delta)
            q2 = _atan2(A * r - B * h, B * r + A * h)
            if lim is None:
                q2 = q2 + _TWO_PI * round((ref2 - q2) / _TWO_PI)
            else:
                q2 = fit(q2, ref2, lo2, hi2)
                if q2 is None:
                    continue
            d123 = d1 + (q2 - ref2) ** 2 + (q3 - ref3) ** 2
            if best_only and d123 >= best_d:
                continue
            # N = Ry(q2 - q3) Rx(pi) Rz(-q1) R = Rz(q4) Ry(-q5) Rz(q6)
            th = q2 - q3
            ct, st = _cos(th), _sin(th)
            n00 = ct * m00 - st * m20
            n10 = -m10
            n20 = -st * m00 - ct * m20
            n02 = ct * m02 - st * m22
            n12 = -m12
            n22 = -st * m02 - ct * m22
            sq = math.hypot(n02, n12)
            if sq < _WRIST_EPS:
                wrists = ((ref4, 0.0 if n22 > 0.0 else _PI),)
            else:
                a4 = _atan2(n12, n02)
                beta = _atan2(sq, n22)
                wrists = ((a4, beta), (a4 + _PI, -beta))
            for q4, beta in wrists:
                q5 = -beta
                if lim is None:
                    q5 = q5 + _TWO_PI * round((ref5 - q5) / _TWO_PI)
                else:
                    q5 = fit(q5, ref5, lo5, hi5)
                    if q5 is None:
                        continue
                c4, s4 = _cos(q4), _sin(q4)
                cb, sb = _cos(beta), _sin(beta)
                # Rz(q6) = Ry(-beta) Rz(-q4) N, first column
                q6 = _atan2(-s4 * n00 + c4 * n10, cb * (c4 * n00 + s4 * n10) - sb * n20)
                if lim is None:
                    q4 = q4 + _TWO_PI * round((ref4 - q4) / _TWO_PI)
                    q6 = q6 + _TWO_PI * round((ref6 - q6) / _TWO_PI)
                else:
                    q4 = fit(q4, ref4, lo4, hi4)
                    if q4 is None:
                        continue
                    q6 = fit(q6, ref6, lo6, hi6)
                    if q6 is None:
                        continue
                dist = d123 + (q4 - ref4) ** 2 + (q5 - ref5) ** 2 + (q6 - ref6) ** 2
                if best_only:
                    if dist < best_d:
                        best_d = dist
                        best = (q1, q2, q3, q4, q5, q6)
                else:
                    found.append((dist, (q1, q2, q3, q4, q5, q6)))
    if best_only:
        return None if best is None else (best_d, best)
    return found


def _flange_target(R: Rot9, p: Vec3, tcp_offset) -> tuple[Rot9, Vec3]:
    off = _offset_parts(tcp_offset)
    if off is None:
        return R, p
    Ro, po = off
    Rf = _mul9t(R, Ro)  # R_t @ R_o.T
    d = _rotv(Rf, po)
    return Rf, (p[0] - d[0], p[1] - d[1], p[2] - d[2])


def _ref6(reference) -> list[float]:
    if reference is None:
        return [0.0] * 6
    ref = _floats(reference)
    if len(ref) < 6:
        raise ValueError("reference needs 6 joint angles")
    return ref[:6]


def _ik_core(R: Rot9, p: Vec3, reference, tcp_offset, limits, best_only: bool):
    R, p = _flange_target(R, p, tcp_offset)
    return _ik_solutions(p[0], p[1], p[2], R, _ref6(reference), limits, best_only)


def ik(pose6: Sequence[float] | np.ndarray,
       reference: Sequence[float] | np.ndarray | None = None,
       tcp_offset: Sequence[float] | np.ndarray | None = None,
       limits: Sequence[Sequence[float]] | None = JOINT_LIMITS) -> np.ndarray | None:
    """Joint angles reaching the TCP pose, nearest (Euclidean) to ``reference``.

    All 8 closed-form branches are enumerated; J1..J6 are moved by multiples of
    2*pi to the value nearest the reference inside ``limits`` (``None`` = no
    limits, wrap only).  Returns None when the pose is out of reach or no branch
    fits the limits.  ``reference`` defaults to all zeros; it also fixes the
    free joint at singularities (q1 on the J1 axis, q4 when q5 = 0).
    """
    x, y, z, r, p, w = _floats(pose6)
    res = _ik_core(_rpy9(r, p, w), (x, y, z), reference, tcp_offset, limits, True)
    return None if res is None else np.array(res[1])


def ik_matrix(T: Sequence[Sequence[float]] | np.ndarray,
              reference: Sequence[float] | np.ndarray | None = None,
              tcp_offset: Sequence[float] | np.ndarray | None = None,
              limits: Sequence[Sequence[float]] | None = JOINT_LIMITS) -> np.ndarray | None:
    """Like :func:`ik` for a 4x4 TCP target transform."""
    R, p = _split4(T)
    res = _ik_core(R, p, reference, tcp_offset, limits, True)
    return None if res is None else np.array(res[1])


def ik_all(pose6: Sequence[float] | np.ndarray,
           reference: Sequence[float] | np.ndarray | None = None,
           tcp_offset: Sequence[float] | np.ndarray | None = None,
           limits: Sequence[Sequence[float]] | None = JOINT_LIMITS) -> list[np.ndarray]:
    """Every closed-form solution (up to 8) that fits the limits, each wrapped
    nearest ``reference``, sorted by distance to it (nearest first)."""
    x, y, z, r, p, w = _floats(pose6)
    found = _ik_core(_rpy9(r, p, w), (x, y, z), reference, tcp_offset, limits, False)
    found.sort(key=lambda item: item[0])
    out: list[tuple[float, ...]] = []
    for _, q in found:  # coincident branches (stretched elbow) appear twice
        if all(max(abs(a - b) for a, b in zip(q, o, strict=True)) > 1e-12 for o in out):
            out.append(q)
    return [np.array(q) for q in out]


# --------------------------------------------------------------------------
# Motion generation (docs/KINEMATICS.md §7)


def trapezoid_duration(distance: float, vmax: float, amax: float) -> float:
    """Time to travel ``|distance|`` from rest to rest with speed ≤ vmax and
    acceleration ≤ amax: d/v + v/a, or 2*sqrt(d/a) when the cruise speed is
    never reached (triangle profile)."""
    return Trapezoid(distance, vmax, amax).duration


@dataclass(frozen=True)
class Trapezoid:
    """Rest-to-rest trapezoidal profile from 0 to ``distance`` (may be negative).

    ``t_acc`` is the acceleration (and deceleration) time, ``t_cruise`` the
    constant-speed time, ``v_peak`` the highest speed reached (≤ vmax).
    """

    distance: float
    vmax: float
    amax: float

    def __post_init__(self) -> None:
        if not (self.vmax > 0.0 and self.amax > 0.0):
            raise ValueError("vmax and amax must be positive")
        if math.isinf(self.vmax) and math.isinf(self.amax):
            raise ValueError("vmax and amax cannot both be infinite")
        d = abs(float(self.distance))
        v, a = float(self.vmax), float(self.amax)
        if d == 0.0:
            vp, ta, tc = 0.0, 0.0, 0.0
        elif d >= v * v / a:
            vp, ta, tc = v, v / a, d / v - v / a
        else:
            vp = _sqrt(a * d)
            ta, tc = vp / a, 0.0
        object.__setattr__(self, "v_peak", vp)
        object.__setattr__(self, "t_acc", ta)
        object.__setattr__(self, "t_cruise", tc)

    v_peak: float = field(init=False, default=0.0)
    t_acc: float = field(init=False, default=0.0)
    t_cruise: float = field(init=False, default=0.0)

    @property
    def duration(self) -> float:
        """Total time, 2*t_acc + t_cruise."""
        return 2.0 * self.t_acc + self.t_cruise

    def _accel(self) -> float:
        return self.v_peak / self.t_acc if self.t_acc > 0.0 else 0.0

    def position(self, t: float) -> float:
        """Position at time t (clamped to [0, duration])."""
        ta, tc, vp = self.t_acc, self.t_cruise, self.v_peak
        sign = -1.0 if self.distance < 0 else 1.0
        if t <= 0.0 or vp == 0.0:
            return 0.0
        T = 2.0 * ta + tc
        if t >= T:
            return float(self.distance)
        a = self._accel()
        if t < ta:
            x = 0.5 * a * t * t
        elif t <= ta + tc:
            x = 0.5 * vp * ta + vp * (t - ta)
        else:
            u = T - t
            x = abs(self.distance) - 0.5 * a * u * u
        return sign * x

    def velocity(self, t: float) -> float:
        """Signed speed at time t (0 outside the motion)."""
        ta, tc, vp = self.t_acc, self.t_cruise, self.v_peak
        T = 2.0 * ta + tc
        if t <= 0.0 or t >= T or vp == 0.0:
            return 0.0
        sign = -1.0 if self.distance < 0 else 1.0
        a = self._accel()
        if t < ta:
            v = a * t
        elif t <= ta + tc:
            v = vp
        else:
            v = a * (T - t)
        return sign * v


def _per_joint(v: float | Sequence[float], n: int) -> list[float]:
    if np.ndim(v) == 0:
        return [float(v)] * n  # type: ignore[arg-type]
    out = _floats(v)  # type: ignore[arg-type]
    if len(out) != n:
        raise ValueError(f"expected {n} limit values, got {len(out)}")
    return out


class _PathMove:
    """A move along one path parameter s(t) in [0, 1], shaped by a single trapezoid with the
    normalised limits v_s, a_s (shared by joint and straight-line moves)."""

    profile: Trapezoid

    def _set_profile(self, v_s: float, a_s: float) -> None:
        # infinite limits: nothing moves (zero distance)
        self.profile = Trapezoid(0.0, 1.0, 1.0) if math.isinf(v_s) else Trapezoid(1.0, v_s, a_s)

    @property
    def duration(self) -> float:
        """Move time (s)."""
        return self.profile.duration

    def fraction(self, t: float) -> float:
        """Path parameter s(t) in [0, 1]."""
        if self.profile.distance == 0.0:
            return 1.0 if t > 0.0 else 0.0
        return self.profile.position(t)


class JointMove(_PathMove):
    """Synchronised joint move (docs/KINEMATICS.md §7 "Joint moves").

    Every joint follows ``q_i(t) = start_i + delta_i * s(t)`` with one shared
    trapezoid s(t) from 0 to 1, normalised limits v_s = min(vmax_i/|delta_i|),
    a_s = min(amax_i/|delta_i|); all joints start and arrive together.
    ``vmax``/``amax`` are rad/s and rad/s², scalars or one per joint; the speed
    is capped at ``speed_cap`` (π rad/s).
    """

    def __init__(self, start: Sequence[float] | np.ndarray, goal: Sequence[float] | np.ndarray,
                 vmax: float | Sequence[float], amax: float | Sequence[float],
                 speed_cap: float = MAX_JOINT_SPEED) -> None:
        self.start = np.array(_floats(start))
        self.goal = np.array(_floats(goal))
        if self.start.shape != self.goal.shape:
            raise ValueError("start and goal need the same number of joints")
        n = self.start.size
        vs = [min(v, speed_cap) for v in _per_joint(vmax, n)]
        acs = _per_joint(amax, n)
        self.delta = self.goal - self.start
        v_s = a_s = math.inf
        for d, v, a in zip(self.delta.tolist(), vs, acs, strict=True):
            if d != 0.0:
                v_s = min(v_s, v / abs(d))
                a_s = min(a_s, a / abs(d))
        self._set_profile(v_s, a_s)

    def at(self, t: float) -> np.ndarray:
        """Joint vector at time t (the goal itself once t >= duration)."""
        if t >= self.duration:
            return self.goal.copy()
        return self.start + self.delta * self.fraction(t)

    def velocity(self, t: float) -> np.ndarray:
        """Joint velocities at time t (rad/s)."""
        return self.delta * self.profile.velocity(t)


class CartesianLine:
    """Straight line between two poses: linear position, slerp orientation."""

    def __init__(self, start_pose: Sequence[float] | np.ndarray,
                 goal_pose: Sequence[float] | np.ndarray) -> None:
        a = _floats(start_pose)
        b = _floats(goal_pose)
        self.p0 = a[:3]
        self.p1 = b[:3]
        self._dp = [y - x for x, y in zip(self.p0, self.p1, strict=True)]
        q0 = _quat_of9(_rpy9(a[3], a[4], a[5]))
        q1 = _quat_of9(_rpy9(b[3], b[4], b[5]))
        self._q0, self._q1, self._omega = _slerp_setup(q0, q1)

    @property
    def length(self) -> float:
        """Translation distance (mm)."""
        return _sqrt(sum(d * d for d in self._dp))

    @property
    def angle(self) -> float:
        """Rotation angle between the end orientations (rad, ≤ π)."""
        return 2.0 * self._omega

    def _at(self, s: float) -> tuple[Rot9, Vec3]:
        s = 0.0 if s < 0.0 else (1.0 if s > 1.0 else float(s))
        p = tuple(x + d * s for x, d in zip(self.p0, self._dp, strict=True))
        return _rot9_of_quat(_slerp_eval(self._q0, self._q1, self._omega, s)), p  # type: ignore

    def pose_at(self, s: float) -> np.ndarray:
        """Pose at path fraction s in [0, 1] (clamped)."""
        R, p = self._at(s)
        return np.array((*p, *_rpy_of9(R)))

    def matrix_at(self, s: float) -> np.ndarray:
        """4x4 transform at path fraction s in [0, 1] (clamped)."""
        R, p = self._at(s)
        return _mat4(R, p)

    def ik_at(self, s: float, reference: Sequence[float] | np.ndarray,
              tcp_offset: Sequence[float] | np.ndarray | None = None,
              limits: Sequence[Sequence[float]] | None = JOINT_LIMITS) -> np.ndarray | None:
        """IK of the pose at fraction s seeded with ``reference`` (the previous
        tick's joints), or None when there is no solution."""
        R, p = self._at(s)
        res = _ik_core(R, p, reference, tcp_offset, limits, True)
        return None if res is None else np.array(res[1])


class LineMove(_PathMove):
    """Timed straight-line Cartesian move (docs/KINEMATICS.md §7).

    One trapezoidal path parameter s(t): cruise at ``speed`` mm/s (capped at
    ``max_speed``) with ``acc`` mm/s²; the rotation is limited to
    ``max_ang_speed`` rad/s and ``max_ang_acc`` rad/s², so a rotation-dominated
    move takes longer.
    """

    def __init__(self, start_pose: Sequence[float] | np.ndarray,
                 goal_pose: Sequence[float] | np.ndarray, speed: float, acc: float,
                 max_speed: float = MAX_TCP_SPEED, max_ang_speed: float = MAX_JOINT_SPEED,
                 max_ang_acc: float = MAX_JOINT_ACC) -> None:
        self.line = CartesianLine(start_pose, goal_pose)
        v = min(float(speed), max_speed)
        L, th = self.line.length, self.line.angle
        v_s = a_s = math.inf
        if L > 0.0:
            v_s, a_s = v / L, float(acc) / L
        if th > 0.0:
            v_s, a_s = min(v_s, max_ang_speed / th), min(a_s, max_ang_acc / th)
        self._set_profile(v_s, a_s)

    def pose_at_time(self, t: float) -> np.ndarray:
        """TCP pose at time t."""
        return self.line.pose_at(self.fraction(t))


class Circle(NamedTuple):
    """The circle through three points: centre, radius, and the in-plane unit axes
    u (centre towards the first point) and v (90 degrees on, towards the second)."""

    center: np.ndarray
    radius: float
    u: np.ndarray
    v: np.ndarray

    def angle_of(self, p: Sequence[float]) -> float:
        """Angle of p around the circle from the first point, in [0, 2*pi)."""
        d = np.asarray(p, float) - self.center
        t = math.atan2(float(np.dot(d, self.v)), float(np.dot(d, self.u)))
        return t if t >= 0 else t + _TWO_PI

    def point(self, angle: float) -> np.ndarray:
        return self.center + self.radius * (math.cos(angle) * self.u + math.sin(angle) * self.v)


def circle_through(p0: Sequence[float], p1: Sequence[float], p2: Sequence[float]) -> Circle | None:
    """The circle through p0, p1, p2 (mm), or None when they are (nearly) on one line."""
    p0 = np.asarray(p0, float)
    a = np.asarray(p1, float) - p0
    b = np.asarray(p2, float) - p0
    c = np.cross(a, b)
    cn = float(np.linalg.norm(c))
    if cn < 1e-6 * max(1.0, float(np.linalg.norm(a) * np.linalg.norm(b))):
        return None
    # circumcentre: p0 + (|a|^2 (b x c) + |b|^2 (c x a)) / (2 |c|^2)
    center = p0 + (np.dot(a, a) * np.cross(b, c) + np.dot(b, b) * np.cross(c, a)) / (2.0 * cn * cn)
    radius = float(np.linalg.norm(p0 - center))
    u = (p0 - center) / radius
    return Circle(center, radius, u, np.cross(c / cn, u))


def arc_percent(p0: Sequence[float], p1: Sequence[float], p2: Sequence[float]) -> float | None:
    """Percentage of the full circle through p0, p1, p2 that goes from p0 via p1 to p2
    (None when the points are collinear)."""
    circle = circle_through(p0, p1, p2)
    return None if circle is None else circle.angle_of(p2) / _TWO_PI * 100.0
