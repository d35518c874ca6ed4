"""Distances between capsules and solids, many at once: what the keep-out check is made of.

A solid is a box (centre, size, a turn about z), an upright cylinder (centre of its base,
radius, height) or a sphere. Each has a signed distance function (negative inside), which is
convex for a convex solid; so along a segment the distance is a convex function of the segment
parameter and a golden-section search finds its minimum to within `_T_TOL` of the segment's
length (docs/KINEMATICS.md §8 gives the bound). A pair whose segment midpoint is farther from the
solid than half the segment, its radius and the margin is never searched: most of a scene is far
from most of the arm.

The formulas are written once, on coordinates, for any number kind `m` offers the functions of:
numpy (arrays: many points at once) or :data:`FLOATS` (plain floats: one point, no numpy import,
which costs a one-off command more than its whole check, docs/KINEMATICS.md §8).

Lengths mm, angles rad; no I/O.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from ..records import Record

if TYPE_CHECKING:
    import numpy as np

_GOLD = (math.sqrt(5.0) - 1.0) / 2.0
_ITERATIONS = 30  # the bracket shrinks to 0.618**30 ~ 5e-7 of the segment: under 0.001 mm


class _Floats:
    """numpy's names for what the formulas call, on plain floats."""

    sqrt = staticmethod(math.sqrt)
    hypot = staticmethod(math.hypot)
    abs = staticmethod(abs)
    maximum = staticmethod(max)
    minimum = staticmethod(min)

    @staticmethod
    def where(cond: bool, a: float, b: float) -> float:
        return a if cond else b


#: The number kind of one point at a time (numpy itself is the other).
FLOATS: Any = _Floats()


class Solid(Record):
    """One solid of a scene. kind 'box': `size` (x, y, z) about `center`, turned `yaw` about z;
    'cylinder': `center` the centre of its base, along +z for `height`; 'sphere': `radius` about
    `center`. A value (records.Record: a dataclass would cost a one-off move its import)."""

    __slots__ = ("kind", "center", "size", "radius", "height", "yaw")

    def __init__(self, kind: str, center: tuple[float, float, float],
                 size: tuple[float, float, float] = (0.0, 0.0, 0.0), radius: float = 0.0, height: float = 0.0,
                 yaw: float = 0.0) -> None:
        self.kind, self.center, self.size = kind, center, size
        self.radius, self.height, self.yaw = radius, height, yaw

    def bounding(self) -> tuple[np.ndarray, float]:
        """Centre and radius of a sphere holding the solid."""
        import numpy as np

        c = np.asarray(self.center, dtype=float)
        if self.kind == "box":
            return c, 0.5 * math.sqrt(sum(s * s for s in self.size))
        if self.kind == "cylinder":
            mid = c + np.array([0.0, 0.0, 0.5 * self.height])
            return mid, math.hypot(self.radius, 0.5 * self.height)
        return c, self.radius

    def box(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper corners of an axis-aligned box holding the solid."""
        import numpy as np

        lo, hi = self.extent()
        return np.array(lo), np.array(hi)

    def extent(self) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """box() as plain floats: (lower corner, upper corner)."""
        cx, cy, cz = self.center
        if self.kind == "box":
            ca, sa = abs(math.cos(self.yaw)), abs(math.sin(self.yaw))
            hx, hy, hz = (0.5 * v for v in self.size)
            half = (ca * hx + sa * hy, sa * hx + ca * hy, hz)
        elif self.kind == "cylinder":
            r = self.radius
            return (cx - r, cy - r, cz), (cx + r, cy + r, cz + self.height)
        else:
            half = (self.radius,) * 3
        return (cx - half[0], cy - half[1], cz - half[2]), (cx + half[0], cy + half[1], cz + half[2])

    def top(self) -> float:
        """The highest z of the solid."""
        if self.kind == "box":
            # a box turned about z keeps its z extent
            return self.center[2] + 0.5 * self.size[2]
        if self.kind == "cylinder":
            return self.center[2] + self.height
        return self.center[2] + self.radius

    def distance(self, points: np.ndarray) -> np.ndarray:
        """Signed distance (mm, negative inside) from each point of `points` (..., 3)."""
        import numpy as np

        p = np.asarray(points, dtype=float)
        return self.sdf(p[..., 0], p[..., 1], p[..., 2], np)

    def sdf(self, x: Any, y: Any, z: Any, m: Any = FLOATS) -> Any:
        """Signed distance (mm, negative inside) from the point (x, y, z): floats, or arrays of
        one shape with `m` numpy."""
        cx, cy, cz = self.center
        px, py, pz = x - cx, y - cy, z - cz
        if self.kind == "sphere":
            return m.sqrt(px * px + py * py + pz * pz) - self.radius
        if self.kind == "cylinder":
            radial = m.hypot(px, py) - self.radius
            axial = m.abs(pz - 0.5 * self.height) - 0.5 * self.height
            return m.hypot(m.maximum(radial, 0.0), m.maximum(axial, 0.0)) + m.minimum(m.maximum(radial, axial), 0.0)
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        # into the box's own frame: turn by -yaw about z; then each axis's excess over the half size
        qx = m.abs(c * px + s * py) - 0.5 * self.size[0]
        qy = m.abs(-s * px + c * py) - 0.5 * self.size[1]
        qz = m.abs(pz) - 0.5 * self.size[2]
        ox, oy, oz = m.maximum(qx, 0.0), m.maximum(qy, 0.0), m.maximum(qz, 0.0)
        return m.sqrt(ox * ox + oy * oy + oz * oz) + m.minimum(m.maximum(m.maximum(qx, qy), qz), 0.0)


def nearest_on_segment(solid: Solid, a: tuple[Any, Any, Any], d: tuple[Any, Any, Any],
                       m: Any = FLOATS) -> tuple[Any, Any]:
    """The smallest signed distance from the segment a + t d (t in 0..1) to `solid`, and that t:
    golden-section search over t. The components are floats, or arrays with `m` numpy."""
    ax, ay, az = a
    dx, dy, dz = d

    def f(t: Any) -> Any:
        return solid.sdf(ax + t * dx, ay + t * dy, az + t * dz, m)

    lo = ax * 0.0
    hi = lo + 1.0
    x1 = hi - _GOLD * (hi - lo)
    x2 = lo + _GOLD * (hi - lo)
    f1, f2 = f(x1), f(x2)
    for _ in range(_ITERATIONS):
        left = f1 < f2  # the minimum lies in [lo, x2]; else in [x1, hi]
        hi = m.where(left, x2, hi)
        lo = m.where(left, lo, x1)
        x_new = m.where(left, hi - _GOLD * (hi - lo), lo + _GOLD * (hi - lo))
        f_new = f(x_new)
        x1, x2 = m.where(left, x_new, x2), m.where(left, x1, x_new)
        f1, f2 = m.where(left, f_new, f2), m.where(left, f1, f_new)
    t = 0.5 * (lo + hi)
    best = f(t)
    # the ends themselves: the minimum of a convex function on [0, 1] may sit there
    for end in (0.0, 1.0):
        at = lo * 0.0 + end
        there = f(at)
        closer = there < best
        best, t = m.where(closer, there, best), m.where(closer, at, t)
    return best, t


def segment_distance(solid: Solid, starts: np.ndarray, ends: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Smallest signed distance from each segment (starts[i], ends[i]) to `solid`, and the
    nearest point of each segment (numpy arrays, N at once)."""
    import numpy as np

    a = np.asarray(starts, dtype=float)
    d = np.asarray(ends, dtype=float) - a
    dist, t = nearest_on_segment(solid, (a[:, 0], a[:, 1], a[:, 2]), (d[:, 0], d[:, 1], d[:, 2]), np)
    return dist, a + t[:, None] * d


class Capsules:
    """N samples of L capsules, with what every solid's test of them shares (computed once)."""

    def __init__(self, segs: np.ndarray, radii: np.ndarray) -> None:
        import numpy as np

        self.segs = segs  # (N, L, 2, 3)
        self.radii = radii  # (L,)
        self.mid = 0.5 * (segs[:, :, 0] + segs[:, :, 1])
        self.half = 0.5 * np.sqrt(((segs[:, :, 1] - segs[:, :, 0]) ** 2).sum(axis=-1))
        # per link, the box holding it over all samples, grown by its radius
        lo = np.minimum(segs[:, :, 0], segs[:, :, 1]).min(axis=0) - radii[:, None]
        hi = np.maximum(segs[:, :, 0], segs[:, :, 1]).max(axis=0) + radii[:, None]
        self.lo, self.hi = lo, hi  # (L, 3)

    def links_near(self, solid: Solid, within: float, links: np.ndarray) -> np.ndarray:
        """Those of `links` whose box over the whole path comes within `within` of the solid's box."""
        lo, hi = solid.box()
        apart = (self.lo[links] > hi + within).any(axis=1) | (self.hi[links] < lo - within).any(axis=1)
        return links[~apart]


def capsule_clearance(solid: Solid, segs: np.ndarray | Capsules, radii: np.ndarray | None = None,
                      within: float = 0.0, links: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Clearance (mm) between capsules and `solid` where it is under `within`, else +inf.

    `segs` (N, L, 2, 3) are N samples of L capsules, `radii` (L,) (or both as Capsules); `links`
    picks some of them. Returns (N, len(links)) clearances (surface to surface: negative when they
    overlap) and the nearest points on the segments (nan where not searched)."""
    import numpy as np

    caps = segs if isinstance(segs, Capsules) else Capsules(segs, np.asarray(radii, dtype=float))
    every = np.arange(caps.segs.shape[1]) if links is None else np.asarray(links)
    n = caps.segs.shape[0]
    clearance = np.full((n, len(every)), np.inf)
    nearest = np.full((n, len(every), 3), np.nan)
    near_links = caps.links_near(solid, within, every)
    if not len(near_links):
        return clearance, nearest
    cols = np.searchsorted(every, near_links) if links is not None else near_links
    # a signed distance changes by at most the distance moved: no point of the segment is nearer
    # than the midpoint's distance less half the length
    gap = np.full((n, len(every)), np.inf)
    gap[:, cols] = (solid.distance(caps.mid[:, near_links]) - caps.half[:, near_links]
                    - caps.radii[near_links][None, :])
    near = gap < within
    if not near.any():
        return clearance, nearest
    idx = np.nonzero(near)
    link_of = every[idx[1]]
    chosen = caps.segs[idx[0], link_of]
    dist, pts = segment_distance(solid, chosen[:, 0], chosen[:, 1])
    clearance[idx] = dist - caps.radii[link_of]
    nearest[idx] = pts
    return clearance, nearest
