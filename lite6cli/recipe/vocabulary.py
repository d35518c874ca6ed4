"""The step vocabulary: one `Action` record per recipe action, everything that action means.

A record names the action's reader (YAML node -> `Op`), its executor (`Op`
-> frames on an `Arm`), its time estimate, whether it goes through the
controller's queue, whether it is motion (may blend), how a recording
writes it as a step, and what the runner, the resume and the picture ask of
it: where it ends (`resolve`), what it switches, whether it clears an error. The actions themselves live in `recipe/vocab/`, one
module per family, and register here when imported; this module never
imports them, so the runner, the validator, the estimator and the shell's
recorder all consult one table without import cycles. `repeat:` and
`call:` shape the expansion and live in validate.py (`STRUCTURE`).

Adding an action is one module in `recipe/vocab/` (and its line in
recipes/README.md's table): tests/recipe/test_vocabulary.py checks both.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .actions import Context, Planned
    from .estimate import Predictor
    from .loader import Node, Scalar
    from .model import Op
    from .validate import Expander, Frame

Reader = Callable[["Expander", "Frame", "Node", "Scalar"], None]  # records problems or emits one Op
Executor = Callable[["Context", "Op"], None]
Estimator = Callable[["Predictor", "Op", float], float]  # (the model, the step, --speed-scale) -> seconds
Writer = Callable[..., Any]  # typed values -> the step's value in the recipe format (plain data)
Resolver = Callable[["Context", "Op", "Planned | None"], "Planned"]  # (ctx, step, queued before it) -> its end
Arrival = Callable[["Context", "Op"], "list[float] | None"]  # the pose a step ends at wherever it starts
Resumer = Callable[["Op", "dict[str, Any]"], "Op"]  # (step, its resolved target) -> the step that finishes it
NOT_RECORDABLE = None  # `Action.write` of an action the shell has no command for


@dataclass(frozen=True, slots=True)
class Action:
    name: str
    read: Reader
    execute: Executor
    estimate: Estimator
    queued: bool  # goes through the controller's queue: the runner waits for the queue after it
    motion: bool  # puts motion into the queue; only these may blend into the next
    write: Writer | None  # a recording's step value from typed values, or NOT_RECORDABLE
    # motion: where the step ends, resolved once when it is queued behind `start` (the record of
    # the motion queued before it, or None: the arm's pose), checked, written to a checkpoint ...
    resolve: Resolver | None = None
    # ... and the step a resumed run sends instead, to finish it as the recipe meant
    resume: Resumer | None = None
    # an arc stopped partway is refused on resume, unless the arm is already where it ends
    arrives: Arrival | None = None
    follows_blend: bool = True  # motion that may be queued behind a blended move (not: it needs its start)
    switch: bool = False  # switches a tool or an output: the picture labels where
    recovers: bool = False  # may clear the controller's error: handlers after it run on a ready arm
    message: str | None = None  # the argument a progress event repeats as its "message"

    def step_text(self, value: Any) -> str:
        """One line of a recipe's `steps:` list, in YAML flow style."""
        return f"  - {self.name}: {flow(value)}"


ACTIONS: dict[str, Action] = {}


def register(*actions: Action) -> None:
    for action in actions:
        if action.name in ACTIONS:
            raise RuntimeError(f"recipe action {action.name} is registered twice")
        ACTIONS[action.name] = action


def get(name: str) -> Action:
    try:
        return ACTIONS[name]
    except KeyError:
        raise KeyError(f"no recipe action {name!r} (is lite6cli.recipe.vocab imported?)") from None


def instant(model: Predictor, op: Op, scale: float) -> float:
    """The estimate of a step that takes no time of its own."""
    return 0.0


# -- a small YAML emitter: flow style, plain data only ----------------------------------------
def rounded(v: float) -> float:
    r = round(float(v), 6)
    return 0.0 if r == 0 else r


def _number(v: float | int) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    r = rounded(v)
    return str(int(r)) if r == int(r) and abs(r) < 1e15 else repr(r)


def quote(s: str) -> str:
    return json.dumps(s)  # a JSON string is a YAML string


def flow(value: Any) -> str:
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {flow(v)}" for k, v in value.items()) + "}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(flow(v) for v in value) + "]"
    if isinstance(value, (int, float)):
        return _number(value)
    if isinstance(value, str) and value.replace("_", "a").replace("-", "a").replace(".", "a").isalnum():
        return value
    return quote(str(value))
