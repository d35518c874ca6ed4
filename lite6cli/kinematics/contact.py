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

    def box(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper corners of an axis-aligned box holding the solid."""
        c = np.asarray(self.center, dtype=float)
        if self.kind == "box":
            ca, sa = abs(math.cos(self.yaw)), abs(math.sin(self.yaw))
            hx, hy, hz = (0.5 * v for v in self.size)
            half = np.array([ca * hx + sa * hy, sa * hx + ca * hy, hz])
            return c - half, c + half
        if self.kind == "cylinder":
            r = self.radius
            return c - np.array([r, r, 0.0]), c + np.array([r, r, self.height])
        return c - self.radius, c + self.radius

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


class Capsules:
    """N samples of L capsules, with what every solid's test of them shares (computed once)."""

    def __init__(self, segs: np.ndarray, radii: np.ndarray) -> None:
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
