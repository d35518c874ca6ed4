"""The Lite 6 arm: DH geometry, joint and speed limits, forward and closed-form inverse kinematics.

Pure functions, no I/O.  Lengths are millimetres, angles radians; poses as in
:mod:`.rotations`.  The reference for every formula is docs/KINEMATICS.md
(DH table §2, TCP offset §3, closed-form IK §6).  The hot paths (:func:`fk`,
:func:`ik`) are written with :mod:`math` on plain floats; numpy only hands
back arrays.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING as _TYPE_CHECKING

if _TYPE_CHECKING:  # numpy is imported where an array is made: plain floats need none
    import numpy as np

from ..protocol import units as _units
from .rotations import Rot9, Vec3, _floats, _mat4, _mul9, _mul9t, _rotv, _rpy9, _rpy_of9, _split4

_sin = math.sin
_cos = math.cos
_atan2 = math.atan2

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
    b = q3 - q2
    return _flange_of(_cos(q1), _sin(q1), _cos(b), _sin(b), _cos(q2), _sin(q2),
                     _cos(q4), _sin(q4), _cos(q5), _sin(q5), _cos(q6), _sin(q6))


def _flange_of(c1, s1, cb, sb, c2, s2, c4, s4, c5, s5, c6, s6):
    """_fk_flange from the joints' cosines and sines (b = q3 - q2): plain arithmetic, so the
    same formulas serve floats and numpy arrays of many ticks (kinematics.batch)."""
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
    import numpy as np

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
    import numpy as np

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


# no limits: _fit then only wraps to the value nearest ref (the clamps and bounds never bite)
_UNBOUNDED = (-math.inf, math.inf)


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
    import numpy as np

    q = _floats(joints)
    ref = [0.0] * len(q) if reference is None else _floats(reference)
    out = []
    for i, v in enumerate(q):
        lo, hi = _UNBOUNDED if limits is None else limits[i]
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
    # each joint is None once _fit finds no value inside its limits (that branch is skipped)
    q1: float | None
    q2: float | None
    q3: float | None
    q4: float | None
    q5: float | None
    q6: float | None
    wrists: tuple[tuple[float, float], ...]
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
    (lo1, hi1), (lo2, hi2), (lo3, hi3), (lo4, hi4), (lo5, hi5), (lo6, hi6) = (
        (_UNBOUNDED,) * 6 if limits is None else limits)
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
            q3 = fit(q3, ref3, lo3, hi3)
            if q3 is None:
                continue
            delta = q3 + _GAMMA
            A = L2 - L3 * _cos(delta)
            B = L3 * _sin(delta)
            q2 = _atan2(A * r - B * h, B * r + A * h)
            q2 = fit(q2, ref2, lo2, hi2)
            if q2 is None:
                continue
            d123 = d1 + (q2 - ref2) ** 2 + (q3 - ref3) ** 2
            if best_only and d123 >= best_d:
                continue
            # N = Ry(q2 - q3) Rx(pi) Rz(-q1) R = Rz(q4) Ry(-q5) Rz(q6)
            th = q2 - q3
            n00, n10, n20, n02, n12, n22 = _wrist_of(_cos(th), _sin(th), m00, m10, m20, m02, m12, m22)
            sq = math.hypot(n02, n12)
            if sq < _WRIST_EPS:
                wrists = ((ref4, 0.0 if n22 > 0.0 else _PI),)
            else:
                a4 = _atan2(n12, n02)
                beta = _atan2(sq, n22)
                wrists = ((a4, beta), (a4 + _PI, -beta))
            for q4, beta in wrists:
                q5 = -beta
                q5 = fit(q5, ref5, lo5, hi5)
                if q5 is None:
                    continue
                c4, s4 = _cos(q4), _sin(q4)
                cb, sb = _cos(beta), _sin(beta)
                # Rz(q6) = Ry(-beta) Rz(-q4) N, first column
                q6 = _atan2(-s4 * n00 + c4 * n10, cb * (c4 * n00 + s4 * n10) - sb * n20)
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


def _wrist_of(ct, st, m00, m10, m20, m02, m12, m22):
    """Columns 0 and 2 of N = Ry(q2 - q3) Rx(pi) M (ct, st: cos and sin of q2 - q3; M's columns 0
    and 2 given): the wrist's rotation Rz(q4) Ry(-q5) Rz(q6). Floats or arrays alike."""
    return (ct * m00 - st * m20, -m10, -st * m00 - ct * m20,
            ct * m02 - st * m22, -m12, -st * m02 - ct * m22)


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
    import numpy as np

    x, y, z, r, p, w = _floats(pose6)
    res = _ik_core(_rpy9(r, p, w), (x, y, z), reference, tcp_offset, limits, True)
    return None if res is None else np.array(res[1])


def ik_matrix(T: Sequence[Sequence[float]] | np.ndarray,
              reference: Sequence[float] | np.ndarray | None = None,
              tcp_offset: Sequence[float] | np.ndarray | None = None,
              limits: Sequence[Sequence[float]] | None = JOINT_LIMITS) -> np.ndarray | None:
    """Like :func:`ik` for a 4x4 TCP target transform."""
    import numpy as np

    R, p = _split4(T)
    res = _ik_core(R, p, reference, tcp_offset, limits, True)
    return None if res is None else np.array(res[1])


def ik_all(pose6: Sequence[float] | np.ndarray,
           reference: Sequence[float] | np.ndarray | None = None,
           tcp_offset: Sequence[float] | np.ndarray | None = None,
           limits: Sequence[Sequence[float]] | None = JOINT_LIMITS) -> list[np.ndarray]:
    """Every closed-form solution (up to 8) that fits the limits, each wrapped
    nearest ``reference``, sorted by distance to it (nearest first)."""
    import numpy as np

    x, y, z, r, p, w = _floats(pose6)
    found = _ik_core(_rpy9(r, p, w), (x, y, z), reference, tcp_offset, limits, False)
    found.sort(key=lambda item: item[0])
    out: list[tuple[float, ...]] = []
    for _, q in found:  # coincident branches (stretched elbow) appear twice
        if all(max(abs(a - b) for a, b in zip(q, o, strict=True)) > 1e-12 for o in out):
            out.append(q)
    return [np.array(q) for q in out]

