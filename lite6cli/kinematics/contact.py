"""Distances between capsules and solids, many at once: what the keep-out check is made of.

A solid is a box (centre, size, a turn about z), an upright cylinder (centre of its base,
radius, height) or a sphere. Each has a signed distance function (negative inside), which is
convex for a convex solid; so along a segment the distance is a convex function of the segment
parameter and a golden-section search finds its minimum to within `_T_TOL` of the segment's
length (docs/KINEMATICS.md §8 gives the bound). A pair whose segment midpoint is farther from the
solid than half the segment, its radius and the margin is never searched: most of a scene is far
from most of the arm.

Lengths mm, angles rad, numpy arrays; no I/O.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

_GOLD = (math.sqrt(5.0) - 1.0) / 2.0
_ITERATIONS = 30  # the bracket shrinks to 0.618**30 ~ 5e-7 of the segment: under 0.001 mm


@dataclass(frozen=True)
class Solid:
    """One solid of a scene. kind 'box': `size` (x, y, z) about `center`, turned `yaw` about z;
    'cylinder': `center` the centre of its base, along +z for `height`; 'sphere': `radius` about
    `center`."""

    kind: str
    center: tuple[float, float, float]
    size: tuple[float, float, float] = (0.0, 0.0, 0.0)
    radius: float = 0.0
    height: float = 0.0
    yaw: float = 0.0

    def bounding(self) -> tuple[np.ndarray, float]:
        """Centre and radius of a sphere holding the solid."""
        c = np.asarray(self.center, dtype=float)
        if self.kind == "box":
            return c, 0.5 * math.sqrt(sum(s * s for s in self.size))
        if self.kind == "cylinder":
            mid = c + np.array([0.0, 0.0, 0.5 * self.height])
            return mid, math.hypot(self.radius, 0.5 * self.height)
        return c, self.radius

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
        p = points - np.asarray(self.center, dtype=float)
        if self.kind == "sphere":
            return np.linalg.norm(p, axis=-1) - self.radius
        if self.kind == "cylinder":
            radial = np.hypot(p[..., 0], p[..., 1]) - self.radius
            axial = np.abs(p[..., 2] - 0.5 * self.height) - 0.5 * self.height
            return _box2(radial, axial)
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        # into the box's own frame: turn by -yaw about z
        local = np.stack((c * p[..., 0] + s * p[..., 1], -s * p[..., 0] + c * p[..., 1], p[..., 2]), axis=-1)
        q = np.abs(local) - 0.5 * np.asarray(self.size, dtype=float)
        outside = np.linalg.norm(np.maximum(q, 0.0), axis=-1)
        inside = np.minimum(q.max(axis=-1), 0.0)
        return outside + inside


def _box2(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Signed distance in a plane from per-axis excesses `a`, `b` (an axis-aligned rectangle)."""
    return np.hypot(np.maximum(a, 0.0), np.maximum(b, 0.0)) + np.minimum(np.maximum(a, b), 0.0)


def segment_distance(solid: Solid, starts: np.ndarray, ends: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Smallest signed distance from each segment (starts[i], ends[i]) to `solid`, and the
    nearest point of each segment: golden-section search over the segment parameter."""
    a = np.asarray(starts, dtype=float)
    d = np.asarray(ends, dtype=float) - a
    lo = np.zeros(len(a))
    hi = np.ones(len(a))
    x1 = hi - _GOLD * (hi - lo)
    x2 = lo + _GOLD * (hi - lo)
    f1 = solid.distance(a + x1[:, None] * d)
    f2 = solid.distance(a + x2[:, None] * d)
    for _ in range(_ITERATIONS):
        left = f1 < f2  # the minimum lies in [lo, x2]; else in [x1, hi]
        hi = np.where(left, x2, hi)
        lo = np.where(left, lo, x1)
        x_new = np.where(left, hi - _GOLD * (hi - lo), lo + _GOLD * (hi - lo))
        f_new = solid.distance(a + x_new[:, None] * d)
        x1, x2 = np.where(left, x_new, x2), np.where(left, x1, x_new)
        f1, f2 = np.where(left, f_new, f2), np.where(left, f1, f_new)
    t = 0.5 * (lo + hi)
    # the ends themselves: the minimum of a convex function on [0, 1] may sit there
    candidates = np.stack((t, np.zeros_like(t), np.ones_like(t)), axis=1)
    pts = a[:, None, :] + candidates[..., None] * d[:, None, :]
    dist = solid.distance(pts)
    k = np.argmin(dist, axis=1)
    rows = np.arange(len(a))
    return dist[rows, k], pts[rows, k]


def capsule_clearance(solid: Solid, segs: np.ndarray, radii: np.ndarray,
                      within: float) -> tuple[np.ndarray, np.ndarray]:
    """Clearance (mm) between capsules and `solid` where it is under `within`, else +inf.

    `segs` (N, L, 2, 3) are N samples of L capsules, `radii` (L,). Returns (N, L) clearances
    (surface to surface: negative when they overlap) and (N, L, 3) the nearest points on the
    segments (nan where not searched)."""
    n, links = segs.shape[:2]
    clearance = np.full((n, links), np.inf)
    nearest = np.full((n, links, 3), np.nan)
    mid = 0.5 * (segs[:, :, 0] + segs[:, :, 1])
    half = 0.5 * np.linalg.norm(segs[:, :, 1] - segs[:, :, 0], axis=-1)
    # a signed distance changes by at most the distance moved: no point of the segment is nearer
    # than the midpoint's distance less half the length
    gap = solid.distance(mid) - half - radii[None, :]
    near = gap < within
    if not near.any():
        return clearance, nearest
    idx = np.nonzero(near)
    dist, pts = segment_distance(solid, segs[idx][:, 0], segs[idx][:, 1])
    clearance[idx] = dist - radii[idx[1]]
    nearest[idx] = pts
    return clearance, nearest
