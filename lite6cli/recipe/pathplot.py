"""`recipe plot`'s picture: the rehearsal's own path (simcheck.Trace) as a plot Scene.

The path is what the simulated controller did, tick by tick: blends cut their
corners, arcs curve, joint moves bow, exactly as `lite6 run` would move the arm.
Named poses are labelled where a move to them ends, gripper/vacuum/IO steps
where they switch, and the step that fails is drawn red with its file:line.
"""

from __future__ import annotations

import math
import os
import re

import numpy as np

from ..kinematics.arm import JOINT_LIMITS
from ..plot.scene import Marker, Scene, Segment, Series, simplify
from . import vocabulary
from .model import Plan
from .simcheck import CheckResult

TOLERANCE = 0.1  # mm: every sample of the rehearsal lies this near the path drawn
_NAME = re.compile(r"[A-Za-z_][\w.-]*")


def _xyz(pose) -> tuple[float, float, float]:
    return (float(pose[0]), float(pose[1]), float(pose[2]))


def pose_name(label: str, action: str) -> str | None:
    """The named pose a move goes to, from its label (`move_line pick`), None for numbers or an
    offset from a name (those are not the pose itself)."""
    target = label[len(action):].strip()
    return target if _NAME.fullmatch(target) else None


def scene(plan: Plan, result: CheckResult, first: int = 0, last: int | None = None,
          display: str | None = None, joints: bool = False, keepout: object = None) -> Scene:
    """Steps first..last (0-based, inclusive) of the rehearsal as a Scene; with a `keepout` scene
    (kinematics.keepout.Scene) its solids too, and the contacts of the steps shown in red."""
    trace = result.trace
    steps = plan.steps
    last = len(steps) - 1 if last is None else last
    shown = f" (steps {first + 1}-{last + 1} of {len(steps)})" if (first, last) != (0, len(steps) - 1) else ""
    name = display if display and not os.path.isabs(display) else os.path.basename(str(plan.path))
    out = Scene(title=f"{plan.name}: {name}{shown}, as rehearsed on the simulator")  # no absolute path
    failed = result.failed_step
    if result.failure is not None and failed is not None and first <= failed <= last:
        op = steps[failed] if failed < len(steps) else None
        cause = result.failure.__cause__ or result.failure
        out.notes.append(f"step {failed + 1} ({op.where if op else 'setup'}, {op.label if op else ''}) "
                         f"fails: {cause}")
    # the samples of the steps shown, each step's stretch starting where the one before ended
    step = np.asarray(trace.step, dtype=int)
    picked = np.flatnonzero((step >= first) & (step <= last))
    before = np.flatnonzero(step < first)
    start_k = int(before[-1]) if len(before) else (int(picked[0]) if len(picked) else 0)
    if len(picked):
        runs = np.flatnonzero(np.diff(step[picked])) + 1  # where a run of one step's samples begins
        heads = np.concatenate(([start_k], picked[runs - 1]))  # the sample before each run
        order = np.insert(picked, np.concatenate(([0], runs)), heads)
        bounds = [*(runs + np.arange(1, len(runs) + 1)), len(order)]
        spans = list(zip([0, *bounds[:-1]], bounds))
        xyz = np.asarray(trace.pose, dtype=float)[:, :3]
        for (a, _), points in zip(spans, simplify(xyz[order], spans, TOLERANCE)):
            s = int(step[order[a + 1]])
            out.segments.append(Segment(steps[s].action if steps[s].action.startswith("move_") else "move_line",
                                        points, s, failed=(s == failed and result.failure is not None)))
    if trace.pose:
        out.markers.append(Marker("start", _xyz(trace.pose[start_k]), "start"))
    for index in range(first, last + 1):
        op = steps[index]
        end = trace.ends.get(index)
        if end is None:
            continue
        if vocabulary.get(op.action).switch:
            out.markers.append(Marker("io", _xyz(end[1]), op.label))
        elif op.action.startswith("move_"):
            pose = pose_name(op.label, op.action)
            if pose:
                out.markers.append(Marker("pose", _xyz(end[1]), pose))
    if result.failure is not None and failed is not None and first <= failed <= last and trace.pose:
        op = steps[failed] if failed < len(steps) else None
        where = trace.pose[-1]
        out.markers.append(Marker("fail", _xyz(where), f"{op.where}: {op.label}" if op else "setup"))
        # where it was going: its record's end (a tool or relative step too), else its pose
        target = (result.failed_target or {}).get("pose") or (op.args.get("pose") if op is not None else None)
        if target is not None:
            out.markers.append(Marker("fail", _xyz(target), f"target of {op.where}"))
    elif len(picked):
        out.markers.append(Marker("end", _xyz(trace.pose[picked[-1]]), "end"))
    out.fence = tuple(float(v) for v in trace.fence) if trace.fence else None
    if keepout is not None:
        _add_keepout(out, plan, result, keepout, first, last)
    if joints:
        ks = np.concatenate(([start_k], picked)).astype(int)
        t = np.asarray(trace.t)[ks].tolist()
        deg = np.degrees(np.asarray(trace.joints, dtype=float).reshape(-1, 6)[ks]).T.tolist()
        lines = {f"j{j + 1}": deg[j] for j in range(6)}
        limits = {f"j{j + 1}": (math.degrees(lo), math.degrees(hi)) for j, (lo, hi) in enumerate(JOINT_LIMITS)}
        out.series = [Series(f"J{j + 1}", "deg", t, {f"j{j + 1}": lines[f"j{j + 1}"]},
                             {f"j{j + 1}": limits[f"j{j + 1}"]}) for j in range(6)]
    return out


def _add_keepout(out: Scene, plan: Plan, result: CheckResult, keepout: object, first: int, last: int) -> None:
    """The scene's solids, and each contact of steps first..last as a red point labelled with the
    link, the object and the step (file:line), in the picture's frame."""
    from ..plot.keepout import contact_marker, solids

    total = len(plan.steps)
    shown = [(i, c) for i, c in result.contacts if first <= i <= last or i < 0]
    out.solids = solids(keepout, result.world_offset, touched=[c.obstacle for _, c in shown])
    for index, contact in shown:
        op = plan.steps[index] if 0 <= index < total else None
        where = f"step {index + 1} ({os.path.basename(op.where)})" if op else "the start"  # short: a label
        out.markers.append(contact_marker(contact, result.world_offset, where))
    if shown:
        out.notes.append(f"{len(shown)} contact{'s' if len(shown) != 1 else ''} with the scene, in red "
                         "(`recipe check` lists them)")
