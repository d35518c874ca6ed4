"""Keep-out volumes: a scene of named solids, and the first place a path of the arm touches one.

A path is a run of joint vectors; :func:`joint_path`, :func:`line_path` and :func:`points_path`
sample a joint move, a straight line and any Cartesian curve (an arc, a circle) densely enough
that no point of the arm or tool moves more than `STEP_MM` between two samples, and every
capsule is grown by half of that, so a sampled path found clear is clear (docs/KINEMATICS.md
§8). Each sample's capsules (:mod:`.solids`) are tested against each solid (:mod:`.contact`)
with the scene's margin. The fixed base is not tested against what it stands on (a solid whose
top is at or below the mounting face); an object marked `allow: tool` may be entered by the
tool capsule, never by the links.

Lengths mm, angles rad; no I/O (the scene's YAML is read in app/scene.py and sim/).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from . import solids
from .contact import Solid, capsule_clearance, segment_distance

STEP_MM = 2.0  #: at most this far (mm) moves any point of the arm between two samples
STEP_RAD = math.radians(0.5)  #: and no joint more than this
# how far the links beyond each joint reach from its axis at most (mm): the sum of the segment
# lengths after it (docs/KINEMATICS.md §2) and the largest radius; the tool is added per path
_LEVERS = np.array([576.1, 576.1, 376.1, 61.5, 61.5, 0.0]) + 60.0
_LEVER_LIST = [float(v) for v in _LEVERS]
_BASE_CONTACT_TOL = 1e-6  # mm: a solid whose top is this close to z = 0 is what the base stands on


class SceneError(ValueError):
    """A scene that cannot be used; `path` names the key (e.g. ``objects.post.cylinder.radius``)."""

    def __init__(self, path: str, message: str) -> None:
        super().__init__(f"{path}: {message}" if path else message)
        self.path = path
        self.message = message


@dataclass(frozen=True)
class Obstacle:
    name: str
    solid: Solid
    allow_tool: bool = False


@dataclass(frozen=True)
class Scene:
    objects: tuple[Obstacle, ...] = ()
    margin: float = 0.0
    tool_radius: float | None = None
    source: str = field(default="", compare=False)

    def names(self) -> list[str]:
        return [o.name for o in self.objects]


@dataclass(frozen=True)
class Contact:
    """Where a path first comes closer to an object than the margin allows."""

    sample: int  # index into the path's samples
    fraction: float  # 0 at the start of the path, 1 at its end
    link: str
    obstacle: str
    point: tuple[float, float, float]  # on the link's axis, nearest the object (mm, base frame)
    clearance: float  # mm, surface to surface at the sample (negative: inside)
    margin: float = 0.0  # the scene's, plus half the sampling step

    def describe(self, along: bool = True) -> str:
        """'the forearm would hit 'post' at ...' (`along`: a move's), or '... touches ...' (a pose's)."""
        x, y, z = self.point
        depth = ("inside it" if self.clearance < 0 else
                 f"{self.clearance:.1f} mm from it, closer than the {self.margin:g} mm kept clear")
        verb = "would hit" if along else "touches"
        where = f"; {self.fraction:.0%} along the move" if along else ""
        return f"the {self.link} {verb} '{self.obstacle}' at X, Y, Z = {x:.1f}, {y:.1f}, {z:.1f} mm ({depth}{where})"


# --------------------------------------------------------------------------
# The scene from plain data (YAML already parsed)

_SHAPES = {"box": ("center", "size"), "cylinder": ("center", "radius", "height"), "sphere": ("center", "radius")}
_OPTIONAL = {"box": ("yaw",), "cylinder": (), "sphere": ()}
_TOP_KEYS = ("margin", "objects", "tool_radius")


def _number(value: object, path: str, *, low: float = -1e6, high: float = 1e6, positive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SceneError(path, f"expected a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v) or not low <= v <= high:
        raise SceneError(path, f"{value!r} is outside {low:g}..{high:g}")
    if positive and v <= 0:
        raise SceneError(path, f"must be above 0, got {value!r}")
    return v


def _triple(value: object, path: str, *, positive: bool = False) -> tuple[float, float, float]:
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        raise SceneError(path, f"expected three numbers [x, y, z], got {value!r}")
    a, b, c = (_number(v, f"{path}[{i}]", positive=positive) for i, v in enumerate(value))
    return a, b, c


def _solid(name: str, spec: Mapping[str, object], path: str) -> Obstacle:
    kinds = [k for k in spec if k in _SHAPES]
    extra = [k for k in spec if k not in _SHAPES and k != "allow"]
    if extra:
        raise SceneError(f"{path}.{extra[0]}", f"unknown key; an object has one of {', '.join(_SHAPES)} "
                         "and optionally allow: tool")
    if len(kinds) != 1:
        raise SceneError(path, f"give exactly one shape: {', '.join(_SHAPES)}")
    kind = kinds[0]
    body = spec[kind]
    if not isinstance(body, Mapping):
        raise SceneError(f"{path}.{kind}", "expected a mapping of its dimensions")
    where = f"{path}.{kind}"
    known = (*_SHAPES[kind], *_OPTIONAL[kind])
    for key in body:
        if key not in known:
            raise SceneError(f"{where}.{key}", f"unknown key for a {kind}; it takes {', '.join(known)}")
    for key in _SHAPES[kind]:
        if key not in body:
            raise SceneError(where, f"a {kind} needs {key}")
    center = _triple(body["center"], f"{where}.center")
    allow = spec.get("allow")
    if allow not in (None, "tool"):
        raise SceneError(f"{path}.allow", f"only 'tool' may be allowed in, got {allow!r}")
    if kind == "box":
        size = _triple(body["size"], f"{where}.size", positive=True)
        yaw = math.radians(_number(body.get("yaw", 0.0), f"{where}.yaw", low=-360, high=360))
        solid = Solid("box", center, size=size, yaw=yaw)
    elif kind == "cylinder":
        solid = Solid("cylinder", center, radius=_number(body["radius"], f"{where}.radius", positive=True),
                      height=_number(body["height"], f"{where}.height", positive=True))
    else:
        solid = Solid("sphere", center, radius=_number(body["radius"], f"{where}.radius", positive=True))
    return Obstacle(name, solid, allow_tool=allow == "tool")


def parse(data: object, source: str = "") -> Scene:
    """A Scene from the parsed YAML document (docs/KINEMATICS.md §8)."""
    if data is None:
        return Scene(source=source)
    if not isinstance(data, Mapping):
        raise SceneError("", "a scene is a mapping with margin: and objects:")
    for key in data:
        if key not in _TOP_KEYS:
            raise SceneError(str(key), f"unknown key; a scene has {', '.join(_TOP_KEYS)}")
    margin = _number(data.get("margin", 0.0), "margin", low=0, high=1000)
    tool_radius = data.get("tool_radius")
    tool = None if tool_radius is None else _number(tool_radius, "tool_radius", low=0, high=1000)
    objects = data.get("objects") or {}
    if not isinstance(objects, Mapping):
        raise SceneError("objects", "expected a mapping of names to objects")
    parsed = []
    for name, spec in objects.items():
        if not isinstance(name, str) or not name.strip():
            raise SceneError("objects", f"an object's name must be text, got {name!r}")
        if not isinstance(spec, Mapping):
            raise SceneError(f"objects.{name}", "expected a mapping such as {box: {center: ..., size: ...}}")
        parsed.append(_solid(name, spec, f"objects.{name}"))
    scene = Scene(tuple(parsed), margin, tool, source)
    _check_base(scene)
    return scene


def _check_base(scene: Scene) -> None:
    """The base cannot move out of the way: an object in it is a mistake in the scene."""
    segs = solids.segments(np.zeros((1, 6)))[:, solids.BASE:solids.BASE + 1]
    radius = solids.radii()[solids.BASE:solids.BASE + 1]
    for ob in scene.objects:
        if _under_base(ob):
            continue
        clearance, _ = capsule_clearance(ob.solid, segs, radius, within=scene.margin)
        if clearance[0, 0] < scene.margin:
            raise SceneError(f"objects.{ob.name}", "overlaps the arm's base (it stands at the origin, "
                             f"{radius[0]:g} mm around the J1 axis, up to the shoulder)")


def _under_base(ob: Obstacle) -> bool:
    return ob.solid.top() <= _BASE_CONTACT_TOL


# --------------------------------------------------------------------------
# Paths


def _steps(q: np.ndarray, tool_length: float) -> np.ndarray:
    """How many pieces each consecutive pair of joint rows needs (>= 1): no point of the arm
    moves more than STEP_MM (a point moves at most the sum over joints of the joint's turn times
    its distance from that joint's axis) and no joint more than STEP_RAD."""
    dq = np.abs(np.diff(q, axis=0))
    need = np.maximum(dq @ (_LEVERS + tool_length) / STEP_MM, dq.max(axis=1) / STEP_RAD)
    return np.maximum(np.ceil(need), 1).astype(int)


def tool_length(tcp_offset: Sequence[float] | None) -> float:
    """How far the TCP is from the flange (mm)."""
    return 0.0 if tcp_offset is None else math.sqrt(sum(float(v) ** 2 for v in tcp_offset[:3]))


def densify(q: np.ndarray, tcp_offset: Sequence[float] | None = None) -> np.ndarray:
    """Joint rows with rows put in between (linearly in joint space) wherever two neighbours are
    farther apart than the sampling bound."""
    q = np.atleast_2d(np.asarray(q, dtype=float))
    if len(q) < 2:
        return q
    steps = _steps(q, tool_length(tcp_offset))
    if (steps == 1).all():
        return q
    pieces = [q[i] + np.linspace(0.0, 1.0, k, endpoint=False)[:, None] * (q[i + 1] - q[i])
              for i, k in enumerate(steps)]
    return np.concatenate([*pieces, q[-1:]], axis=0)


def moved_at_most(a: Sequence[float], b: Sequence[float], tcp_offset: Sequence[float] | None = None) -> float:
    """A bound (mm) on how far any point of the arm is between joints `a` and `b` (the bound the
    sampling keeps, in plain floats: the simulator asks it every tick)."""
    reach = tool_length(tcp_offset)
    return sum(abs(y - x) * (lever + reach) for x, y, lever in zip(a, b, _LEVER_LIST))


def thin(q: np.ndarray, tcp_offset: Sequence[float] | None = None) -> np.ndarray:
    """Indices of rows of a dense path (a simulator's ticks) that keep the sampling bound: between
    two kept rows no point of the arm moves more than STEP_MM (unless two neighbouring rows are
    already farther apart), always the first and the last."""
    q = np.atleast_2d(np.asarray(q, dtype=float))
    n = len(q)
    if n <= 2:
        return np.arange(n)
    dq = np.abs(np.diff(q, axis=0))
    moved = np.maximum(dq @ (_LEVERS + tool_length(tcp_offset)) / STEP_MM, dq.max(axis=1) / STEP_RAD)
    bucket = np.floor(2.0 * np.concatenate(([0.0], np.cumsum(moved)))).astype(np.int64)
    last_of_bucket = np.nonzero(bucket[1:] != bucket[:-1])[0]  # the last row of each half-step
    keep = np.zeros(n, dtype=bool)  # a mask, not np.unique: this runs over every tick of a rehearsal
    keep[[0, n - 1]] = True
    keep[last_of_bucket] = True
    keep[last_of_bucket + 1] = True
    return np.nonzero(keep)[0]


def joint_path(start: Sequence[float], end: Sequence[float],
               tcp_offset: Sequence[float] | None = None) -> np.ndarray:
    """Samples of a joint move (straight in joint space, as the controller moves the joints)."""
    return densify(np.array([start, end], dtype=float), tcp_offset)


def line_path(start_joints: Sequence[float], start_pose: Sequence[float], end_pose: Sequence[float],
              tcp_offset: Sequence[float] | None = None) -> np.ndarray | None:
    """Samples of a straight-line move from `start_joints` (at `start_pose`) to `end_pose`: IK
    of points along the line, each seeded with the one before (as the controller steps it).
    None where the line leaves the arm's reach (the motion checks say so on their own)."""
    from .arm import JOINT_LIMITS
    from .batch import ik_path, line_frames
    from .profiles import CartesianLine

    line = CartesianLine(start_pose, end_pose)
    n = max(2, math.ceil(max(line.length / STEP_MM, line.angle / STEP_RAD)) + 1)
    R, p = line_frames(line, np.linspace(0.0, 1.0, n))
    q = ik_path(R, p, list(start_joints), tcp_offset, JOINT_LIMITS)
    if len(q) < n:
        return None
    return densify(np.concatenate([np.asarray(start_joints, dtype=float)[None, :], q], axis=0), tcp_offset)


def points_path(start_joints: Sequence[float], poses: Sequence[Sequence[float]],
                tcp_offset: Sequence[float] | None = None) -> np.ndarray | None:
    """Samples through Cartesian poses one after another (an arc or circle, already sampled):
    each consecutive pair a straight line."""
    q = np.asarray(start_joints, dtype=float)
    parts = [q[None, :]]
    for a, b in zip(poses[:-1], poses[1:]):
        part = line_path(parts[-1][-1], a, b, tcp_offset)
        if part is None:
            return None
        parts.append(part[1:])
    return np.concatenate(parts, axis=0)


def pose_of(joints: Sequence[float], tcp_offset: Sequence[float] | None = None) -> list[float]:
    """The TCP pose (mm, rad, base frame) at `joints`."""
    from .arm import fk

    return [float(v) for v in fk(list(joints), None if tcp_offset is None else list(tcp_offset))]


def to_base(pose: Sequence[float], world: Sequence[float]) -> list[float]:
    """A pose in the user's frame in the base frame (user = W . base, docs/PROTOCOL.md §15.15)."""
    if not any(world):
        return list(pose[:6])
    from .rotations import matrix_to_pose, pose_to_matrix

    return [float(v) for v in matrix_to_pose(np.linalg.inv(pose_to_matrix(list(world))) @ pose_to_matrix(list(pose[:6])))]


def rpy_pose(pose: Sequence[float], axis_angle: bool) -> list[float]:
    """A pose with roll, pitch, yaw, from one with a rotation vector when `axis_angle`."""
    if not axis_angle:
        return [float(v) for v in pose[:6]]
    from .rotations import axis_angle_to_rpy

    return [*(float(v) for v in pose[:3]), *axis_angle_to_rpy(*pose[3:6])]


def tool_frame_end(start_pose: Sequence[float], delta: Sequence[float]) -> list[float]:
    """Where a move of `delta` (mm, rad) in the tool frame from `start_pose` ends (base frame)."""
    from .rotations import matrix_to_pose, pose_to_matrix

    return [float(v) for v in matrix_to_pose(pose_to_matrix(list(start_pose)) @ pose_to_matrix(list(delta[:6])))]


def arc_path(start_joints: Sequence[float], start_pose: Sequence[float], pose1: Sequence[float],
             pose2: Sequence[float], percent: float, tcp_offset: Sequence[float] | None = None) -> np.ndarray | None:
    """Samples of `percent` of the circle through the start, pose1 and pose2 (an arc is the share
    that ends at pose2), the orientation turning from the start's to pose2's: None where no circle
    passes (three points on a line) or the IK cannot follow it."""
    from .geometry import arc_points, circle_through
    from .rotations import matrix_to_quat, matrix_to_rpy, quat_slerp, quat_to_matrix, rpy_to_matrix

    circle = circle_through(start_pose[:3], pose1[:3], pose2[:3])
    if circle is None:
        return None
    sweep = min(percent / 100.0 * 2.0 * math.pi, 2.0 * math.pi)
    points = arc_points(circle, sweep, step=math.radians(1.0))
    q0, q2 = matrix_to_quat(rpy_to_matrix(*start_pose[3:6])), matrix_to_quat(rpy_to_matrix(*pose2[3:6]))
    poses = [[*p, *matrix_to_rpy(quat_to_matrix(quat_slerp(q0, q2, i / max(len(points) - 1, 1))))]
             for i, p in enumerate(points)]
    return points_path(start_joints, poses, tcp_offset)


# --------------------------------------------------------------------------
# The check


_CHUNK = 64  # samples whose boxes are tested together before any sample is


def _hits(scene: Scene, q: np.ndarray, tcp_offset: Sequence[float] | None):
    """For each object, every (sample, link) closer than the margin: (object index, samples,
    links, clearances, nearest points), the samples ascending."""
    segs = solids.segments(q, tcp_offset)
    radii = solids.radii(scene.tool_radius) + 0.5 * STEP_MM
    n, n_links = segs.shape[:2]
    margin = scene.margin
    ends_lo, ends_hi = np.minimum(segs[:, :, 0], segs[:, :, 1]), np.maximum(segs[:, :, 0], segs[:, :, 1])
    starts = np.arange(0, n, _CHUNK)
    chunk_lo = np.minimum.reduceat(ends_lo, starts, axis=0) - radii[None, :, None]  # (C, L, 3)
    chunk_hi = np.maximum.reduceat(ends_hi, starts, axis=0) + radii[None, :, None]
    boxes = [ob.solid.box() for ob in scene.objects]
    obj_lo = np.array([b[0] for b in boxes]) - margin  # (O, 3)
    obj_hi = np.array([b[1] for b in boxes]) + margin
    near = ~((chunk_lo[:, None] > obj_hi[None, :, None]).any(-1)
             | (chunk_hi[:, None] < obj_lo[None, :, None]).any(-1))  # (C, O, L)
    for o, ob in enumerate(scene.objects):
        if _under_base(ob):
            near[:, o, solids.BASE] = False
        if ob.allow_tool:
            near[:, o, solids.TOOL] = False
    if not near.any():
        return
    mid = None
    for k in np.nonzero(near.any(axis=(0, 2)))[0]:
        solid = scene.objects[k].solid
        cs, ls = np.nonzero(near[:, k, :])
        first = starts[cs]
        count = np.minimum(first + _CHUNK, n) - first
        samples = np.repeat(first, count) + (np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count))
        links = np.repeat(ls, count)
        if mid is None:
            mid = 0.5 * (segs[:, :, 0] + segs[:, :, 1])
            half = 0.5 * np.sqrt(((segs[:, :, 1] - segs[:, :, 0]) ** 2).sum(axis=-1))
        # a signed distance changes no faster than the point moves: none of the segment is nearer
        # than its midpoint's distance less half its length
        gap = solid.distance(mid[samples, links]) - half[samples, links] - radii[links]
        keep = gap < margin
        if not keep.any():
            continue
        samples, links = samples[keep], links[keep]
        chosen = segs[samples, links]
        dist, pts = segment_distance(solid, chosen[:, 0], chosen[:, 1])
        clearance = dist - radii[links]
        hit = clearance < margin
        if not hit.any():
            continue
        order = np.lexsort((clearance[hit], samples[hit]))
        yield int(k), samples[hit][order], links[hit][order], clearance[hit][order], pts[hit][order]


def contacts(scene: Scene, joints: np.ndarray, tcp_offset: Sequence[float] | None = None,
             *, first_only: bool = False, groups: Sequence[int] | None = None) -> list[Contact]:
    """Where the sampled path `joints` (N, 6) comes within the margin of an object: for each
    object, the first sample that does and the link nearest it there, in path order. With
    `groups` (a label per sample: the recipe step moving the arm), the first in each group;
    Contact.fraction is then the share of its group's samples before it."""
    q = np.atleast_2d(np.asarray(joints, dtype=float))
    if not scene.objects or len(q) == 0:
        return []
    n = len(q)
    labels = np.zeros(n, dtype=np.int64) if groups is None else np.asarray(groups)
    found: list[tuple[int, Contact]] = []
    for o, samples, links, clearance, points in _hits(scene, q, tcp_offset):
        # the first hit of each group (samples ascending: a group's first is where its label starts)
        g = labels[samples]
        firsts = np.nonzero(np.concatenate(([True], g[1:] != g[:-1])))[0]
        for i in firsts:
            sample = int(samples[i])
            members = np.nonzero(labels == labels[sample])[0]
            lo, hi = int(members[0]), int(members[-1])
            fraction = (sample - lo) / max(hi - lo, 1)
            found.append((sample, Contact(sample, fraction, solids.NAMES[int(links[i])], scene.objects[o].name,
                                          tuple(float(v) for v in points[i]),  # type: ignore[arg-type]
                                          float(clearance[i] + 0.5 * STEP_MM), scene.margin + 0.5 * STEP_MM)))
            if groups is None:
                break
    found.sort(key=lambda item: item[0])
    out = [c for _, c in found]
    return out[:1] if first_only else out


def first_contact(scene: Scene, joints: np.ndarray, tcp_offset: Sequence[float] | None = None) -> Contact | None:
    """The first contact along the path, or None when it is clear."""
    found = contacts(scene, joints, tcp_offset, first_only=True)
    return found[0] if found else None


def first_contact_dense(scene: Scene, joints: np.ndarray,
                        tcp_offset: Sequence[float] | None = None) -> tuple[int, Contact] | None:
    """first_contact of a dense path (a simulator's ticks) tested on the rows `thin` keeps: the
    index of the last row known clear (-1: none) and the contact, or None when it is clear."""
    q = np.atleast_2d(np.asarray(joints, dtype=float))
    keep = thin(q, tcp_offset)
    hit = first_contact(scene, q[keep], tcp_offset)
    if hit is None:
        return None
    return (int(keep[hit.sample - 1]) if hit.sample > 0 else -1), hit
