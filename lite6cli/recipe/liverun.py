"""A run's progress as the record `lite6 view RECIPE` follows (app/runrecord.py).

`Recorded` wraps the run's own progress display (recipe/progress.py): every event goes on to it,
and the record is rewritten when the step the arm is on changes. With blends several steps are
queued at once: the step the arm is on is the first one sent and not yet finished, not the last
one sent. `at` is the motion step whose end the arm is going to, or, during a step that does not
move (a wait, the gripper), the motion step it last reached: the point the view highlights.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping
from typing import Any

from ..app import runrecord
from . import program as P
from . import vocabulary
from .model import Op, Plan
from .runner import Events, Runner


class Recorded(Events):
    """`inner`'s events, and the record at `path` kept up to date for a run of `plan` on `target`."""

    def __init__(self, inner: Events, path: str, plan: Plan, target: str,
                 store: Callable[[], Mapping[str, Any]] = dict) -> None:
        self.inner, self.path, self.plan, self.store = inner, path, plan, store
        self.head = {"pid": os.getpid(), "recipe": os.path.realpath(plan.path), "digest": plan.digest,
                     "target": target, "steps": len(plan.steps)}
        self.flight: list[Op] = []  # sent, not yet finished, in the order sent
        self.shown: Op | None = None  # the step the record names
        self.reached: Op | None = None  # the last motion step that finished
        self.state = "starting"
        self.failed = False  # the record could not be written: the run goes on without it

    def _write(self, **extra: Any) -> None:
        if self.failed:
            return
        op = self.shown
        data: dict[str, Any] = {**self.head, "state": self.state, **extra}
        if op is not None:
            moving = vocabulary.get(op.action).motion
            at = op if moving else self.reached
            data.update(step=op.index + 1, label=op.label, where=op.where, action=op.action,
                        path=P.describe_path(op.trail, op.mark.line, self.store()) if op.trail else op.where,
                        at=at.index + 1 if at is not None else None)
        try:
            runrecord.write(self.path, data)
        except OSError:
            self.failed = True  # a full disk: the view shows less, the arm is not stopped for it

    def _follow(self) -> None:
        op = self.flight[0] if self.flight else self.shown
        if op is not self.shown:
            self.shown = op
            self._write()

    # -- the events, each passed on ------------------------------------------------------------
    def begin(self, plan: Plan, start: int, estimates: list[float]) -> None:
        self.inner.begin(plan, start, estimates)
        self.state = "running"
        self._write()

    def started(self, index: int, op: Op) -> None:
        self.inner.started(index, op)
        self.flight.append(op)
        self._follow()

    def finished(self, index: int, op: Op, duration: float) -> None:
        self.inner.finished(index, op, duration)
        self.flight = [o for o in self.flight if o is not op]
        if vocabulary.get(op.action).motion:
            self.reached = op
        self._follow()

    def message(self, op: Op, text: str) -> None:
        self.inner.message(op, text)

    def stopped(self, index: int, op: Op, reason: str, arm_stopped: bool) -> None:
        self.inner.stopped(index, op, reason, arm_stopped)
        self.state, self.shown = "stopped", op
        self._write(reason=reason)

    def end(self, elapsed: float, steps_run: int) -> None:
        self.inner.end(elapsed, steps_run)
        self.state = "completed"
        self.flight.clear()
        self._write(steps_run=steps_run)

    def handler(self, kind: str, op: Op, duration: float) -> None:
        self.inner.handler(kind, op, duration)

    def note(self, text: str) -> None:
        self.inner.note(text)

    def problem(self, text: str) -> None:
        self.inner.problem(text)

    def close(self, runner: Runner | None = None) -> None:
        """The run is over however it ended (the inner display is closed by its owner); `runner`
        says whether a run that went to its end stopped early (a cycle's end, a `stop` step). A
        record still saying "running" would be untrue."""
        stopped = None
        if runner is not None:
            stopped = ("stopped at the end of a cycle" if runner.cycle_stop
                       else str(runner.ended_by) if runner.ended_by is not None else None)
        if stopped is not None and self.state == "completed":
            self.state = "stopped"
            self._write(reason=stopped)
        elif self.state in ("starting", "running"):
            self.state = "ended"
            self._write()

def recorded(inner: Events, environ: Mapping[str, str], plan: Plan, target: str,
             store: Callable[[], Mapping[str, Any]] = dict) -> Recorded:
    """`inner`'s events, and the record of this run of `plan` on `target` kept where `lite6 view
    RECIPE` looks for it (every way to run a recipe: `lite6 run`, the shell, the Python API)."""
    return Recorded(inner, runrecord.record_path(environ, str(plan.path), target), plan, target, store)
