"""A `lite6 log` file (app/reportlog.py) as a Scene: the logged TCP path and values over time."""

from __future__ import annotations

import math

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


def series(log: Log) -> list[Series]:
    c, u = log.columns, log.units
    t = [float(v) for v in c["t"]]
    out: list[Series] = []
    if log.has("j1", "j2", "j3", "j4", "j5", "j6"):
        names = [f"j{j}" for j in range(1, 7)]
        out.append(Series("joints", u["j1"], t, {n: c[n] for n in names}, _limits(u["j1"])))
    if log.has("x", "y", "z"):
        out.append(Series("TCP position", "mm", t, {n: c[n] for n in ("x", "y", "z")}))
    if log.has("tcp_speed"):
        out.append(Series("TCP speed", "mm/s", t, {"tcp_speed": c["tcp_speed"]}))
    elif log.has("x", "y", "z") and len(t) > 1:  # the develop stream has no speed: from the pose
        speed = [0.0]
        for k in range(1, len(t)):
            dt = t[k] - t[k - 1]
            d = math.dist((c["x"][k], c["y"][k], c["z"][k]), (c["x"][k - 1], c["y"][k - 1], c["z"][k - 1]))
            speed.append(d / dt if dt > 0 else 0.0)
        out.append(Series("TCP speed (from pose)", "mm/s", t, {"speed": speed}))
    if log.has("ci", "co"):
        out.append(Series("controller IO", "bits", t, {"CI": c["ci"], "CO": c["co"]}, steps=True))
    return out


def scene(log: Log, display: str) -> Scene:
    out = Scene(title=f"{display}: {len(log)} rows logged")
    seg = path_segment(log)
    if seg is not None:
        out.segments.append(seg)
        out.markers += [Marker("start", seg.points[0], "start"), Marker("end", seg.points[-1], "end")]
    out.series = series(log)
    return out
