"""`lite6.run_recipe(path, arm=arm)`: the recipe runner behind `lite6 run`, from a script.

The recipe is validated completely before the first frame is sent (a bad one raises UsageError
with every problem); each step's start and end, messages and notes come to `on_event` as
`RecipeEvent`s. On an error or Ctrl-C the runner stops the arm first, as `lite6 run` does.
"""

from __future__ import annotations

import ctypes
import queue
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .errors import translated

if TYPE_CHECKING:
    from .arm import Arm


class RecipeEvent:
    """What happened: kind is "begin", "started", "finished", "message", "note", "stopped" or "end";
    `step` the 1-based step number (0 where none), `action` its action, `text` a message."""

    __slots__ = ("kind", "step", "action", "text", "duration")

    def __init__(self, kind: str, step: int = 0, action: str = "", text: str = "", duration: float = 0.0) -> None:
        self.kind, self.step, self.action, self.text, self.duration = kind, step, action, text, duration

    def __repr__(self) -> str:
        parts = [self.kind] + ([f"step {self.step}"] if self.step else []) + ([self.action] if self.action else [])
        return "RecipeEvent(" + ", ".join(parts) + (f", {self.text!r}" if self.text else "") + ")"


class RecipeResult:
    """How the run went: steps run, seconds, and every event in order."""

    def __init__(self, steps_run: int, elapsed: float, events: list[RecipeEvent]) -> None:
        self.steps_run, self.elapsed, self.events = steps_run, elapsed, events


def _collector(sink: Callable[[RecipeEvent], None]) -> Any:
    from ..recipe.runner import Events

    class Collect(Events):
        def begin(self, plan: Any, start: int, estimates: list[float]) -> None:
            sink(RecipeEvent("begin", text=str(plan.name)))

        def started(self, index: int, op: Any) -> None:
            sink(RecipeEvent("started", index + 1, op.action))

        def finished(self, index: int, op: Any, duration: float) -> None:
            sink(RecipeEvent("finished", index + 1, op.action, duration=duration))

        def message(self, op: Any, text: str) -> None:
            sink(RecipeEvent("message", 0, op.action, text))

        def stopped(self, index: int, op: Any, reason: str, arm_stopped: bool) -> None:
            sink(RecipeEvent("stopped", index + 1, op.action, reason))

        def end(self, elapsed: float, steps_run: int) -> None:
            sink(RecipeEvent("end", duration=elapsed))

        def note(self, text: str) -> None:
            sink(RecipeEvent("note", text=text))

    return Collect()


@contextmanager
def _arm_or_default(arm: Arm | None) -> Iterator[Arm]:
    """`arm`, or a connection to the default target for the call, closed after it."""
    if arm is not None:
        yield arm
        return
    from .arm import connect

    own = connect()
    try:
        yield own
    finally:
        own.close()


def run_recipe(path: str | Path, arm: Arm | None = None, *, on_event: Callable[[RecipeEvent], None] | None = None,
               speed_scale: float = 1.0) -> RecipeResult:
    """Run the recipe at `path` on `arm` (None: connect to the default target for the run)."""
    from ..recipe.estimate import estimate
    from ..recipe.liverun import recorded
    from ..recipe.runner import Options, Runner
    from ..recipe.validate import load_plan

    events: list[RecipeEvent] = []

    def sink(event: RecipeEvent) -> None:
        events.append(event)
        if on_event is not None:
            on_event(event)

    with _arm_or_default(arm) as arm, translated():
        plan = load_plan(str(path))
        client = arm._client
        estimates = estimate(plan.steps, client.joints(), plan.setup, speed_scale)
        # the record `lite6 view RECIPE` follows, as for `lite6 run`
        record = recorded(_collector(sink), arm._env.environ, plan, str(client.target))
        runner = Runner(client, plan, record, Options(scale=speed_scale, estimates=estimates),
                        reconnect=arm._env.reconnect)
        try:
            elapsed = runner.run()
        finally:
            record.close(runner)
        return RecipeResult(runner.steps_run, elapsed, events)


def iter_recipe(path: str | Path, arm: Arm | None = None, *, speed_scale: float = 1.0,
                join_timeout: float = 30.0) -> Iterator[RecipeEvent]:
    """run_recipe's events as an iterator, while the recipe runs (in a thread of its own).
    Leaving the loop early (break, an exception, Ctrl-C) ends the run as Ctrl-C ends `lite6 run`:
    the runner stops the arm before the iterator closes. Errors of the run are raised by the loop."""
    events: queue.Queue[RecipeEvent | None] = queue.Queue()
    outcome: dict[str, BaseException] = {}

    def work() -> None:
        try:
            run_recipe(path, arm, on_event=events.put, speed_scale=speed_scale)
        except BaseException as exc:  # raised in the consumer's thread, below
            outcome["error"] = exc
        finally:
            events.put(None)

    worker = threading.Thread(target=work, name="lite6-recipe", daemon=True)
    worker.start()
    finished = False
    try:
        while (event := events.get()) is not None:
            yield event
        finished = True
    finally:
        if not finished and worker.is_alive() and worker.ident is not None:
            # the consumer left: interrupt the run where it is, as Ctrl-C would; it stops the arm
            ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(worker.ident),
                                                       ctypes.py_object(KeyboardInterrupt))
        worker.join(join_timeout)
    error = outcome.get("error")
    if error is not None:
        raise error


def check_recipe(path: str | Path, arm: Arm | None = None) -> dict[str, Any]:
    """`lite6 recipe check`'s rehearsal: validate the recipe, then run it on a throwaway simulator
    that starts as `arm` is (its joints and settings, read only: nothing is sent to move it).
    Returns {"valid", "steps", "total" (simulated s), "end": {"joints", "pose"}} in degrees and mm;
    raises UsageError (invalid, or a contact with the scene) or ControllerError (a step fails)."""
    from ..app import values as A
    from ..app.scene import merged
    from ..app.startpoint import from_target
    from ..recipe.simcheck import check, contacts_error
    from ..recipe.validate import load_plan

    with _arm_or_default(arm) as arm, translated():
        plan = load_plan(str(path))
        env = arm._env
        result = check(plan, start=from_target(env, plan.robot),
                       scene=merged(env.scene(), plan.scene))
        if result.contacts:
            raise contacts_error(plan, result.contacts)
        if result.failure is not None:
            from ..errors import ControllerError as _Failed

            raise _Failed(f"step {(result.failed_step or 0) + 1} fails on the simulator: "
                          f"{result.failure.__cause__ or result.failure}")
        return {"valid": True, "steps": len(plan.steps), "total": round(result.total, 3),
                "end": {"joints": [round(float(v), 6) for v in A.joints_from_wire(A.DEGREES, result.end_joints)],
                        "pose": [round(float(v), 6) for v in A.pose_from_wire(A.DEGREES, result.end_pose)]}}
