"""`lite6 view RECIPE`'s path: the rehearsal (simcheck.Trace) as plot/viewscene.py's PathView.

The same rehearsal and the same path as `recipe plot` (recipe/pathplot.py), so the page and
the picture agree: each step's end a labelled point, the step that fails and its target in red,
each contact with the keep-out scene a red point and its step's path red, and the joints of
every sample, for the ghost arm the page scrubs along. `lite6 view RECIPE` and `recipe check
--view` both draw what this gives.
"""

from __future__ import annotations

import os

from ..plot.keepout import contact_label
from ..plot.viewscene import PathView, path_view
from .model import Plan
from .pathplot import pose_name, scene
from .simcheck import CheckResult


def view(plan: Plan, result: CheckResult, display: str | None = None) -> PathView:
    """The whole rehearsal of `plan` (checked with trace=True) as the page draws it."""
    trace = result.trace
    if trace is None:
        raise ValueError("the rehearsal was run without a trace")
    picture = scene(plan, result, display=display)
    # steps that end at the same point (a loop's passes) share one label: "5, 16 pick"
    at: dict[tuple[int, int, int], list[int]] = {}
    where: dict[tuple[int, int, int], list[float]] = {}
    for i, (_, pose) in sorted(trace.ends.items()):
        if plan.steps[i].action.startswith("move_"):
            key = (round(pose[0]), round(pose[1]), round(pose[2]))
            at.setdefault(key, []).append(i)
            where.setdefault(key, pose)
    ends = [(_label(plan, steps), where[key], False, steps) for key, steps in at.items()]
    contacts = [(contact_label(c, _step(plan, i)), c.point) for i, c in result.contacts]
    notes = [*picture.notes, *(f"{_step(plan, i)}: {c.describe()}" for i, c in result.contacts)]
    return path_view(picture.title, picture.segments, picture.markers, trace.joints, trace.step, ends,
                     notes, red_steps=[i for i, _ in result.contacts], contacts=contacts)


def _label(plan: Plan, indexes: list[int]) -> str:
    """A point's label: the numbers of the steps ending there, and the named pose (kept short:
    the 3D client's text cannot show every character a step's label may hold)."""
    op = plan.steps[indexes[0]]
    name = pose_name(op.label, op.action)
    numbers = ", ".join(str(i + 1) for i in indexes)
    return f"{numbers} {name}" if name else numbers


def _step(plan: Plan, index: int) -> str:
    """`step 4 (name.yaml:12)` (the page is narrow: no folders), or `the start` for a contact
    before the first step moves."""
    if not 0 <= index < len(plan.steps):
        return "the start"
    mark = plan.steps[index].mark
    return f"step {index + 1} ({os.path.basename(mark.file)}:{mark.line})"
