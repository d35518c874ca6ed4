"""Run a validated Plan on an Arm, step by step, and stop safely when anything goes wrong.

Moves with a blend radius are queued back to back (the controller blends
them); everything else waits for the queue to empty, so "step n of N" and
the checkpoint always name a step that really finished. On a controller
error, a lost connection, a timeout or Ctrl-C the arm is stopped first
(over a fresh connection if the old one is gone), then the step and the
reason are reported, the checkpoint is written, and the same kind of error
is raised again for the exit code (4, 3, 130).

Each motion step is resolved when it starts (a relative step to the absolute
target it leads to, an arc to where it begins); the checkpoint carries that
target and whether the step may have finished (a lost connection cannot
tell), and a resumed run decides from the arm's pose: a step already at its
target is done, a relative step finishes at its target instead of running
its offset again, and an arc stopped partway is refused rather than redrawn.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

from ..app import signals
from ..app.stop import stop_arm
from ..client.arm import Arm, WaitTimeout, describe_error
from ..errors import ConnectionFailed, ControllerError, Interrupted, Lite6Error
from . import vocab, vocabulary  # noqa: F401  (importing vocab registers every action)
from .actions import Context, execute, pose_of
from .model import Mark, Op, Plan

AT_TARGET_MM, AT_TARGET_RAD = 0.1, 2e-3  # a resumed step this close to its target is done
MAX_CHAIN = 64  # blended moves in flight before the runner lets the queue drain
Waiter = Callable[[Callable[[Arm, int], None]], None]


class Events:
    """What a run reports; the command renders it (progress.py), the checker collects it."""

    def begin(self, plan: Plan, start: int, estimates: list[float]) -> None: ...

    def started(self, index: int, op: Op) -> None: ...

    def finished(self, index: int, op: Op, duration: float) -> None: ...

    def message(self, op: Op, text: str) -> None: ...

    def stopped(self, index: int, op: Op, reason: str, arm_stopped: bool) -> None: ...

    def end(self, elapsed: float, steps_run: int) -> None: ...


@dataclass
class Options:
    start: int = 0  # index of the first step to run (0-based)
    scale: float = 1.0  # --speed-scale
    confirm: Callable[[int, Op], str] | None = None  # --step: "run", "skip" or "quit"
    simulated: bool = False  # a throwaway simulator (recipe check)
    estimates: list[float] | None = None
    resume: dict | None = None  # the checkpoint's word on the first step: "target", "finished"


class ResumeRefused(Lite6Error):
    """Resuming would not follow the recipe's path (an arc stopped partway); the arm did not move."""


class Runner:
    def __init__(self, arm: Arm, plan: Plan, events: Events, options: Options | None = None, *,
                 wait: Waiter | None = None, clock: Callable[[], float] = time.monotonic,
                 reconnect: Callable[[], Arm] | None = None,
                 on_stop: Callable[[int, Op, str], str | None] | None = None):
        self.arm, self.plan, self.events = arm, plan, events
        self.options = options or Options()
        self.wait = wait or (lambda on_poll: self.arm.wait_motion(on_poll=on_poll))
        self.clock, self.reconnect, self.on_stop = clock, reconnect, on_stop
        self.chain: list[tuple[int, float]] = []  # (step index, when it was sent), not yet known finished
        self.steps_run = 0
        self.current: Op | None = None  # the step being sent (a setup step before the first)
        self.next = 0  # the first step that has not finished
        self.in_setup = False
        self.targets: dict[int, dict] = {}  # step index -> its target, resolved when it was sent
        self.sent = -1  # the last step whose frames went out
        self.finished = "no"  # whether the step a stop names may have finished: "no" or "unknown"

    # -- the run ---------------------------------------------------------------------------
    def prepare(self) -> None:
        """Refuse an arm in error; otherwise position mode, motors on, ready."""
        err, _ = self.arm.codes()
        if err:
            message, _hint = describe_error(err, 0)
            raise ControllerError(f"the arm is not ready: {message}",
                                  hint="`lite6 recover` clears it; then run again (--resume continues)", code=err)
        self.arm.set_mode(0, ready=False)
        self.arm.enable()

    def run(self) -> float:
        """Every step from options.start; the elapsed time. Raises after a safe stop."""
        steps, opts = self.plan.steps, self.options
        ctx = Context(self.arm, opts.scale, opts.simulated, log=self.events.message)
        self.prepare()
        t0 = self.clock()
        self.events.begin(self.plan, opts.start, opts.estimates or [])
        index = self.next = opts.start
        try:
            self.in_setup = True
            for op in self.plan.setup:
                self.current = op
                self.arm.command = op.action  # the arm's messages name the step's action
                execute(ctx, op)
            self.in_setup = False
            first, replaced = self._resume_point(opts.start)
            index = self.next = first
            for index in range(first, len(steps)):
                self.current = op = replaced if index == opts.start and replaced else steps[index]
                if opts.confirm is not None:
                    answer = opts.confirm(index, op)
                    if answer == "skip":
                        self.next = index + 1
                        continue
                    if answer == "quit":
                        raise Interrupted("stopped by the operator")
                if self.chain and not self._chains(op):
                    self.flush()
                self.events.started(index, op)
                self.arm.command = op.action
                self._resolve(ctx, index, op)
                sent = self.clock()
                self.sent = index
                execute(ctx, op)
                if not vocabulary.get(op.action).queued:
                    self._finished(index, op, self.clock() - sent)
                    continue
                self.chain.append((index, sent))
                following = steps[index + 1] if index + 1 < len(steps) else None
                if not (op.blend and opts.confirm is None and following is not None
                        and self._chains(following) and len(self.chain) < MAX_CHAIN):
                    self.flush()
        except ResumeRefused:
            raise  # nothing moved: the checkpoint stays as it is
        except (Lite6Error, KeyboardInterrupt) as exc:
            self.fail(index, exc)
        elapsed = self.clock() - t0
        self.events.end(elapsed, self.steps_run)
        return elapsed

    # -- resolving and resuming -----------------------------------------------------------
    def _resolve(self, ctx: Context, index: int, op: Op) -> None:
        """Fix the step's absolute target now, from the queued move before it or the arm's pose."""
        action = vocabulary.get(op.action)
        if action.resolve is None or self.arm.dry_run:
            return
        before = self.targets.get(self.chain[-1][0]) if self.chain else None
        self.targets[index] = action.resolve(ctx, op, before)

    def checkpoint_fields(self, index: int) -> dict:
        """What a checkpoint needs to finish step `index` as the recipe meant it (wire units)."""
        out: dict = {"finished": self.finished}
        if index in self.targets:
            out["target"] = self.targets[index]
        return out

    def _resume_point(self, start: int) -> tuple[int, Op | None]:
        """(the first step to run, the step to send in its place), decided from the arm's pose."""
        info, steps = self.options.resume, self.plan.steps
        if info is None or self.arm.dry_run or start >= len(steps):
            return start, None
        op, target = steps[start], info.get("target")
        action, n = vocabulary.get(op.action), start + 1
        name = f"step {n} ({op.where}, {op.label})"
        if target is None:
            if info.get("finished") == "unknown" and (op.args.get("relative") or op.args.get("tool")):
                raise ResumeRefused(f"{name} may have finished before the connection was lost, and the "
                                    "checkpoint does not say where it was going: resuming could move past it",
                                    hint=f"check the arm's pose, then --start-at {n} or {n + 1}")
            return start, None
        if "arc_start" in target:
            here = self.arm.pose()
            if _near(here, target["arc_start"]):
                return start, None
            if op.action == "move_arc" and _near(here, pose_of(self.arm, op.args["to"])):
                return self._done(op, start)
            x, y, z = (round(v, 1) for v in target["arc_start"][:3])
            raise ResumeRefused(f"{name} stopped partway along its arc: resuming from here would draw "
                                "a different arc", hint=f"move the arm back to where the arc began ({x}, {y}, "
                                f"{z} mm) and --resume, or --start-at {n + 1} to continue after it")
        if "joints" in target:
            at = _near_joints(self.arm.joints(), target["joints"])
        else:
            at = _near(self.arm.pose(), target["pose"])
        if at:
            return self._done(op, start)
        return start, action.resume(op, target) if action.resume is not None else None

    def _done(self, op: Op, index: int) -> tuple[int, None]:
        self.events.message(op, f"step {index + 1} had reached its target before the run stopped: "
                                f"continuing with step {index + 2}")
        return index + 1, None

    @staticmethod
    def _chains(op: Op) -> bool:
        """Can this step be queued behind a blended move? (An arc needs to know where it starts.)"""
        return vocabulary.get(op.action).motion and op.action != "move_arc"

    def _finished(self, index: int, op: Op, duration: float) -> None:
        self.steps_run += 1
        self.next = index + 1
        self.events.finished(index, op, duration)

    def flush(self) -> None:
        """Wait for the queue to empty, reporting each queued step as the controller finishes it."""
        sent = len(self.chain)
        last = [self.chain[0][1] if self.chain else self.clock()]

        def complete(n: int) -> None:
            while self.chain and sent - len(self.chain) < n:
                index, when = self.chain.pop(0)
                now = self.clock()
                self._finished(index, self.plan.steps[index], now - max(when, last[0]))
                last[0] = now

        def on_poll(arm: Arm, state: int) -> None:
            if sent > 1:  # the last one finishes when the wait is over
                complete(min(sent - 1, sent - arm.request("get_cmdnum").params["cmdnum"]))

        self.wait(on_poll)
        complete(sent)

    # -- stopping safely -----------------------------------------------------------------
    def stop_arm(self) -> bool:
        """Stop and confirm; over a fresh connection when the old one is gone."""
        stopped, arm = stop_arm(self.arm, self.reconnect)
        if arm is not None:
            self.arm = arm
        return stopped

    def fail(self, index: int, exc: BaseException) -> None:
        """Stop the arm, report, write the checkpoint (on_stop), raise the same kind of error."""
        interrupted = isinstance(exc, KeyboardInterrupt)
        with signals.stopping():  # a second signal waits until the checkpoint is written
            self._stop_and_report(index, exc, interrupted)

    def _stop_and_report(self, index: int, exc: BaseException, interrupted: bool) -> None:
        arm_stopped = self.stop_arm()  # first of all
        pending = self.chain[0][0] if self.chain else self.next
        # a lost connection (a drop, silence, a stall) hides whether a step that was sent finished
        lost = isinstance(exc, ConnectionFailed) and not isinstance(exc, WaitTimeout)
        self.finished = "unknown" if lost and self.sent >= pending else "no"
        if self.in_setup or pending >= len(self.plan.steps):
            op = self.current or Op("none", {}, Mark(str(self.plan.path), 1, 1), "before the first step")
        else:
            op = self.plan.steps[pending]
        reason = (signals.describe(exc) + (" (Ctrl-C)" if signals.signum_of(exc) == signals.SIGINT else "")
                  if interrupted else str(exc))
        self.events.stopped(pending, op, reason, arm_stopped)
        resume = self.on_stop(pending, op, reason) if self.on_stop is not None else None
        hint = "; then ".join(h for h in (getattr(exc, "hint", None), resume) if h) or None
        where = f"step {pending + 1} of {len(self.plan.steps)} ({op.where}, {op.label})"
        state = "the arm is stopped" if arm_stopped else "the arm did NOT confirm the stop: check it now!"
        kind = Interrupted if interrupted else type(exc) if isinstance(exc, Lite6Error) else Lite6Error
        if isinstance(exc, ConnectionFailed) and exc.kind == "connection" and not arm_stopped:  # not a wait
            state = "the connection is lost and the arm could not be stopped: check it now!"
        new = kind(f"{where}: {reason}; {state}", hint=hint, code=getattr(exc, "code", None))
        if interrupted:
            new.exit_code = signals.exit_code_of(exc)
        raise new from (None if interrupted else exc)


def _near(pose: list[float], target: list[float]) -> bool:
    """Within 0.1 mm and 2 mrad on every axis (angles compared modulo a turn)."""
    return (all(abs(a - b) <= AT_TARGET_MM for a, b in zip(pose[:3], target[:3]))
            and all(abs(math.remainder(a - b, 2 * math.pi)) <= AT_TARGET_RAD
                    for a, b in zip(pose[3:6], target[3:6])))


def _near_joints(joints: list[float], target: list[float]) -> bool:
    return all(abs(a - b) <= AT_TARGET_RAD for a, b in zip(joints[:6], target[:6]))
