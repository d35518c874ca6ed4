"""Many ticks at once: the planner's per-tick FK and IK evaluated with numpy over a whole stretch.

The simulator moves a line tick by tick, each tick's IK seeded with the previous tick's
joints (docs/KINEMATICS.md §7). :func:`ik_path` gives the same joints for a run of ticks in
one go: the same closed-form branches and the same "nearest to the reference, inside the
limits" choice as :func:`.arm.ik`, with the reference of tick k the answer of tick k-1. It
answers only the ticks it can prove equal to the sequential answer (any singular or
unreachable tick ends the run; the caller goes on tick by tick from there), so results
differ from the scalar functions by float rounding only (numpy's sin/atan2 against libm's).

Rotations are arrays of row-major 9-columns ``(N, 9)``, positions ``(N, 3)``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .arm import (
    _2L2L3,
    _ELBOW_EPS,
    _GAMMA,
    _L2SQ_L3SQ,
    _LIMIT_TOL,
    _SHOULDER_EPS,
    _WRIST_EPS,
    D1,
    D6,
    L2,
    L3,
    PHI,
    _flange_of,
    _offset_parts,
    _wrist_of,
)
from .profiles import CartesianLine, Trapezoid
from .rotations import _mul9, _mul9t, _rotv

_PI = math.pi
_TWO_PI = 2.0 * math.pi
_SETTLE_ROUNDS = 6  # reference refinements before ik_path gives up on the rest of a run

# the closed-form branches: axes 1, 2, 3 of an (N, 2, 2, 2) array are the shoulder, the elbow
# and the wrist, so its (N, 8) flattening is the order arm._ik_solutions tries them in
_FLIP = np.array([False, True])
_SHOULDER = _FLIP[:, None, None]
_ELBOW = _FLIP[None, :, None]
_WRIST = _FLIP[None, None, :]


def positions(profile: Trapezoid, t: np.ndarray) -> np.ndarray:
    """Trapezoid.position at every time in `t` (the same piecewise formulas)."""
    ta, tc, vp = profile.t_acc, profile.t_cruise, profile.v_peak
    if vp == 0.0:
        return np.zeros_like(t)
    sign = -1.0 if profile.distance < 0 else 1.0
    T = 2.0 * ta + tc
    a = profile._accel()
    u = T - t
    x = np.where(t < ta, 0.5 * a * t * t,
                 np.where(t <= ta + tc, 0.5 * vp * ta + vp * (t - ta), abs(profile.distance) - 0.5 * a * u * u))
    return np.where(t <= 0.0, 0.0, np.where(t >= T, float(profile.distance), sign * x))


def line_frames(line: CartesianLine, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """CartesianLine._at for every fraction in `s`: rotations (N, 9) and positions (N, 3)."""
    s = np.clip(s, 0.0, 1.0)
    p = np.stack([x + d * s for x, d in zip(line.p0, line._dp, strict=True)], axis=1)
    q0, q1, omega = line._q0, line._q1, line._omega
    if omega < 1e-9:
        w0, w1 = 1.0 - s, s
    else:
        so = math.sin(omega)
        w0, w1 = np.sin((1.0 - s) * omega) / so, np.sin(s * omega) / so
    w, x, y, z = (w0 * a + w1 * b for a, b in zip(q0, q1, strict=True))
    n = np.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    n = w * w + x * x + y * y + z * z
    k = 2.0 / n
    xx, yy, zz = k * x * x, k * y * y, k * z * z
    xy, xz, yz = k * x * y, k * x * z, k * y * z
    wx, wy, wz = k * w * x, k * w * y, k * w * z
    R = np.stack((1.0 - yy - zz, xy - wz, xz + wy,
                  xy + wz, 1.0 - xx - zz, yz - wx,
                  xz - wy, yz + wx, 1.0 - xx - yy), axis=1)
    return R, p


def flange_targets(R: np.ndarray, p: np.ndarray, tcp_offset) -> tuple[np.ndarray, np.ndarray]:
    """Where the flange must be for the TCP at (R, p): arm._flange_target, row by row."""
    off = _offset_parts(tcp_offset)
    if off is None:
        return R, p
    Ro, po = off
    Rf = np.stack(_mul9t(R.T, Ro), axis=1)  # the rotations' columns: each row's R @ R_o.T
    return Rf, p - np.stack(_rotv(Rf.T, po), axis=1)


def fk_many(q: np.ndarray, tcp_offset=None) -> tuple[np.ndarray, np.ndarray]:
    """The TCP rotation (N, 9) and position (N, 3) of every joint row in `q` (N, 6): arm.fk."""
    q1, q2, q3, q4, q5, q6 = q.T
    b = q3 - q2
    R, p = _flange_of(np.cos(q1), np.sin(q1), np.cos(b), np.sin(b), np.cos(q2), np.sin(q2),
                      np.cos(q4), np.sin(q4), np.cos(q5), np.sin(q5), np.cos(q6), np.sin(q6))
    R, p = np.stack(R, axis=1), np.stack(p, axis=1)
    off = _offset_parts(tcp_offset)
    if off is not None:
        Ro, po = off
        p = p + np.stack(_rotv(R.T, po), axis=1)
        R = np.stack(_mul9(R.T, Ro), axis=1)
    return R, p


def poses(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    """(x, y, z, roll, pitch, yaw) rows of (R, p): rotations._rpy_of9 row by row."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = R.T
    cp = np.hypot(r00, r10)
    pitch = np.arctan2(-r20, cp)
    roll = np.arctan2(r21, r22)
    sp, cr, sr = np.sin(pitch), np.cos(roll), np.sin(roll)
    m00 = cp * r00 + sp * (sr * r01 + cr * r02)
    m10 = cp * r10 + sp * (sr * r11 + cr * r12)
    yaw = np.arctan2(m10, m00)
    lock = cp < 1e-12  # gimbal lock: only yaw -/+ roll is defined (rotations._rpy_of9)
    if lock.any():
        roll = np.where(lock, 0.0, roll)
        pitch = np.where(lock, np.copysign(0.5 * _PI, -r20), pitch)
        yaw = np.where(lock, np.arctan2(-r01, r11), yaw)
    return np.column_stack((p, roll, pitch, yaw))


def _fit(q: np.ndarray, ref: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """arm._fit elementwise: (value, fits)."""
    c = q + _TWO_PI * np.round((np.minimum(np.maximum(ref, lo), hi) - q) / _TWO_PI)
    c = np.where(c > hi + _LIMIT_TOL, c - _TWO_PI, np.where(c < lo - _LIMIT_TOL, c + _TWO_PI, c))
    ok = (c <= hi + _LIMIT_TOL) & (c >= lo - _LIMIT_TOL)
    return np.minimum(np.maximum(c, lo), hi), ok


class _Branches:
    """The closed-form IK of N flange targets, every branch, before the wrap to the limits:
    `q` (N, 8, 6).

    arm._ik_solutions takes q2 and the wrist from the wrapped q1/q3 (q + 2 pi k); taking
    them from the unwrapped values differs by rounding only, and leaves the reference
    (which only picks k and the branch) out of every sine and arctangent."""

    def __init__(self, R: np.ndarray, p: np.ndarray):
        def col(i: int) -> np.ndarray:
            return R[:, i, None, None, None]

        r00, r02, r10, r12, r20, r22 = col(0), col(2), col(3), col(5), col(6), col(8)
        wx = p[:, 0] - D6 * R[:, 2]
        wy = p[:, 1] - D6 * R[:, 5]
        wz = p[:, 2] - D6 * R[:, 8]
        h1 = wz - D1
        rho = np.hypot(wx, wy)
        s = (rho * rho + h1 * h1 - _L2SQ_L3SQ) / _2L2L3
        asn = np.arcsin(np.clip(s, -1.0, 1.0))[:, None, None, None]
        q1a = np.arctan2(wy, wx)[:, None, None, None]
        h = h1[:, None, None, None]
        c1a, s1a = np.cos(q1a), np.sin(q1a)
        q1 = np.where(_SHOULDER, q1a + _PI, q1a)
        r = np.where(_SHOULDER, -rho[:, None, None, None], rho[:, None, None, None])
        c1 = np.where(_SHOULDER, -c1a, c1a)
        s1 = np.where(_SHOULDER, -s1a, s1a)
        m00 = c1 * r00 + s1 * r10
        m10 = -s1 * r00 + c1 * r10
        m02 = c1 * r02 + s1 * r12
        m12 = -s1 * r02 + c1 * r12
        q3 = np.where(_ELBOW, PHI + _PI - asn, PHI + asn)
        delta = q3 + _GAMMA
        A = L2 - L3 * np.cos(delta)
        B = L3 * np.sin(delta)
        q2 = np.arctan2(A * r - B * h, B * r + A * h)
        th = q2 - q3
        n00, n10, n20, n02, n12, n22 = _wrist_of(np.cos(th), np.sin(th), m00, m10, r20, m02, m12, r22)
        sq = np.hypot(n02, n12)
        a4 = np.arctan2(n12, n02)
        beta = np.arctan2(sq, n22)
        q4 = np.where(_WRIST, a4 + _PI, a4)
        beta = np.where(_WRIST, -beta, beta)
        c4, s4 = np.cos(q4), np.sin(q4)
        cb, sb = np.cos(beta), np.sin(beta)
        q6 = np.arctan2(-s4 * n00 + c4 * n10, cb * (c4 * n00 + s4 * n10) - sb * n20)
        shape = (len(p), 2, 2, 2)
        self.q = np.stack([np.broadcast_to(v, shape).reshape(len(p), 8) for v in (q1, q2, q3, q4, -beta, q6)],
                          axis=2)
        # ticks answered tick by tick instead: on the J1 axis (q1 free), out of reach, a singular wrist
        self.bad = ((rho < _SHOULDER_EPS) | (s > 1.0 + _ELBOW_EPS) | (s < -1.0 - _ELBOW_EPS)
                    | (sq < _WRIST_EPS).reshape(len(p), -1).any(axis=1))

    def best(self, ref: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """For the first len(ref) ticks, the branch nearest `ref` (rows of 6) inside the limits:
        (joints (n, 6), whether there is one (n,), which branch (n,))."""
        r = ref[:, None, :]
        n = len(ref)
        q, ok = _fit(self.q[:n], r, lo, hi)
        ok = ok.all(axis=2)
        d = (q - r) ** 2
        dist = np.where(ok, d[..., 0] + d[..., 1] + d[..., 2] + d[..., 3] + d[..., 4] + d[..., 5], np.inf)
        pick = np.argmin(dist, axis=1)
        return q[np.arange(n), pick], ok.any(axis=1) & ~self.bad[:n], pick

    def guess(self, branch: int, ref: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
        """Every tick on one branch, wrapped near `ref` (6,): what a smooth run is likely to be."""
        return _fit(self.q[:, branch], ref[None, :], lo, hi)[0]


def ik_path(R: np.ndarray, p: np.ndarray, start: Sequence[float], tcp_offset, limits) -> np.ndarray:
    """Joints for TCP targets (R, p) reached one after another from `start`, each the IK answer
    nearest the one before (as arm.ik with that reference and `limits`): the rows for the
    longest leading run of ticks that is answered exactly so (possibly none)."""
    n = len(p)
    if n == 0:
        return np.zeros((0, 6))
    branches = _Branches(*flange_targets(R, p, tcp_offset))
    lo, hi = np.array(limits, dtype=float).T
    q0 = np.asarray(start, dtype=float)[None, :]
    # a first guess: the branch tick 0 takes, all along; then each round seeds every tick with
    # the answer before it in the last round, until the answers stop changing
    first = branches.best(q0, lo, hi)[2]
    prev = branches.guess(int(first[0]), q0[0], lo, hi)
    for round_ in range(_SETTLE_ROUNDS):
        q, found, _ = branches.best(np.concatenate((q0, prev[:-1]), axis=0), lo, hi)
        stop = n if found.all() else int(np.argmin(found))  # the first tick without an answer
        same = (q == prev).all(axis=1)
        agree = n if same.all() else int(np.argmin(same))
        # each of ticks 0..agree was seeded with the true answer of the tick before it
        good = min(agree + 1, stop)
        if good == stop or round_ == _SETTLE_ROUNDS - 1:
            return q[:good]
        prev = q
    raise AssertionError("not reached: the last round returns")
