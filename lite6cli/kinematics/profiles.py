"""Motion profiles for the planner: trapezoids, synchronised joint moves, straight lines.

Rest-to-rest profiles evaluated at any time (docs/KINEMATICS.md §7): the simulator samples them on
its control tick, the recipe estimator only asks for durations.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING as _TYPE_CHECKING

if _TYPE_CHECKING:  # numpy is imported where an array is made: plain floats need none
    import numpy as np

from ..records import Record
from .arm import JOINT_LIMITS, MAX_JOINT_ACC, MAX_JOINT_SPEED, MAX_TCP_SPEED, _ik_core
from .rotations import (
    Rot9,
    Vec3,
    _floats,
    _mat4,
    _quat_of9,
    _rot9_of_quat,
    _rpy9,
    _rpy_of9,
    _slerp_eval,
    _slerp_setup,
)

_sqrt = math.sqrt

# --------------------------------------------------------------------------
# Motion generation (docs/KINEMATICS.md §7)


def trapezoid_duration(distance: float, vmax: float, amax: float) -> float:
    """Time to travel ``|distance|`` from rest to rest with speed ≤ vmax and
    acceleration ≤ amax: d/v + v/a, or 2*sqrt(d/a) when the cruise speed is
    never reached (triangle profile)."""
    return Trapezoid(distance, vmax, amax).duration


class Trapezoid(Record):
    """Rest-to-rest trapezoidal profile from 0 to ``distance`` (may be negative).

    ``t_acc`` is the acceleration (and deceleration) time, ``t_cruise`` the
    constant-speed time, ``v_peak`` the highest speed reached (≤ vmax). A value
    (records.Record: the keep-out check of a one-off move loads this module, and a
    dataclass would cost it the dataclasses import).
    """

    __slots__ = ("distance", "vmax", "amax", "v_peak", "t_acc", "t_cruise")

    def __init__(self, distance: float, vmax: float, amax: float) -> None:
        if not (vmax > 0.0 and amax > 0.0):
            raise ValueError("vmax and amax must be positive")
        if math.isinf(vmax) and math.isinf(amax):
            raise ValueError("vmax and amax cannot both be infinite")
        self.distance, self.vmax, self.amax = distance, vmax, amax
        d = abs(float(distance))
        v, a = float(vmax), float(amax)
        if d == 0.0:
            vp, ta, tc = 0.0, 0.0, 0.0
        elif d >= v * v / a:
            vp, ta, tc = v, v / a, d / v - v / a
        else:
            vp = _sqrt(a * d)
            ta, tc = vp / a, 0.0
        self.v_peak, self.t_acc, self.t_cruise = vp, ta, tc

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
    import numpy as np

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
        import numpy as np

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
        import numpy as np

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
        import numpy as np

        q = self.joints_at(s, reference, tcp_offset, limits)
        return None if q is None else np.array(q)

    def joints_at(self, s: float, reference: Sequence[float] | np.ndarray,
                  tcp_offset: Sequence[float] | np.ndarray | None = None,
                  limits: Sequence[Sequence[float]] | None = JOINT_LIMITS) -> list[float] | None:
        """ik_at as plain floats (no numpy import)."""
        R, p = self._at(s)
        res = _ik_core(R, p, reference, tcp_offset, limits, True)
        return None if res is None else list(res[1])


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

