"""`lite6 view RECIPE`'s path: the rehearsal (simcheck.Trace) as plot/viewscene.py's PathView.

The same rehearsal and the same path as `recipe plot` (recipe/pathplot.py), so the page and
the picture agree: each step's end a labelled point, the step that fails and its target in red,
and the joints of every sample, for the ghost arm the page scrubs along.
"""

from __future__ import annotations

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
    ends = [(_label(plan, steps), where[key], False) for key, steps in at.items()]
    return path_view(picture.title, picture.segments, picture.markers, trace.joints, trace.step, ends,
                     picture.notes)


def _label(plan: Plan, indexes: list[int]) -> str:
    """A point's label: the numbers of the steps ending there, and the named pose (kept short:
    the 3D client's text cannot show every character a step's label may hold)."""
    op = plan.steps[indexes[0]]
    name = pose_name(op.label, op.action)
    numbers = ", ".join(str(i + 1) for i in indexes)
    return f"{numbers} {name}" if name else numbers
