"""A `lite6 log` file (app/reportlog.py) as a Scene: the logged TCP path and values over time."""

from __future__ import annotations

import math
import os

from ..app.reportlog import Log
from .scene import Marker, Scene, Segment, Series, simplify

TOLERANCE = 0.1  # mm: every logged position lies this near the path drawn


def path_segment(log: Log) -> Segment | None:
    """The logged TCP path (x, y, z in mm), or None when the log has no pose."""
    if not log.has("x", "y", "z"):
        return None
    c = log.columns
    points = [(float(x), float(y), float(z)) for x, y, z in zip(c["x"], c["y"], c["z"])]
    return Segment("logged", simplify(points, [(0, len(points))], TOLERANCE)[0]) if points else None


def _limits(unit: str) -> dict[str, tuple[float, float]]:
    from ..kinematics.arm import JOINT_LIMITS

    to = (lambda v: v) if unit == "rad" else math.degrees
    return {f"j{j + 1}": (to(lo), to(hi)) for j, (lo, hi) in enumerate(JOINT_LIMITS)}


def controller_clock(t: list[float]) -> list[float]:
    """The rows' times on the controller's clock: a report stream is sent at a fixed rate, so row k
    is k periods after the first (the period the log's span shows). Arrival times are not: frames
    that queued behind a slow read arrive microseconds apart, and a speed worked out from them
    is thousands of mm/s (docs/PROTOCOL.md §7: the streams' rates)."""
    n = len(t)
    if n < 2:
        return list(t)
    period = (t[-1] - t[0]) / (n - 1)
    return [t[0] + k * period for k in range(n)]


SPEED_WINDOW = 0.2  # s: the speed from poses is the path travelled over this long, centred


def speed_from_pose(t: list[float], c: dict[str, list]) -> list[float]:
    """TCP speed (mm/s) from the poses: the path length travelled over SPEED_WINDOW of the
    controller's clock (controller_clock), centred on each row. Over a window, a sample taken a
    little early or late changes the figure by a few percent; between two rows it can double it."""
    n = len(t)
    length = [0.0]
    for k in range(1, n):
        length.append(length[-1] + math.dist((c["x"][k], c["y"][k], c["z"][k]),
                                             (c["x"][k - 1], c["y"][k - 1], c["z"][k - 1])))
    period = (t[-1] - t[0]) / (n - 1) if n > 1 else 0.0
    w = max(1, round(SPEED_WINDOW / 2 / period)) if period > 0 else 1
    out = []
    for k in range(n):
        a, b = max(0, k - w), min(n - 1, k + w)
        dt = t[b] - t[a]
        out.append((length[b] - length[a]) / dt if dt > 0 else 0.0)
    return out


def pins(name: str, words: list, count: int = 8) -> dict[str, list[float]]:
    """An IO word per row as one 0/1 trace per pin that changed (`CI0`, `CO3`): which input was on
    is read off the picture, not decoded from a number."""
    bits = [int(w) for w in words]
    out: dict[str, list[float]] = {}
    for pin in range(count):
        trace: list[float] = [(w >> pin) & 1 for w in bits]
        if len(set(trace)) > 1:
            out[f"{name}{pin}"] = trace
    return out


def series(log: Log) -> list[Series]:
    c, u = log.columns, log.units
    t = controller_clock([float(v) for v in c["t"]])
    out: list[Series] = []
    if log.has("j1", "j2", "j3", "j4", "j5", "j6"):
        names = [f"j{j}" for j in range(1, 7)]
        out.append(Series("joints", u["j1"], t, {n: c[n] for n in names}, _limits(u["j1"])))
    if log.has("x", "y", "z"):
        out.append(Series("TCP position", "mm", t, {n: c[n] for n in ("x", "y", "z")}))
    if log.has("tcp_speed"):
        out.append(Series("TCP speed (reported)", "mm/s", t, {"tcp_speed": c["tcp_speed"]}))
    elif log.has("x", "y", "z") and len(t) > 1:  # the develop stream has no speed: from the pose
        out.append(Series("TCP speed (from pose)", "mm/s", t, {"speed": speed_from_pose(t, c)}))
    if log.has("ci", "co"):
        traces = {**pins("CI", c["ci"]), **pins("CO", c["co"])}
        if traces:
            out.append(Series("controller IO", "", t, traces, steps=True, stacked=True))
    return out


def scene(log: Log, display: str) -> Scene:
    shown = os.path.basename(display) if os.path.isabs(display) else display  # no absolute path in a title
    out = Scene(title=f"{shown}: {len(log)} rows logged")
    seg = path_segment(log)
    if seg is not None:
        out.segments.append(seg)
        out.markers += [Marker("start", seg.points[0], "start"), Marker("end", seg.points[-1], "end")]
    out.series = series(log)
    return out
