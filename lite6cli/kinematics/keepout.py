"""Keep-out volumes: a scene of named solids, and the first place a path of the arm touches one.

A path is a run of joint vectors; :func:`joint_path`, :func:`line_path` and :func:`points_path`
sample a joint move, a straight line and any Cartesian curve (an arc, a circle) densely enough
that no point of the arm or tool moves more than `STEP_MM` between two samples, and every
capsule is grown by half of that, so a sampled path found clear is clear (docs/KINEMATICS.md
§8). Each sample's capsules (:mod:`.solids`) are tested against each solid (:mod:`.contact`)
with the scene's margin. The fixed base is not tested against what it stands on (a solid whose
top is at or below the mounting face); an object marked `allow: tool` may be entered by the
tool capsule, never by the links.

Paths are plain lists of joint rows (one implementation, on floats: a one-off command samples
its move without importing numpy); the check runs vectorised (numpy) on a long path and point by
point on a short one, on the same geometry (:mod:`.contact`, :mod:`.solids`), with the same
verdict (tests/kinematics/test_keepout_pointwise.py).

Lengths mm, angles rad; no I/O (the scene's YAML is read in app/scene.py and sim/).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # numpy is imported where an array is made: plain floats need none
    import numpy as np

from ..records import Record
from . import solids
from .contact import FLOATS, Solid, nearest_on_segment, segment_distance

STEP_MM = 2.0  #: at most this far (mm) moves any point of the arm between two samples
STEP_RAD = math.radians(0.5)  #: and no joint more than this
# how far the links beyond each joint reach from its axis at most (mm): the sum of the segment
# lengths after it (docs/KINEMATICS.md §2) and the largest radius; the tool is added per path
_LEVER_LIST = [v + 60.0 for v in (576.1, 576.1, 376.1, 61.5, 61.5, 0.0)]
# the check runs point by point (plain floats) on a path of at most this many samples when numpy
# is loaded already, on any path when it is not: importing numpy costs a one-off command ~100 ms,
# more than the check of a path of thousands of samples (tests/bench/bench_keepout.py)
POINTWISE_SAMPLES = 64
_COARSE = 8  # rows between two the pointwise check looks at first
_BASE_CONTACT_TOL = 1e-6  # mm: a solid whose top is this close to z = 0 is what the base stands on


class SceneError(ValueError):
    """A scene that cannot be used; `path` names the key (e.g. ``objects.post.cylinder.radius``)."""

    def __init__(self, path: str, message: str) -> None:
        super().__init__(f"{path}: {message}" if path else message)
        self.path = path
        self.message = message


class Obstacle(Record):
    __slots__ = ("name", "solid", "allow_tool")

    def __init__(self, name: str, solid: Solid, allow_tool: bool = False) -> None:
        self.name, self.solid, self.allow_tool = name, solid, allow_tool


class Scene(Record):
    """The named solids, the margin (mm) kept clear of each, the tool capsule's radius (None: the
    default) and where it was read from (not part of its value). Records, not dataclasses: a
    one-off move would pay for the dataclasses import (records.py)."""

    __slots__ = ("objects", "margin", "tool_radius", "source")

    def __init__(self, objects: tuple[Obstacle, ...] = (), margin: float = 0.0, tool_radius: float | None = None,
                 source: str = "") -> None:
        self.objects, self.margin, self.tool_radius, self.source = objects, margin, tool_radius, source

    def _record_values(self) -> tuple:
        return self.objects, self.margin, self.tool_radius

    def names(self) -> list[str]:
        return [o.name for o in self.objects]


class Contact(Record):
    """Where a path first comes closer to an object than the margin allows: the sample (index
    into the path's samples), fraction (0 at the start of the path, 1 at its end), link, obstacle,
    point (on the link's axis, nearest the object; mm, base frame), clearance (mm, surface to
    surface at the sample; negative: inside) and margin (the scene's, plus half the sampling step)."""

    __slots__ = ("sample", "fraction", "link", "obstacle", "point", "clearance", "margin")

    def __init__(self, sample: int, fraction: float, link: str, obstacle: str, point: tuple[float, float, float],
                 clearance: float, margin: float = 0.0) -> None:
        self.sample, self.fraction, self.link, self.obstacle = sample, fraction, link, obstacle
        self.point, self.clearance, self.margin = point, clearance, margin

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
    (a, b), = solids.segments_at([0.0] * 6)[solids.BASE:solids.BASE + 1]
    radius = solids.LINKS[solids.BASE][1]
    d = (b[0] - a[0], b[1] - a[1], b[2] - a[2])
    reach = _box_of((a, b), radius + scene.margin)
    for ob in scene.objects:
        if _under_base(ob) or not _overlap(reach, _flat(ob.solid.extent())):  # boxes apart: clear
            continue
        if nearest_on_segment(ob.solid, a, d)[0] - radius < scene.margin:
            raise SceneError(f"objects.{ob.name}", "overlaps the arm's base (it stands at the origin, "
                             f"{radius:g} mm around the J1 axis, up to the shoulder)")


def _under_base(ob: Obstacle) -> bool:
    return ob.solid.top() <= _BASE_CONTACT_TOL


# --------------------------------------------------------------------------
# Paths


def tool_length(tcp_offset: Sequence[float] | None) -> float:
    """How far the TCP is from the flange (mm)."""
    return 0.0 if tcp_offset is None else math.sqrt(sum(float(v) ** 2 for v in tcp_offset[:3]))


Row = list[float]


def _between(a: Sequence[float], b: Sequence[float], reach: float) -> list[Row]:
    """Rows from `a` (included) towards `b` (not), linearly in joint space, so that between two
    of them (and the last and `b`) no point of the arm moves more than STEP_MM (a point moves at
    most the sum over joints of the joint's turn times its distance from that joint's axis) and
    no joint more than STEP_RAD."""
    delta = [float(y) - float(x) for x, y in zip(a, b)]
    moved = sum(abs(d) * (lever + reach) for d, lever in zip(delta, _LEVER_LIST))
    k = max(math.ceil(max(moved / STEP_MM, max(abs(d) for d in delta) / STEP_RAD)), 1)
    start = [float(x) for x in a]
    return [start] + [[x + d * (j / k) for x, d in zip(start, delta)] for j in range(1, k)]


def densify(q: np.ndarray, tcp_offset: Sequence[float] | None = None) -> np.ndarray:
    """_through for a numpy array of joint rows (a stream's targets, many at once): the same
    rule, vectorised (tests/kinematics/test_keepout_pointwise.py holds the two to one answer)."""
    import numpy as np

    q = np.atleast_2d(np.asarray(q, dtype=float))
    if len(q) < 2:
        return q
    dq = np.abs(np.diff(q, axis=0))
    need = np.maximum(dq @ (np.array(_LEVER_LIST) + tool_length(tcp_offset)) / STEP_MM, dq.max(axis=1) / STEP_RAD)
    steps = np.maximum(np.ceil(need), 1).astype(int)
    if (steps == 1).all():
        return q
    pieces = [q[i] + (np.arange(k) / k)[:, None] * (q[i + 1] - q[i]) for i, k in enumerate(steps)]
    return np.concatenate([*pieces, q[-1:]], axis=0)


def _through(rows: Sequence[Sequence[float]], tcp_offset: Sequence[float] | None) -> list[Row]:
    """Joint rows with rows put in between wherever two neighbours are farther apart than the
    sampling bound."""
    reach = tool_length(tcp_offset)
    out: list[Row] = []
    for a, b in zip(rows[:-1], rows[1:]):
        out.extend(_between(a, b, reach))
    out.append([float(v) for v in rows[-1]])
    return out


def moved_at_most(a: Sequence[float], b: Sequence[float], tcp_offset: Sequence[float] | None = None) -> float:
    """A bound (mm) on how far any point of the arm is between joints `a` and `b` (the bound the
    sampling keeps, in plain floats: the simulator asks it every tick)."""
    reach = tool_length(tcp_offset)
    return sum(abs(y - x) * (lever + reach) for x, y, lever in zip(a, b, _LEVER_LIST))


def thin(q: np.ndarray, tcp_offset: Sequence[float] | None = None) -> np.ndarray:
    """Indices of rows of a dense path (a simulator's ticks) that keep the sampling bound: between
    two kept rows no point of the arm moves more than STEP_MM (unless two neighbouring rows are
    already farther apart), always the first and the last."""
    import numpy as np

    q = np.atleast_2d(np.asarray(q, dtype=float))
    n = len(q)
    if n <= 2:
        return np.arange(n)
    dq = np.abs(np.diff(q, axis=0))
    moved = np.maximum(dq @ (np.array(_LEVER_LIST) + tool_length(tcp_offset)) / STEP_MM, dq.max(axis=1) / STEP_RAD)
    bucket = np.floor(2.0 * np.concatenate(([0.0], np.cumsum(moved)))).astype(np.int64)
    last_of_bucket = np.nonzero(bucket[1:] != bucket[:-1])[0]  # the last row of each half-step
    keep = np.zeros(n, dtype=bool)  # a mask, not np.unique: this runs over every tick of a rehearsal
    keep[[0, n - 1]] = True
    keep[last_of_bucket] = True
    keep[last_of_bucket + 1] = True
    return np.nonzero(keep)[0]


def joint_path(start: Sequence[float], end: Sequence[float],
               tcp_offset: Sequence[float] | None = None) -> list[Row]:
    """Samples of a joint move (straight in joint space, as the controller moves the joints)."""
    return _through([start, end], tcp_offset)


def line_path(start_joints: Sequence[float], start_pose: Sequence[float], end_pose: Sequence[float],
              tcp_offset: Sequence[float] | None = None) -> list[Row] | None:
    """Samples of a straight-line move from `start_joints` (at `start_pose`) to `end_pose`: IK
    of points along the line, each seeded with the one before (as the controller steps it,
    profiles.CartesianLine.ik_at). None where the line leaves the arm's reach (the motion checks
    say so on their own)."""
    from .arm import JOINT_LIMITS
    from .profiles import CartesianLine

    line = CartesianLine(start_pose, end_pose)
    n = max(2, math.ceil(max(line.length / STEP_MM, line.angle / STEP_RAD)) + 1)
    rows = [[float(v) for v in start_joints]]
    for i in range(n):
        q = line.joints_at(i / (n - 1), rows[-1], tcp_offset, JOINT_LIMITS)
        if q is None:
            return None
        rows.append(q)
    return _through(rows, tcp_offset)


def points_path(start_joints: Sequence[float], poses: Sequence[Sequence[float]],
                tcp_offset: Sequence[float] | None = None) -> list[Row] | None:
    """Samples through Cartesian poses one after another (an arc or circle, already sampled):
    each consecutive pair a straight line."""
    rows = [[float(v) for v in start_joints]]
    for a, b in zip(poses[:-1], poses[1:]):
        part = line_path(rows[-1], a, b, tcp_offset)
        if part is None:
            return None
        rows.extend(part[1:])
    return rows


def pose_of(joints: Sequence[float], tcp_offset: Sequence[float] | None = None) -> list[float]:
    """The TCP pose (mm, rad, base frame) at `joints`."""
    from .arm import _fk_tcp
    from .rotations import _rpy_of9

    R, p = _fk_tcp(list(joints), None if tcp_offset is None else list(tcp_offset))
    return [*p, *_rpy_of9(R)]


def to_base(pose: Sequence[float], world: Sequence[float]) -> list[float]:
    """A pose in the user's frame in the base frame (user = W . base, docs/PROTOCOL.md §15.15):
    W^-1 . P, whose rotation is Rw^T Rp and position Rw^T (p - pw)."""
    if not any(world):
        return list(pose[:6])
    from .rotations import _mul9, _rotv, _rpy9, _rpy_of9

    w0, w1, w2, w3, w4, w5, w6, w7, w8 = _rpy9(*(float(v) for v in world[3:6]))
    back = (w0, w3, w6, w1, w4, w7, w2, w5, w8)  # Rw^T
    p = _rotv(back, [float(pose[i]) - float(world[i]) for i in range(3)])
    return [*p, *_rpy_of9(_mul9(back, _rpy9(*(float(v) for v in pose[3:6]))))]


def rpy_pose(pose: Sequence[float], axis_angle: bool) -> list[float]:
    """A pose with roll, pitch, yaw, from one with a rotation vector when `axis_angle`."""
    if not axis_angle:
        return [float(v) for v in pose[:6]]
    from .rotations import axis_angle_to_rpy

    return [*(float(v) for v in pose[:3]), *axis_angle_to_rpy(*pose[3:6])]


def tool_frame_end(start_pose: Sequence[float], delta: Sequence[float]) -> list[float]:
    """Where a move of `delta` (mm, rad) in the tool frame from `start_pose` ends (base frame)."""
    from .geometry import compose_tool

    return compose_tool([float(v) for v in start_pose[:6]], [float(v) for v in delta[:6]])


def arc_path(start_joints: Sequence[float], start_pose: Sequence[float], pose1: Sequence[float],
             pose2: Sequence[float], percent: float, tcp_offset: Sequence[float] | None = None) -> list[Row] | None:
    """Samples of `percent` of the circle through the start, pose1 and pose2 (an arc is the share
    that ends at pose2), the orientation turning from the start's to pose2's: None where no circle
    passes (three points on a line) or the IK cannot follow it."""
    from .geometry import arc_points, circle_through
    from .rotations import _quat_of9, _rot9_of_quat, _rpy9, _rpy_of9, quat_slerp

    circle = circle_through(start_pose[:3], pose1[:3], pose2[:3])
    if circle is None:
        return None
    sweep = min(percent / 100.0 * 2.0 * math.pi, 2.0 * math.pi)
    points = arc_points(circle, sweep, step=math.radians(1.0))
    q0, q2 = _quat_of9(_rpy9(*start_pose[3:6])), _quat_of9(_rpy9(*pose2[3:6]))
    poses = [[*p, *_rpy_of9(_rot9_of_quat(quat_slerp(q0, q2, i / max(len(points) - 1, 1))))]
             for i, p in enumerate(points)]
    return points_path(start_joints, poses, tcp_offset)


# --------------------------------------------------------------------------
# The check


_CHUNK = 64  # samples whose boxes are tested together before any sample is


def _hits(scene: Scene, q: np.ndarray, tcp_offset: Sequence[float] | None):
    """For each object, every (sample, link) closer than the margin: (object index, samples,
    links, clearances, nearest points), the samples ascending."""
    import numpy as np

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
    import numpy as np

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


def first_contact(scene: Scene, joints: Sequence[Sequence[float]] | np.ndarray,
                  tcp_offset: Sequence[float] | None = None) -> Contact | None:
    """The first contact along the path, or None when it is clear: point by point when that is
    cheaper (POINTWISE_SAMPLES), else vectorised; the same verdict either way."""
    import sys

    if "numpy" not in sys.modules or len(joints) <= POINTWISE_SAMPLES:
        return first_contact_pointwise(scene, joints, tcp_offset)
    found = contacts(scene, joints, tcp_offset, first_only=True)  # type: ignore[arg-type]
    return found[0] if found else None


def first_contact_pointwise(scene: Scene, joints: Sequence[Sequence[float]] | np.ndarray,
                            tcp_offset: Sequence[float] | None = None) -> Contact | None:
    """contacts(..., first_only=True)[0] worked out one sample at a time in plain floats (no
    numpy): the first sample closer than the margin to an object, the first such object in the
    scene's order, the link nearest it there. The same pruning, all conservative: a pair whose
    boxes over the whole path are apart, a sample whose link box is apart, a segment whose
    midpoint is farther than half its length (docs/KINEMATICS.md §8)."""
    rows = joints.tolist() if hasattr(joints, "tolist") else joints
    if not scene.objects or not len(rows):
        return None
    margin = scene.margin
    radii = [r + 0.5 * STEP_MM for _, r in solids.LINKS]
    if scene.tool_radius is not None:
        radii[solids.TOOL] = scene.tool_radius + 0.5 * STEP_MM
    from .arm import _offset_parts

    offset = _offset_parts(tcp_offset)
    n = len(rows)
    if n > 2 * _COARSE:
        # a coarse look first: the capsules at every _COARSE-th row, grown by half the most any
        # point of the arm travels between two of them (at every row in between, each point is
        # within that of where it is at the nearer of the two); no object near them: clear
        picks = [*range(0, n - 1, _COARSE), n - 1]
        steps = [moved_at_most(a, b, tcp_offset) for a, b in zip(rows[:-1], rows[1:])]
        grow = 0.5 * max(sum(steps[a:b]) for a, b in zip(picks[:-1], picks[1:]))
        coarse = [solids.segments_with(rows[i], offset) for i in picks]
        if not any(_near_pairs(scene, coarse, [r + grow for r in radii])):
            return None
    segs = [solids.segments_with(q, offset) for q in rows]
    pairs = _near_pairs(scene, segs, radii)
    if not any(pairs):
        return None
    for i, sample in enumerate(segs):
        for o, near in enumerate(pairs):
            best: tuple[float, int, tuple[float, float, float]] | None = None
            for link, solid, box in near:
                a, b = sample[link]
                r = radii[link]
                if not _overlap(_box_of((a, b), r), box):
                    continue
                d = (b[0] - a[0], b[1] - a[1], b[2] - a[2])
                half = 0.5 * math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
                mid = solid.sdf(a[0] + 0.5 * d[0], a[1] + 0.5 * d[1], a[2] + 0.5 * d[2])
                if mid - half - r >= margin:
                    continue
                dist, t = nearest_on_segment(solid, a, d, FLOATS)
                clearance = dist - r
                if clearance < margin and (best is None or clearance < best[0]):
                    best = (clearance, link, (a[0] + t * d[0], a[1] + t * d[1], a[2] + t * d[2]))
            if best is not None:
                clearance, link, point = best
                return Contact(i, i / max(n - 1, 1), solids.NAMES[link], scene.objects[o].name, point,
                               clearance + 0.5 * STEP_MM, margin + 0.5 * STEP_MM)
    return None


def _near_pairs(scene: Scene, segs: list, radii: Sequence[float]) -> list[list[tuple[int, Solid, tuple[float, ...]]]]:
    """Per object, the (link, solid, the object's box grown by the margin) whose link's box over
    all of `segs` (each grown by its radius) meets that box; the links never tested left out."""
    reach = [_box_of([p for sample in segs for p in sample[link]], radii[link]) for link in range(len(radii))]
    pairs = []
    for ob in scene.objects:
        lo, hi = ob.solid.extent()
        box = (*(v - scene.margin for v in lo), *(v + scene.margin for v in hi))
        links = [link for link in range(len(radii))
                 if not (link == solids.BASE and _under_base(ob)) and not (link == solids.TOOL and ob.allow_tool)
                 and _overlap(reach[link], box)]
        pairs.append([(link, ob.solid, box) for link in links])
    return pairs


def _box_of(points: Sequence[Sequence[float]], grow: float) -> tuple[float, ...]:
    """(x lo, y lo, z lo, x hi, y hi, z hi) of the points, grown by `grow`."""
    xs, ys, zs = zip(*points)
    return (min(xs) - grow, min(ys) - grow, min(zs) - grow, max(xs) + grow, max(ys) + grow, max(zs) + grow)


def _flat(extent: tuple[tuple[float, float, float], tuple[float, float, float]]) -> tuple[float, ...]:
    return (*extent[0], *extent[1])


def _overlap(a: tuple[float, ...], b: tuple[float, ...]) -> bool:
    return a[0] <= b[3] and a[1] <= b[4] and a[2] <= b[5] and b[0] <= a[3] and b[1] <= a[4] and b[2] <= a[5]


def first_contact_dense(scene: Scene, joints: np.ndarray,
                        tcp_offset: Sequence[float] | None = None) -> tuple[int, Contact] | None:
    """first_contact of a dense path (a simulator's ticks) tested on the rows `thin` keeps: the
    index of the last row known clear (-1: none) and the contact, or None when it is clear."""
    import numpy as np

    q = np.atleast_2d(np.asarray(joints, dtype=float))
    keep = thin(q, tcp_offset)
    hit = first_contact(scene, q[keep], tcp_offset)
    if hit is None:
        return None
    return (int(keep[hit.sample - 1]) if hit.sample > 0 else -1), hit
