"""Rotation algebra: roll/pitch/yaw, rotation vectors, quaternions, poses as 4x4 transforms.

A *pose* is ``(x, y, z, roll, pitch, yaw)`` (mm, rad) with
``R = Rz(yaw) @ Ry(pitch) @ Rx(roll)`` (docs/KINEMATICS.md §1).  The public
functions take and return numpy arrays; internally a rotation is a row-major
9-tuple and a translation a 3-tuple, so the hot paths in :mod:`.arm` and
:mod:`.profiles` run on plain floats.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING as _TYPE_CHECKING

if _TYPE_CHECKING:  # numpy is imported where an array is made: plain floats need none
    import numpy as np

_HALF_PI = 0.5 * math.pi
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
    tolist = getattr(v, "tolist", None)  # an ndarray, without importing numpy to ask
    if tolist is not None:
        return tolist()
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
    b0, b1, b2, b3, b4, b5, b6, b7, b8 = b
    return _mul9(a, (b0, b3, b6, b1, b4, b7, b2, b5, b8))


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
    import numpy as np

    a = np.asarray(R, dtype=float)
    if a.shape != (3, 3):
        raise ValueError(f"expected a 3x3 rotation matrix, got shape {a.shape}")
    return tuple(a.ravel().tolist())  # type: ignore[return-value]


def _mat3(R: Sequence[float]) -> np.ndarray:
    import numpy as np

    return np.array(R, dtype=float).reshape(3, 3)


def _mat4(R: Sequence[float], p: Sequence[float]) -> np.ndarray:
    import numpy as np

    T = np.eye(4)
    T[:3, :3] = np.array(R, dtype=float).reshape(3, 3)
    T[:3, 3] = p
    return T


def _split4(T: Sequence[Sequence[float]] | np.ndarray) -> tuple[Rot9, Vec3]:
    import numpy as np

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
    import numpy as np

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
    import numpy as np

    R, p = _split4(T)
    return np.array((*p, *_rpy_of9(R)))

