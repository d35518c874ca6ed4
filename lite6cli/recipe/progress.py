"""How a run shows itself: for people on stderr, one JSON event per step for scripts.

For people: the start, `log` messages, notes and a stop, always; a line per
step only with -v; on a terminal one line rewritten in place (`RunLine`: a
bar, the elapsed and remaining time, the cycle of the outermost loop, the
step by its path); with --quiet nothing but a stop (the error and the final
result come from the command). Not a terminal: no bar, no carriage returns.

The remaining time is the recipe's estimate (recipe/estimate.py) from the
step running to the end, rescaled by how the run is actually going (a
simulator at 200x, a slower arm) once a second or so of motion has been
measured; a loop on a condition counts once.
"""

from __future__ import annotations

import os
import threading
import time
from collections.abc import Callable, Mapping

from ..app.env import Environment
from ..app.output import to_json
from ..app.progress import REDRAW_EVERY, ProgressLine, bar
from . import program as P
from . import vocabulary
from .model import Op, Plan
from .runner import Events

CYCLE_END_ASKED = "a stop at the end of the cycle is asked for: the current cycle finishes first"


def seconds(s: float) -> str:
    if s < 60:
        return f"{s:.1f} s"
    m, s = divmod(int(round(s)), 60)
    return f"{m // 60}:{m % 60:02d}:{s:02d}" if m >= 60 else f"{m}:{s:02d}"


def clock(s: float) -> str:
    """`0:07`, `12:30`, `1:02:03`: a time that keeps its width on the progress line."""
    m, s = divmod(int(max(0.0, s)), 60)
    return f"{m // 60}:{m % 60:02d}:{s:02d}" if m >= 60 else f"{m}:{s:02d}"


def cycle_of(trail: tuple, store: Mapping) -> str | None:
    """`cycle 3 of 12` (an unrolled repeat) or `cycle 3` (a loop on a condition): the outermost
    loop around a step, from its trail (recipe/validate.py and control.py build the parts)."""
    for item in trail[:-1]:
        if isinstance(item, tuple):  # (text with {} for the count, the count's store key)
            return f"cycle {store.get(item[1], 0)}"
        if item.startswith("repeat ") and " of " in item:
            return "cycle " + item[len("repeat "):]
    return None


def has_cycles(plan: Plan) -> bool:
    """Does the recipe have a loop whose iterations are cycles (where a graceful stop can end)?"""
    return any(type(ins) is P.CycleEnd for ins in plan.code)


class _Timed(Events):
    def __init__(self, env: Environment, plan: Plan, display: str, *, quiet: bool = False):
        self.env, self.plan, self.display, self.quiet = env, plan, display, quiet
        self.t0 = time.monotonic()
        self.estimates: list[float] = []
        self.start = 0

    def begin(self, plan: Plan, start: int, estimates: list[float]) -> None:
        self.t0 = time.monotonic()
        self.start, self.estimates = start, estimates

    def elapsed(self) -> float:
        return time.monotonic() - self.t0

    def remaining(self, index: int) -> float | None:
        """Estimated seconds from the start of step `index` to the end."""
        if not self.estimates:
            return None
        left = sum(self.estimates[index:])
        done = sum(self.estimates[self.start:index])
        return left * (self.elapsed() / done) if done > 1.0 else left

    def cycle_end_asked(self) -> None:
        """The operator asked for a stop at the end of the cycle (a signal, the shell's key)."""
        if not self.quiet:
            self.env.info(CYCLE_END_ASKED)

    def close(self) -> None:
        """The run is over, however it ended."""


class HumanProgress(_Timed):
    """`steps`: a line per step (-v); `live`: the updating line (a terminal); `key`: the shell's key
    that asks for a stop at the end of the cycle, named on the line."""

    def __init__(self, env: Environment, plan: Plan, display: str, *, steps: bool = False, quiet: bool = False,
                 live: bool = False, key: str | None = None, store: Callable[[], Mapping] = dict):
        super().__init__(env, plan, display, quiet=quiet)
        self.steps, self.store = steps and not quiet, store
        self.key = key if has_cycles(plan) else None
        self.line = RunLine(env, self) if live and not quiet else None

    def say(self, text: str) -> None:
        if self.line is not None:
            self.line.above(text)
        else:
            self.env.info(text)

    def begin(self, plan: Plan, start: int, estimates: list[float]) -> None:
        super().begin(plan, start, estimates)
        if self.quiet:
            return
        first = f", from step {start + 1}" if start else ""
        about = f", about {seconds(sum(estimates[start:]))}" if estimates else ""
        if estimates and any(not info.counted for info in plan.loops):
            # each step is estimated once: a loop on a condition repeats it as often as the run decides
            about += " for one pass through each loop on a condition"
        key = f"; {self.key} stops it at the end of a cycle" if self.key else ""
        n = len(plan.steps)
        self.say(f"running {plan.name} ({self.display}): {n} step{'s' if n != 1 else ''}{first}{about}{key}")
        if self.line is not None:
            self.line.go()

    def started(self, index: int, op: Op) -> None:
        left = self.remaining(index)
        if self.line is not None:
            self.line.step(index, op, left, self.store())
        if self.steps:
            eta = f", ~{seconds(left)} left" if left is not None else ""
            self.say(f"step {index + 1} of {len(self.plan.steps)}  {op.label}  ({op.where})  "
                     f"{seconds(self.elapsed())} elapsed{eta}")
            try:
                self.env.stderr.flush()
            except OSError:
                pass

    def message(self, op: Op, text: str) -> None:
        if not self.quiet:
            self.say(f"  {text}")

    def stopped(self, index: int, op: Op, reason: str, arm_stopped: bool) -> None:
        self.close()
        state = "the arm is stopped" if arm_stopped else "the arm did NOT confirm the stop"
        self.env.info(f"stopped at step {index + 1} of {len(self.plan.steps)} ({op.where}): {state}")

    def handler(self, kind: str, op: Op, duration: float) -> None:
        if not self.quiet:
            self.say(f"{kind}: {op.label}  ({op.where})")

    def note(self, text: str) -> None:
        if not self.quiet:
            self.say(text)

    def problem(self, text: str) -> None:
        self.say(text)

    def cycle_end_asked(self) -> None:
        if self.line is not None:
            self.line.last_cycle = True
        if not self.quiet:
            self.say(CYCLE_END_ASKED)

    def end(self, elapsed: float, steps_run: int) -> None:
        self.close()

    def close(self) -> None:
        if self.line is not None:
            self.line.close()


class RunLine(ProgressLine):
    """The run's one line on a terminal, redrawn by a thread (a step may wait for minutes):
    `[####      ] 0:12 ~0:31 left  cycle 2 of 4  step 7 of 20  main:3 > repeat 2 of 4 > pick:4 move_line place`."""

    def __init__(self, env: Environment, progress: HumanProgress):
        self.columns = _columns(env)
        super().__init__(env, width=self.columns - 1)
        self.progress = progress
        self.lock = threading.RLock()  # RLock: a signal handler may write while the main thread draws
        self.head: tuple[int, tuple[str, ...], str | None] | None = None  # (step index, what it is, cycle)
        self.left: float | None = None  # estimated seconds left when the step started ...
        self.since = 0.0  # ... at this time
        self.last_cycle = False
        self.closed = False
        self._done = threading.Event()
        self._thread: threading.Thread | None = None

    def go(self) -> None:
        """Redraw from a thread from now on (ProgressLine's `start` is when the line began)."""
        self._thread = threading.Thread(target=self._run, name="lite6-run-progress", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while not self._done.wait(REDRAW_EVERY):
            self.tick()

    def step(self, index: int, op: Op, left: float | None, store: Mapping) -> None:
        path = P.describe_path(op.trail, op.mark.line, store) if op.trail else op.where
        what = (f"{path} {op.label}", f"{path.rsplit(' > ', 1)[-1]} {op.label}", op.label)
        with self.lock:
            self.head = (index, what, cycle_of(op.trail, store))
            self.left, self.since = left, time.monotonic()
        self.tick()

    def tick(self) -> None:
        with self.lock:
            if not self.closed and self.head is not None and self.due():
                self.show(self.text())

    def text(self) -> str:
        p = self.progress
        index, what, cycle = self.head or (0, ("",), None)
        elapsed = p.elapsed()
        left = None if self.left is None else max(0.0, self.left - (time.monotonic() - self.since))
        total = len(p.plan.steps)
        if left is not None and elapsed + left > 0:
            done = elapsed / (elapsed + left)
        else:
            done = index / total if total else 0.0
        times = f"{clock(elapsed)} ~{clock(left)} left" if left is not None else clock(elapsed)
        step = f"step {index + 1} of {total}"
        width = self.columns - 6  # "\r  " before, "   " after: one row, or \r cannot go back to its start
        hints = [" (the last)"] if self.last_cycle else [f" ({p.key} ends it)", ""] if p.key else [""]
        for hint in hints:  # the key's hint goes first when the row is short (the start line names it too)
            head = "  ".join(part for part in (f"{bar(done, 10)} {times}", cycle and cycle + hint, step) if part)
            room = width - len(head) - 2
            if hint == hints[-1] or len(what[-1]) <= room:
                break
        # the whole path and the label, or the innermost part of the path, or the label alone
        text = next((w for w in what if len(w) <= room), what[-1])
        if len(text) > room:
            text = text[:room - 3] + "..." if room > 8 else ""
        return f"{head}  {text}" if text else head[:width]

    def show(self, text: str) -> None:
        super().show(text.ljust(self.columns - 6))  # over what a longer line left

    def above(self, text: str) -> None:
        """A line of its own above the progress line (redrawn at the next tick)."""
        with self.lock:
            self.finish()
            self.shown = False
            self._write(text + "\n")
            self.last = 0.0

    def close(self) -> None:
        self._done.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(1)
        with self.lock:
            if not self.closed:
                self.closed = True
                self.finish()
                self.shown = False


def _columns(env: Environment) -> int:
    try:
        return max(40, os.get_terminal_size(env.stderr.fileno()).columns)
    except (AttributeError, ValueError, OSError):
        return 80


class JsonProgress(_Timed):
    """One JSON event per step on stdout; --quiet leaves a stop (and the command's end event)."""

    def _event(self, data: dict) -> None:
        self.env.stdout.write(to_json(data) + "\n")
        self.env.stdout.flush()

    def begin(self, plan: Plan, start: int, estimates: list[float]) -> None:
        super().begin(plan, start, estimates)
        if not self.quiet:
            self._event({"event": "start", "recipe": plan.name, "file": self.display, "steps": len(plan.steps),
                         "start_at": start + 1, "estimate": round(sum(estimates[start:]), 3)})

    def message(self, op: Op, text: str) -> None:
        if not self.quiet:
            self.env.info(text)  # stderr: stdout holds the events only

    def finished(self, index: int, op: Op, duration: float) -> None:
        if self.quiet:
            return
        left = self.remaining(index + 1)
        event = {"event": "step", "step": index + 1, "of": len(self.plan.steps), **op.describe(),
                 "duration": round(duration, 4), "elapsed": round(self.elapsed(), 4),
                 "remaining": None if left is None else round(left, 3)}
        if (key := vocabulary.get(op.action).message) is not None:
            event["message"] = op.args[key]
        self._event(event)

    def handler(self, kind: str, op: Op, duration: float) -> None:
        if self.quiet:
            return
        event = {"event": "handler", "handler": kind, **op.describe(), "duration": round(duration, 4)}
        if (key := vocabulary.get(op.action).message) is not None:
            event["message"] = op.args[key]
        self._event(event)

    def note(self, text: str) -> None:
        if not self.quiet:
            self._event({"event": "note", "message": text})

    def problem(self, text: str) -> None:
        self._event({"event": "note", "message": text})

    def stopped(self, index: int, op: Op, reason: str, arm_stopped: bool) -> None:
        self._event({"event": "stopped", "step": index + 1, "of": len(self.plan.steps), **op.describe(),
                     "reason": reason, "arm_stopped": arm_stopped})
