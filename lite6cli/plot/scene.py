"""What a picture shows, as plain data: paths, markers, the boundary, joint angles over time.

`recipe plot` fills a Scene from the rehearsal (recipe/pathplot.py), `plot` from a
log file (plot/logscene.py); plot/draw.py draws any Scene with matplotlib. The
Scene's digest is over the data drawn, so a committed picture can be checked
against the recipe it claims to show.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field

# motion kind -> matplotlib line style: the kind shows even in black and white
LINE_STYLES = {"move_line": "-", "move_joint": "--", "move_arc": "-.", "move_circle": "-.",
               "move_home": ":", "logged": "-"}
KIND_NAMES = {"move_line": "line", "move_joint": "joint move", "move_arc": "arc", "move_circle": "circle",
              "move_home": "home", "logged": "logged"}

Point = tuple[float, float, float]


@dataclass
class Segment:
    """A stretch of the TCP path moved by one step (or logged), in mm, user frame."""

    kind: str  # a motion action, or "logged"
    points: list[Point]
    step: int | None = None  # 0-based step index (None for a log)
    failed: bool = False


@dataclass
class Marker:
    kind: str  # "start", "end", "pose" (a named pose), "io" (gripper/vacuum/outputs switch), "fail"
    at: Point
    label: str


@dataclass
class Series:
    """Values over time: one line per name (e.g. j1..j6), with optional (low, high) limits."""

    title: str
    unit: str
    t: list[float]
    lines: dict[str, list[float]]
    limits: dict[str, tuple[float, float]] = field(default_factory=dict)
    steps: bool = False  # drawn as a step plot (IO bits)
    stacked: bool = False  # 0/1 traces one above the other, each labelled (one per IO pin)


@dataclass
class Solid:
    """A keep-out object (docs/KINEMATICS.md §8) as the picture draws it: the corners of a mesh
    of it in the picture's frame (mm). The solids are convex, so in any view its outline is the
    hull of its corners there."""

    name: str
    vertices: list[Point]
    faces: list[tuple[int, int, int]]
    allowed: bool = False  # `allow: tool`: the tool may enter it
    touched: bool = False  # a contact names it


@dataclass
class Rod:
    """One link of the arm as the keep-out check sees it: a capsule from `a` to `b` (mm)."""

    name: str
    a: Point
    b: Point
    radius: float
    touching: bool = False


@dataclass
class Scene:
    title: str
    segments: list[Segment] = field(default_factory=list)
    markers: list[Marker] = field(default_factory=list)  # kind "contact": where the arm meets a solid
    fence: tuple[float, ...] | None = None  # x max, x min, y max, y min, z max, z min (mm)
    series: list[Series] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)  # lines under the title (e.g. the failure)
    solids: list[Solid] = field(default_factory=list)  # the keep-out scene in force
    arm: list[Rod] = field(default_factory=list)  # the arm standing still (`lite6 scene plot`)
    fit_solids: bool = False  # the views take in every small solid (else only those near the path)

    def digest(self) -> str:
        """sha256 of the drawn data, rounded to 0.01 mm: the same recipe draws the same digest."""
        h = hashlib.sha256()
        for s in self.segments:
            h.update(f"S{s.kind}:{s.step}:{int(s.failed)}\n".encode())
            for p in s.points:
                h.update(f"{p[0]:.2f},{p[1]:.2f},{p[2]:.2f}\n".encode())
        for m in self.markers:
            h.update(f"M{m.kind}:{m.label}:{m.at[0]:.2f},{m.at[1]:.2f},{m.at[2]:.2f}\n".encode())
        h.update(f"F{self.fence}\n".encode())
        for o in self.solids:
            h.update(f"O{o.name}:{int(o.allowed)}:{int(o.touched)}\n".encode())
            for p in o.vertices:
                h.update(f"{p[0]:.2f},{p[1]:.2f},{p[2]:.2f}\n".encode())
        for r in self.arm:
            ends = ",".join(f"{v:.2f}" for v in (*r.a, *r.b))
            h.update(f"A{r.name}:{r.radius:.2f}:{int(r.touching)}:{ends}\n".encode())
        return h.hexdigest()

    def points(self) -> list[Point]:
        return [p for s in self.segments for p in s.points]


def simplify(points, runs: list[tuple[int, int]], tolerance: float) -> list[list[Point]]:
    """Each run [a, b) of `points` (N, 3) drawn with as few of its points as keep every point of
    it within `tolerance` mm of the line drawn (its first and last always kept): a 250 Hz path is
    thousands of points a picture cannot show. The lines between kept points are split at the
    point farthest from them until none is farther than `tolerance` (Douglas-Peucker), every
    line of every run at once."""
    import numpy as np

    p = np.asarray(points, dtype=float).reshape(-1, 3)
    keep = np.zeros(len(p), dtype=bool)
    for a, b in runs:
        if b > a:
            keep[a] = keep[b - 1] = True
    everywhere = np.arange(len(p))
    while len(p):
        kept = np.flatnonzero(keep)
        seg = np.searchsorted(kept, everywhere, side="right") - 1  # the kept point at or before each
        A = p[kept[seg]]
        v = p[kept[np.minimum(seg + 1, len(kept) - 1)]] - A
        w = p - A
        vv = (v * v).sum(axis=1)
        t = np.clip(np.divide((w * v).sum(axis=1), vv, out=np.zeros_like(vv), where=vv > 0), 0.0, 1.0)
        d = np.linalg.norm(w - t[:, None] * v, axis=1)
        d[keep] = -1.0
        worst = np.maximum.reduceat(d, kept)  # per line between kept points
        split = worst > tolerance
        if not split.any():
            break
        at = np.flatnonzero(split[seg] & (d == worst[seg]))
        keep[at[np.unique(seg[at], return_index=True)[1]]] = True  # the first farthest of each line
    return [[tuple(q) for q in p[a:b][keep[a:b]].tolist()] for a, b in runs]


def parse_steps(text: str | None, total: int) -> tuple[int, int]:
    """`--steps A-B` (1-based, inclusive; `A-`, `-B` and `N` too) -> 0-based (first, last)."""
    from ..errors import BadInput

    if not text:
        return 0, total - 1
    a, sep, b = text.partition("-")
    try:
        first = int(a) if a.strip() else 1
        last = (int(b) if b.strip() else total) if sep else first
    except ValueError:
        raise BadInput(f"--steps {text}: expected A-B (step numbers, e.g. 3-10)") from None
    if not 1 <= first <= last <= total:
        raise BadInput(f"--steps {text}: the recipe has steps 1-{total}")
    return first - 1, last - 1
