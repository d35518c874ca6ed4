"""Three-point circle geometry for arcs and circles (MOVE_CIRCLE, docs/PROTOCOL.md §6.3).

Plain :mod:`math` on 3-tuples, no numpy: the client works out `move arc`'s
percentage with it, and importing this module must stay cheap
(tests/kinematics/test_geometry.py checks that numpy is not loaded).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

Vec3 = tuple[float, float, float]

_TWO_PI = 2.0 * math.pi


def _sub(a: Sequence[float], b: Sequence[float]) -> Vec3:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _dot(a: Sequence[float], b: Sequence[float]) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a: Sequence[float], b: Sequence[float]) -> Vec3:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _norm(a: Sequence[float]) -> float:
    return math.sqrt(_dot(a, a))


class Circle(NamedTuple):
    """The circle through three points: centre, radius, and the in-plane unit axes
    u (centre towards the first point) and v (90 degrees on, towards the second)."""

    center: Vec3
    radius: float
    u: Vec3
    v: Vec3

    def angle_of(self, p: Sequence[float]) -> float:
        """Angle of p around the circle from the first point, in [0, 2*pi)."""
        d = _sub(p, self.center)
        t = math.atan2(_dot(d, self.v), _dot(d, self.u))
        return t if t >= 0 else t + _TWO_PI

    def point(self, angle: float) -> Vec3:
        """The point at `angle` from the first point, towards the second."""
        c, s, r = math.cos(angle), math.sin(angle), self.radius
        u, v, o = self.u, self.v, self.center
        return (o[0] + r * (c * u[0] + s * v[0]), o[1] + r * (c * u[1] + s * v[1]),
                o[2] + r * (c * u[2] + s * v[2]))


def circle_through(p0: Sequence[float], p1: Sequence[float], p2: Sequence[float]) -> Circle | None:
    """The circle through p0, p1, p2 (mm), or None when they are (nearly) on one line."""
    p0 = (float(p0[0]), float(p0[1]), float(p0[2]))
    a = _sub(p1, p0)
    b = _sub(p2, p0)
    c = _cross(a, b)
    cn = _norm(c)
    if cn < 1e-6 * max(1.0, _norm(a) * _norm(b)):
        return None
    # circumcentre: p0 + (|a|^2 (b x c) + |b|^2 (c x a)) / (2 |c|^2)
    aa, bb, k = _dot(a, a), _dot(b, b), 2.0 * cn * cn
    bc, ca = _cross(b, c), _cross(c, a)
    center = tuple(p0[i] + (aa * bc[i] + bb * ca[i]) / k for i in range(3))
    d = _sub(p0, center)
    radius = _norm(d)
    u = (d[0] / radius, d[1] / radius, d[2] / radius)
    w = (c[0] / cn, c[1] / cn, c[2] / cn)
    return Circle(center, radius, u, _cross(w, u))  # type: ignore[arg-type]


def arc_percent(p0: Sequence[float], p1: Sequence[float], p2: Sequence[float]) -> float | None:
    """Percentage of the full circle through p0, p1, p2 that goes from p0 via p1 to p2
    (None when the points are collinear)."""
    circle = circle_through(p0, p1, p2)
    return None if circle is None else circle.angle_of(p2) / _TWO_PI * 100.0


def rotate_rpy(rpy: Sequence[float], v: Sequence[float]) -> Vec3:
    """v turned by R = Rz(yaw) Ry(pitch) Rx(roll) (docs/KINEMATICS.md §1): a tool-frame offset
    in the base frame."""
    cr, sr = math.cos(rpy[0]), math.sin(rpy[0])
    cp, sp = math.cos(rpy[1]), math.sin(rpy[1])
    cy, sy = math.cos(rpy[2]), math.sin(rpy[2])
    x, y, z = v[0], v[1], v[2]
    return (cy * cp * x + (cy * sp * sr - sy * cr) * y + (cy * sp * cr + sy * sr) * z,
            sy * cp * x + (sy * sp * sr + cy * cr) * y + (sy * sp * cr - cy * sr) * z,
            -sp * x + cp * sr * y + cp * cr * z)



def compose_tool(start: Sequence[float], delta: Sequence[float]) -> list[float]:
    """The pose (mm, rad) a tool-frame displacement `delta` leads to from `start`: the transform
    T(start) T(delta), as the controller moves in the tool frame (docs/KINEMATICS.md §1). Pure
    Python, so the checks that need it stay off numpy."""
    rpy = start[3:6]
    x, y, z = (s + d for s, d in zip(start[:3], rotate_rpy(rpy, delta[:3])))
    # the columns of R(start) R(delta): R(start) applied to each column of R(delta)
    c0, c1, c2 = (rotate_rpy(rpy, rotate_rpy(delta[3:6], e)) for e in ((1, 0, 0), (0, 1, 0), (0, 0, 1)))
    (r00, r10, r20), (r01, r11, r21), r22 = c0, c1, c2[2]
    cp = math.hypot(r00, r10)
    if cp < 1e-12:  # gimbal lock: only yaw -/+ roll is defined
        return [x, y, z, 0.0, math.copysign(math.pi / 2, -r20), math.atan2(-r01, r11)]
    return [x, y, z, math.atan2(r21, r22), math.atan2(-r20, cp), math.atan2(r10, r00)]

def arc_points(circle: Circle, sweep: float, step: float = math.radians(2.0)) -> list[Vec3]:
    """Points along `circle` from its first point through `sweep` radians, at most `step` apart
    (and the end): enough to tell whether the whole arc stays inside a box."""
    n = max(1, math.ceil(abs(sweep) / step))
    return [circle.point(sweep * i / n) for i in range(n + 1)]
