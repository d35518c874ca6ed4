"""`recipe plot`'s picture: the rehearsal's own path (simcheck.Trace) as a plot Scene.

The path is what the simulated controller did, tick by tick: blends cut their
corners, arcs curve, joint moves bow, exactly as `lite6 run` would move the arm.
Named poses are labelled where a move to them ends, gripper/vacuum/IO steps
where they switch, and the step that fails is drawn red with its file:line.
"""

from __future__ import annotations

import math
import re

from ..kinematics.arm import JOINT_LIMITS
from ..plot.scene import Marker, Scene, Segment, Series, thin
from .model import Plan
from .simcheck import CheckResult

SPACING = 0.5  # mm between drawn points
SWITCHES = ("gripper", "vacuum", "gpio")
_NAME = re.compile(r"[A-Za-z_][\w.-]*")


def _xyz(pose) -> tuple[float, float, float]:
    return (float(pose[0]), float(pose[1]), float(pose[2]))


def pose_name(label: str, action: str) -> str | None:
    """The named pose a move goes to, from its label (`move_line pick`), None for numbers or an
    offset from a name (those are not the pose itself)."""
    target = label[len(action):].strip()
    return target if _NAME.fullmatch(target) else None


def scene(plan: Plan, result: CheckResult, first: int = 0, last: int | None = None,
          display: str | None = None, joints: bool = False) -> Scene:
    """Steps first..last (0-based, inclusive) of the rehearsal as a Scene."""
    trace = result.trace
    steps = plan.steps
    last = len(steps) - 1 if last is None else last
    shown = f" (steps {first + 1}-{last + 1} of {len(steps)})" if (first, last) != (0, len(steps) - 1) else ""
    out = Scene(title=f"{plan.name}: {display or plan.path}{shown}, as rehearsed on the simulator")
    failed = result.failed_step
    if result.failure is not None and failed is not None and first <= failed <= last:
        op = steps[failed] if failed < len(steps) else None
        cause = result.failure.__cause__ or result.failure
        out.notes.append(f"step {failed + 1} ({op.where if op else 'setup'}, {op.label if op else ''}) "
                         f"fails: {cause}")
    # the samples of the steps shown, each step's stretch starting where the one before ended
    picked = [k for k, s in enumerate(trace.step) if first <= s <= last]
    before = [k for k, s in enumerate(trace.step) if s < first]
    start_k = before[-1] if before else (picked[0] if picked else 0)
    runs: list[tuple[int, list]] = []
    prev = trace.pose[start_k] if trace.pose else None
    for k in picked:
        s = trace.step[k]
        if not runs or runs[-1][0] != s:
            runs.append((s, [_xyz(prev)] if prev is not None else []))
        runs[-1][1].append(_xyz(trace.pose[k]))
        prev = trace.pose[k]
    for s, points in runs:
        out.segments.append(Segment(steps[s].action if steps[s].action.startswith("move_") else "move_line",
                                    thin(points, SPACING), s, failed=(s == failed and result.failure is not None)))
    if trace.pose:
        out.markers.append(Marker("start", _xyz(trace.pose[start_k]), "start"))
    for index in range(first, last + 1):
        op = steps[index]
        end = trace.ends.get(index)
        if end is None:
            continue
        if op.action in SWITCHES:
            out.markers.append(Marker("io", _xyz(end[1]), op.label))
        elif op.action.startswith("move_"):
            name = pose_name(op.label, op.action)
            if name:
                out.markers.append(Marker("pose", _xyz(end[1]), name))
    if result.failure is not None and failed is not None and first <= failed <= last and trace.pose:
        op = steps[failed] if failed < len(steps) else None
        where = trace.pose[-1]
        out.markers.append(Marker("fail", _xyz(where), f"{op.where}: {op.label}" if op else "setup"))
        target = op.args.get("pose") if op is not None else None
        if target is not None:  # where it was going: the target it could not reach
            out.markers.append(Marker("fail", _xyz(target), f"target of {op.where}"))
    elif picked:
        out.markers.append(Marker("end", _xyz(trace.pose[picked[-1]]), "end"))
    out.fence = tuple(float(v) for v in trace.fence) if trace.fence else None
    if joints:
        ks = [start_k] + picked if picked else [start_k]
        t = [trace.t[k] for k in ks]
        lines = {f"j{j + 1}": [math.degrees(trace.joints[k][j]) for k in ks] for j in range(6)}
        limits = {f"j{j + 1}": (math.degrees(lo), math.degrees(hi)) for j, (lo, hi) in enumerate(JOINT_LIMITS)}
        out.series = [Series(f"J{j + 1}", "deg", t, {f"j{j + 1}": lines[f"j{j + 1}"]},
                             {f"j{j + 1}": limits[f"j{j + 1}"]}) for j in range(6)]
    return out
