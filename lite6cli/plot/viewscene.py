"""What `lite6 view` draws, as plain numbers: no browser, no viser, no Click.

The arm is the keep-out check's own capsules (kinematics/solids.py), so what the page shows is
what the check tests: each link a cylinder between two spheres. The scene's solids become
triangle meshes, a rehearsed path a polyline, its steps labelled points. The adapter
(plot/viewserver.py) only hands these to the browser.

Units: the page is in metres (the 3D client's camera and grid are sized for it); lite6 gives
mm and rad, so everything here is divided by 1000 once. Rotations are quaternions (w, x, y, z).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..kinematics import solids
from ..kinematics.rotations import matrix_to_quat, pose_to_matrix

MM = 0.001  # metres per mm

# colours (RGB 0-255) the page uses
ARM = (242, 140, 40)
GHOST = (90, 160, 255)
SOLID = (150, 150, 160)
ALLOWED = (120, 200, 120)  # what the tool may enter (`allow: tool`)
PATH = (40, 110, 220)
FAILED = (220, 30, 30)
STEP = (20, 20, 20)
CURRENT = (230, 30, 210)  # the step a running `lite6 run` is on: a hue nothing else has


@dataclass(frozen=True)
class Rod:
    """One link as a capsule: it starts at `position` and runs `length` along the +z axis of the
    frame `wxyz` turns to (metres)."""

    name: str
    position: tuple[float, float, float]
    wxyz: tuple[float, float, float, float]
    length: float
    radius: float


def z_to(direction: Sequence[float]) -> tuple[float, float, float, float]:
    """The shortest rotation (w, x, y, z) taking +z onto `direction` (any length; zero: none)."""
    d = np.asarray(direction, dtype=float)
    n = float(np.linalg.norm(d))
    if n < 1e-12:
        return (1.0, 0.0, 0.0, 0.0)
    d = d / n
    w = 1.0 + d[2]  # cos(angle) + 1, from z . d
    if w < 1e-9:  # pointing straight down: half a turn about x
        return (0.0, 1.0, 0.0, 0.0)
    q = np.array([w, -d[1], d[0], 0.0])  # (1 + z.d, z x d), normalised below
    q /= np.linalg.norm(q)
    return (float(q[0]), float(q[1]), float(q[2]), float(q[3]))


def arm_rods(joints: Sequence[float], tcp_offset: Sequence[float] | None = None,
             tool_radius: float | None = None) -> list[Rod]:
    """The arm at `joints` (rad) as capsules, base first, the tool last."""
    seg = solids.segments(np.asarray(joints, dtype=float)[None, :], tcp_offset)[0] * MM
    radii = solids.radii(tool_radius) * MM
    out = []
    for (name, _), (a, b), r in zip(solids.LINKS, seg, radii):
        out.append(Rod(name, (float(a[0]), float(a[1]), float(a[2])), z_to(b - a),
                       float(np.linalg.norm(b - a)), float(r)))
    return out


def tcp_frame(pose: Sequence[float]) -> tuple[tuple[float, float, float], tuple[float, float, float, float]]:
    """The TCP's frame from a pose (mm, rad): position (m) and orientation (w, x, y, z)."""
    T = pose_to_matrix(list(pose))
    p = T[:3, 3] * MM
    w, x, y, z = matrix_to_quat(T[:3, :3])
    return (float(p[0]), float(p[1]), float(p[2])), (float(w), float(x), float(y), float(z))


# -- meshes: (vertices (V, 3) float32 metres, faces (F, 3) uint32), outward winding -------------

def _ring(radius: float, z: float, n: int) -> np.ndarray:
    a = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    return np.stack([radius * np.cos(a), radius * np.sin(a), np.full(n, z)], axis=1)


def _lathe(profile: Sequence[tuple[float, float]], n: int) -> tuple[np.ndarray, np.ndarray]:
    """A solid of revolution about z: `profile` is (radius, z) from the bottom pole to the top
    one (radius 0 at both ends); `n` points around."""
    verts, faces = [], []
    rings: list[list[int]] = []
    for r, z in profile:
        if r < 1e-12:
            verts.append((0.0, 0.0, z))
            rings.append([len(verts) - 1])
        else:
            start = len(verts)
            verts.extend(map(tuple, _ring(r, z, n)))
            rings.append(list(range(start, start + n)))
    for lo, hi in zip(rings, rings[1:]):
        for i in range(n):
            j = (i + 1) % n
            if len(lo) == 1 and len(hi) == 1:
                continue
            if len(lo) == 1:
                faces.append((lo[0], hi[j], hi[i]))
            elif len(hi) == 1:
                faces.append((lo[i], lo[j], hi[0]))
            else:
                faces.append((lo[i], lo[j], hi[j]))
                faces.append((lo[i], hi[j], hi[i]))
    return np.asarray(verts, dtype=np.float32), np.asarray(faces, dtype=np.uint32)


def capsule_mesh(length: float, radius: float, n: int = 20) -> tuple[np.ndarray, np.ndarray]:
    """A capsule from z = 0 to z = `length` (a cylinder with a half sphere at each end); with no
    length, a sphere about the origin."""
    half = [(radius * math.sin(t), -radius * math.cos(t)) for t in np.linspace(0, math.pi / 2, n // 4 + 1)]
    bottom = list(half)
    top = [(r, length - z) for r, z in reversed(half)]
    return _lathe(bottom + top, n)


def sphere_mesh(radius: float, n: int = 24) -> tuple[np.ndarray, np.ndarray]:
    return _lathe([(radius * math.sin(t), -radius * math.cos(t)) for t in np.linspace(0, math.pi, n // 2 + 1)], n)


def solid_mesh(solid, n: int = 32) -> tuple[np.ndarray, np.ndarray]:
    """A scene solid (kinematics/contact.py Solid, mm) as a mesh in the base frame (m)."""
    c = np.asarray(solid.center, dtype=float)
    if solid.kind == "box":
        sx, sy, sz = (0.5 * v for v in solid.size)
        corners = np.array([[x, y, z] for z in (-sz, sz) for y in (-sy, sy) for x in (-sx, sx)])
        cy, sn = math.cos(solid.yaw), math.sin(solid.yaw)
        R = np.array([[cy, -sn, 0.0], [sn, cy, 0.0], [0.0, 0.0, 1.0]])
        verts = corners @ R.T + c
        # corner k = x + 2y + 4z (bit set: the + side)
        box_faces = [(0, 2, 3), (0, 3, 1), (4, 5, 7), (4, 7, 6), (0, 1, 5), (0, 5, 4),
                     (2, 6, 7), (2, 7, 3), (0, 4, 6), (0, 6, 2), (1, 3, 7), (1, 7, 5)]
        return (verts * MM).astype(np.float32), np.asarray(box_faces, dtype=np.uint32)
    if solid.kind == "cylinder":
        verts, faces = _lathe([(0.0, 0.0), (solid.radius, 0.0), (solid.radius, solid.height),
                               (0.0, solid.height)], n)
    else:
        verts, faces = sphere_mesh(solid.radius, n)
    return ((verts + c) * MM).astype(np.float32), faces


@dataclass(frozen=True)
class Mesh:
    name: str
    vertices: np.ndarray
    faces: np.ndarray
    color: tuple[int, int, int]


def scene_meshes(scene) -> list[Mesh]:
    """Every object of a keep-out scene (kinematics/keepout.py Scene) as a mesh; None: none."""
    if scene is None:
        return []
    out = []
    for ob in scene.objects:
        v, f = solid_mesh(ob.solid)
        out.append(Mesh(ob.name, v, f, ALLOWED if ob.allow_tool else SOLID))
    return out


# -- a rehearsed path ---------------------------------------------------------------------------

@dataclass(frozen=True)
class StepPoint:
    label: str
    position: tuple[float, float, float]  # m
    failed: bool = False
    steps: tuple[int, ...] = ()  # the steps (0-based) that end here


@dataclass
class PathView:
    """A rehearsal as the page draws it: polylines (each (N, 3) m, and whether its step fails),
    the steps as labelled points, and the arm's joints at every sample for the ghost."""

    title: str = ""
    lines: list[tuple[np.ndarray, bool]] = field(default_factory=list)
    line_steps: list[int | None] = field(default_factory=list)  # the step each line is moved by
    points: list[StepPoint] = field(default_factory=list)
    joints: np.ndarray = field(default_factory=lambda: np.zeros((0, 6)))  # rad, one row per sample
    step_of_sample: list[int] = field(default_factory=list)  # the step each sample belongs to
    notes: list[str] = field(default_factory=list)

    def segments(self, failed: bool) -> np.ndarray:
        """(K, 2, 3): the polylines of failing (or of passing) steps as line segments, for a
        client that draws segments."""
        return _segments([pts for pts, bad in self.lines if bad == failed])

    def step_segments(self, step: int) -> np.ndarray:
        """(K, 2, 3): the path step `step` (0-based) moves along, as line segments."""
        return _segments([pts for (pts, _), s in zip(self.lines, self.line_steps) if s == step])

    def point_of(self, step: int) -> int | None:
        """The index of the point where step `step` (0-based) ends, if it has one."""
        return next((i for i, p in enumerate(self.points) if step in p.steps), None)


def _segments(lines: Sequence[np.ndarray]) -> np.ndarray:
    parts = [np.stack([pts[:-1], pts[1:]], axis=1) for pts in lines if len(pts) > 1]
    return np.concatenate(parts) if parts else np.zeros((0, 2, 3))


def _metres(xyz: Sequence[float]) -> tuple[float, float, float]:
    return (float(xyz[0]) * MM, float(xyz[1]) * MM, float(xyz[2]) * MM)


def path_view(title: str, segments: Sequence, markers: Sequence, joints: Sequence[Sequence[float]],
              steps: Sequence[int], step_ends: Sequence[tuple[str, Sequence[float], bool, Sequence[int]]],
              notes: Sequence[str] = (), red_steps: Sequence[int] = (),
              contacts: Sequence[tuple[str, Sequence[float]]] = ()) -> PathView:
    """From a plot Scene's segments (points mm, `.failed`, `.step`) and markers, the trace's
    joints and the step of each sample, (label, TCP pose mm, failed, steps) of each point where
    steps end, the steps whose path is red besides a failing one (a contact), and (label, point
    mm) of each contact with the scene."""
    out = PathView(title=title, notes=list(notes))
    red = set(red_steps)
    for seg in segments:
        out.lines.append((np.asarray(seg.points, dtype=float)[:, :3] * MM, bool(seg.failed) or seg.step in red))
        out.line_steps.append(seg.step)
    for m in markers:
        if m.kind == "fail":
            out.points.append(StepPoint(m.label, _metres(m.at), True))
    for label, at in contacts:
        out.points.append(StepPoint(label, _metres(at), True))
    for label, pose, failed, ends in step_ends:
        out.points.append(StepPoint(label, _metres(pose), failed, tuple(ends)))
    out.joints = np.asarray(joints, dtype=float).reshape(-1, 6)
    out.step_of_sample = [int(s) for s in steps]
    return out


# -- the status beside the arm ------------------------------------------------------------------

def status_markdown(fields: Sequence[tuple[str, str]]) -> str:
    """The status table as markdown (the page renders it; a test reads the same text)."""
    rows = "\n".join(f"| {name} | {value} |" for name, value in fields)
    return "| | |\n|---|---|\n" + rows
