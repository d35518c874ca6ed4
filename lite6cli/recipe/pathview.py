"""`lite6 view RECIPE`'s path: the rehearsal (simcheck.Trace) as plot/viewscene.py's PathView.

The same rehearsal and the same path as `recipe plot` (recipe/pathplot.py), so the page and
the picture agree: each step's end a labelled point, the step that fails and its target in red,
and the joints of every sample, for the ghost arm the page scrubs along.
"""

from __future__ import annotations

from ..plot.viewscene import PathView, path_view
from .model import Plan
from .pathplot import scene
from .simcheck import CheckResult


def view(plan: Plan, result: CheckResult, display: str | None = None) -> PathView:
    """The whole rehearsal of `plan` (checked with trace=True) as the page draws it."""
    trace = result.trace
    if trace is None:
        raise ValueError("the rehearsal was run without a trace")
    picture = scene(plan, result, display=display)
    ends = [(f"{i + 1} {plan.steps[i].label}", pose, False)
            for i, (_, pose) in sorted(trace.ends.items()) if plan.steps[i].action.startswith("move_")]
    return path_view(picture.title, picture.segments, picture.markers, trace.joints, trace.step, ends,
                     picture.notes)
