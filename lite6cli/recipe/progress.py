"""How a run shows itself: a line per step on stderr for people, one JSON event per step for scripts.

Both say step n of N, the action, elapsed time and the estimated time left;
the estimate is rescaled by how the run is actually going (a simulator at
200x, a slower arm), once a second or so of motion has been measured.
"""

from __future__ import annotations

import time

from ..app.env import Environment
from ..app.output import to_json
from .model import Op, Plan
from .runner import Events


def seconds(s: float) -> str:
    if s < 60:
        return f"{s:.1f} s"
    m, s = divmod(int(round(s)), 60)
    return f"{m // 60}:{m % 60:02d}:{s:02d}" if m >= 60 else f"{m}:{s:02d}"


class _Timed(Events):
    def __init__(self, env: Environment, plan: Plan, display: str):
        self.env, self.plan, self.display = env, plan, display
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


class HumanProgress(_Timed):
    def begin(self, plan: Plan, start: int, estimates: list[float]) -> None:
        super().begin(plan, start, estimates)
        first = f", from step {start + 1}" if start else ""
        about = f", about {seconds(sum(estimates[start:]))}" if estimates else ""
        self.env.info(f"running {plan.name} ({self.display}): {len(plan.steps)} steps{first}{about}")

    def started(self, index: int, op: Op) -> None:
        left = self.remaining(index)
        eta = f", ~{seconds(left)} left" if left is not None else ""
        self.env.info(f"step {index + 1} of {len(self.plan.steps)}  {op.label}  ({op.where})  "
                      f"{seconds(self.elapsed())} elapsed{eta}")
        self.env.stderr.flush()

    def message(self, op: Op, text: str) -> None:
        self.env.info(f"  {text}")

    def stopped(self, index: int, op: Op, reason: str, arm_stopped: bool) -> None:
        state = "the arm is stopped" if arm_stopped else "the arm did NOT confirm the stop"
        self.env.info(f"stopped at step {index + 1} of {len(self.plan.steps)} ({op.where}): {state}")

    def handler(self, kind: str, op: Op, duration: float) -> None:
        self.env.info(f"{kind}: {op.label}  ({op.where})")

    def note(self, text: str) -> None:
        self.env.info(text)


class JsonProgress(_Timed):
    def _event(self, data: dict) -> None:
        self.env.stdout.write(to_json(data) + "\n")
        self.env.stdout.flush()

    def begin(self, plan: Plan, start: int, estimates: list[float]) -> None:
        super().begin(plan, start, estimates)
        self._event({"event": "start", "recipe": plan.name, "file": self.display, "steps": len(plan.steps),
                     "start_at": start + 1, "estimate": round(sum(estimates[start:]), 3)})

    def message(self, op: Op, text: str) -> None:
        self.env.info(text)  # stderr: stdout holds the events only

    def finished(self, index: int, op: Op, duration: float) -> None:
        left = self.remaining(index + 1)
        event = {"event": "step", "step": index + 1, "of": len(self.plan.steps), **op.describe(),
                 "duration": round(duration, 4), "elapsed": round(self.elapsed(), 4),
                 "remaining": None if left is None else round(left, 3)}
        if op.action == "log":
            event["message"] = op.args["message"]
        self._event(event)

    def handler(self, kind: str, op: Op, duration: float) -> None:
        event = {"event": "handler", "handler": kind, **op.describe(), "duration": round(duration, 4)}
        if op.action == "log":
            event["message"] = op.args["message"]
        self._event(event)

    def note(self, text: str) -> None:
        self._event({"event": "note", "message": text})

    def stopped(self, index: int, op: Op, reason: str, arm_stopped: bool) -> None:
        self._event({"event": "stopped", "step": index + 1, "of": len(self.plan.steps), **op.describe(),
                     "reason": reason, "arm_stopped": arm_stopped})
