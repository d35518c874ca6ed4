"""Run a validated Plan on an Arm, step by step, and stop safely when anything goes wrong.

Moves with a blend radius are queued back to back (the controller blends
them); everything else waits for the queue to empty, so "step n of N" and
the checkpoint always name a step that really finished. On a controller
error, a lost connection, a timeout or Ctrl-C the arm is stopped first
(over a fresh connection if the old one is gone), then the step and the
reason are reported, the checkpoint is written, and the same kind of error
is raised again for the exit code (4, 3, 130).

The runner walks `Plan.code` (recipe/program.py): steps, and the control
instructions between them, over a store of run-time variables. A condition
is evaluated only when the queue is empty, and an input event (`on:`) runs
between two steps, never while a move is queued. After an error (not after
a signal: the operator's stop wins) the `on_error:` steps run on the stopped
arm, then `finally:`; the checkpoint names the instruction and the store,
so `--resume` continues inside a loop, a branch or a procedure.

Each motion step is resolved once, when it is queued (recipe/actions.py
`Planned`: a relative step to the absolute target it leads to, an arc to where
it begins); the workspace check, the next step's start and the checkpoint use
that one record. The checkpoint carries its target and whether the step may have finished (a lost connection cannot
tell), and a resumed run decides from the arm's pose: a step already at its
target is done, a relative step finishes at its target instead of running
its offset again (inside a loop too: the checkpoint's pc names the step),
and an arc stopped partway is refused rather than redrawn.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

from ..app import signals
from ..app.stop import UNREACHED, stop_arm
from ..app.values import DEGREES
from ..client.arm import Arm, WaitTimeout, describe_error
from ..errors import ConnectionFailed, ControllerError, Interrupted, Lite6Error
from . import fields as F
from . import program as P
from . import vocab, vocabulary  # noqa: F401  (importing vocab registers every action)
from .actions import Context, Planned, execute, resolved
from .expr import ExprError
from .model import Mark, Op, Plan
from .reads import ArmReads

AT_TARGET_MM, AT_TARGET_RAD = 0.1, 2e-3  # a resumed step this close to its target is done
MAX_CHAIN = 64  # blended moves in flight before the runner lets the queue drain
MAX_RESUMES = 1000  # on_error's `resume`s in one run before the run gives up
REHEARSAL_LOOPS = 3  # a loop on a condition is taken this many times in a rehearsal (recipe check)
MAX_SCRIPTED_LOOPS = 100_000  # ... and at most this many while an input script still runs
POLL = 0.1  # s of simulated time an iteration takes at least, in a rehearsal with an input script


class RecipeStopped(Exception):
    """A `stop` step: the recipe ends here, cleanly, with its message and exit code."""

    def __init__(self, message: str, code: int):
        super().__init__(message)
        self.code = code


class LoopLimit(Lite6Error):
    """A loop ran more iterations than its `max:`."""


class _Resumed(Exception):
    """on_error said `resume`."""


class ResumeRefused(Lite6Error):
    """Resuming would not follow the recipe's path (an arc stopped partway); the arm did not move."""


Waiter = Callable[[Callable[[Arm, int], None]], None]


class Events:
    """What a run reports; the command renders it (progress.py), the checker collects it."""

    def begin(self, plan: Plan, start: int, estimates: list[float]) -> None: ...

    def started(self, index: int, op: Op) -> None: ...

    def finished(self, index: int, op: Op, duration: float) -> None: ...

    def message(self, op: Op, text: str) -> None: ...

    def stopped(self, index: int, op: Op, reason: str, arm_stopped: bool) -> None: ...

    def end(self, elapsed: float, steps_run: int) -> None: ...

    def handler(self, kind: str, op: Op, duration: float) -> None:
        """A step of on_error, finally or an input event finished."""

    def note(self, text: str) -> None:
        """Something the run decided that is not a step (a rehearsal leaving a loop, a cycle-end stop)."""

    def problem(self, text: str) -> None:
        """A note that is an error (a handler failed): shown even when notes are not."""
        self.note(text)


@dataclass
class Options:
    start: int = 0  # index of the first step to run (0-based)
    scale: float = 1.0  # --speed-scale
    confirm: Callable[[int, Op], str] | None = None  # --step: "run", "skip" or "quit"
    simulated: bool = False  # a throwaway simulator (recipe check)
    estimates: list[float] | None = None
    pc: int | None = None  # --resume: the instruction to continue at (wins over start)
    store: dict | None = None  # --resume: the run-time variables as they were
    allow_recover: bool = False  # `recover` steps may clear an error
    cycle_end: Callable[[], bool] | None = None  # asked at each cycle's end: stop here?
    resume: dict | None = None  # the checkpoint's word on the first step: "target", "finished"


class Runner:
    def __init__(self, arm: Arm, plan: Plan, events: Events, options: Options | None = None, *,
                 wait: Waiter | None = None, clock: Callable[[], float] = time.monotonic,
                 reconnect: Callable[[], Arm] | None = None,
                 on_stop: Callable[[int, Op, str], str | None] | None = None,
                 sleep: Callable[[float], None] = time.sleep,
                 inputs_pending: Callable[[], bool] | None = None):
        self.arm, self.plan, self.events = arm, plan, events
        self.options = options or Options()
        self.wait = wait or (lambda on_poll: self.arm.wait_motion(on_poll=on_poll))
        self.clock, self.reconnect, self.on_stop = clock, reconnect, on_stop
        self.sleep, self.inputs_pending = sleep, inputs_pending  # a rehearsal's simulated time and script
        self.idle_rounds: dict[str, int] = {}  # a rehearsal: iterations since the input script ended
        self.loop_clock: dict[str, float] = {}  # ... and the simulated time each loop last went round
        self.chain: list[tuple[Op, float]] = []  # (step, when it was sent), not yet known finished
        self.steps_run = 0
        self.current: Op | None = None  # the step being sent (a setup step before the first)
        self.next = 0  # the first step that has not finished
        self.in_setup = False
        self.store: dict = {}
        self.pc = 0  # the instruction being run in the main code
        self.mode = "main"  # or the handler being run
        self.stop_state: dict = {}  # where a stopped run can continue: pc, store, path (for the checkpoint)
        self.ended_by: RecipeStopped | None = None  # a `stop` step ended the run
        self.cycle_stop = False  # the run ended at the end of a cycle, on request
        self.notes: list[str] = []
        self.loop_counts: dict[str, int] = {}  # the most iterations each run-time loop took
        self.events_last: list[int] = []
        self.halted = False  # a handler runs on an arm in error or stopped
        self.reads = ArmReads(lambda: self.arm, plan.units or DEGREES)
        self.targets: dict[int, Planned] = {}  # step index -> its record, made when it was queued (until it finishes)
        self.in_flight: set[int] = set()  # steps whose frames went out and that have not finished
        self.finished = "no"  # whether the step a stop names may have finished: "no" or "unknown"
        self.first: tuple[int, Op | None] | None = None  # --resume: (pc, the step to send there, or None: done)
        self.stopped_at: tuple[int, dict | None, dict | None] = (-1, None, None)  # (step, target, start)
        self.resume_info: dict | None = None  # on_error's resume: the failed step's word, as a checkpoint's
        self.resumes_at: dict[int, int] = {}  # pc of a failed step -> on_error's resumes there since it last finished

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
        plan, opts = self.plan, self.options
        self.ctx = ctx = Context(self.arm, opts.scale, opts.simulated, log=self.events.message,
                                 allow_recover=opts.allow_recover or opts.simulated, clock=self.clock,
                                 sleep=self.sleep, wait=lambda: self.wait(lambda arm, state: None),
                                 note=self._note, inputs_pending=self.inputs_pending, reads=self.reads)
        self.prepare()
        t0 = self.clock()
        self.events.begin(plan, opts.start, opts.estimates or [])
        self.next = opts.start
        self.store = {**plan.initial, **(opts.store or {})}
        if opts.pc is not None:
            pc = opts.pc
        elif opts.start == 0:
            pc = 0
        else:
            pc = plan.steps[opts.start].pc if opts.start < len(plan.steps) else len(plan.code)
        self.pc = pc
        resumes = 0
        try:
            self.in_setup = True
            for op in plan.setup:
                self.current = op
                self.arm.command = op.action  # the arm's messages name the step's action
                execute(ctx, op)
            self.in_setup = False
            self.first = self._resume_point(pc)
            if plan.events:
                self.events_last = [self.arm.digital_input(e.io, e.pin) for e in plan.events]
            again = False
            while True:
                try:
                    if again:  # inside the try: an arm still in error is one more failure of the step
                        self.prepare()
                        info, self.resume_info = self.resume_info, None
                        self.first = self._resume_point(pc, info) if info is not None else None
                    self.run_code(plan.code, pc)
                    break
                except RecipeStopped as stop:
                    self.ended_by = stop
                    break
                except (Lite6Error, KeyboardInterrupt) as exc:
                    pc = self.fail(self.pc, exc)  # returns only when on_error said resume
                    resumes += 1
                    if resumes > MAX_RESUMES:  # not through fail() again: on_error would resume it
                        error = Lite6Error(f"on_error resumed the recipe {MAX_RESUMES} times: giving up")
                        error.__cause__ = exc
                        raise _Failed(error) from exc
                    again = True
        except _Failed as failed:
            raise failed.error from failed.error.__cause__
        except ResumeRefused:
            raise  # nothing moved: the checkpoint stays as it is
        except (Lite6Error, KeyboardInterrupt) as exc:
            try:
                self.fail(self.pc, exc, handlers=not self.in_setup)
            except _Failed as failed:
                raise failed.error from failed.error.__cause__
        self.run_finally(None)
        elapsed = self.clock() - t0
        self.events.end(elapsed, self.steps_run)
        return elapsed

    # -- the code ------------------------------------------------------------------------------
    def run_code(self, code: list, pc: int, mode: str = "main") -> None:
        """Run `code` from `pc` to its end (RecipeStopped and _Resumed leave early)."""
        opts, main = self.options, mode == "main"
        while pc < len(code):
            ins = code[pc]
            if main:
                self.pc = pc
            if type(ins) is Op:
                if main and self.plan.events and not self.chain:
                    self.input_events()
                op = self.resolved(ins)
                if main and self.first is not None and self.first[0] == pc:
                    replaced, self.first = self.first[1], None
                    if replaced is None:  # --resume: it had reached its target
                        self._done(op)
                        pc += 1
                        continue
                    op = replaced
                self.current = op
                if main and opts.confirm is not None:
                    answer = opts.confirm(op.index, op)
                    if answer == "skip":
                        self.next = op.index + 1
                        pc += 1
                        continue
                    if answer == "quit":
                        raise Interrupted("stopped by the operator")
                if self.chain and not self._chains(op):
                    self.flush()
                if main:
                    self.events.started(op.index, op)
                self.arm.command = op.action
                self._resolve(op, main)
                sent = self.clock()
                if main:
                    self.in_flight.add(op.index)
                execute(self.ctx, op)
                if vocabulary.get(op.action).recovers:
                    self.halted = False
                if not vocabulary.get(op.action).queued:
                    self._finished(op, self.clock() - sent)
                    pc += 1
                    continue
                self.chain.append((op, sent))
                following = self._following(code, pc + 1)
                if not (op.blend and (opts.confirm is None or not main) and following is not None
                        and self._chains(following) and len(self.chain) < MAX_CHAIN):
                    self.flush()
                pc += 1
                continue
            kind = type(ins)
            if kind is P.CycleEnd:
                if self.cycle_requested():
                    self.flush()
                    self.cycle_stop = True
                    self.stop_state = {"pc": pc + 1, "store": dict(self.store), "path": "the end of a cycle"}
                    self.next = self.op_at(code, pc + 1)
                    raise RecipeStopped("stopped at the end of the cycle, as asked", 0)
                pc += 1
                continue
            if self.chain:
                self.flush()
            if kind is P.Jump:
                pc = ins.target
            elif kind is P.Branch:
                pc = ins.target if bool(self.evaluate(ins.cond, ins.scope, ins.mark)) == ins.jump_if else pc + 1
            elif kind is P.Assign:
                self.store[ins.key] = self.evaluate(ins.expr, ins.scope, ins.mark)
                pc += 1
            elif kind is P.LoopStart:
                self.store[ins.key] = 0
                pc += 1
            elif kind is P.LoopNext:
                pc = self.loop_next(ins, pc)
            elif kind is P.Stop:
                raise RecipeStopped(self.stop_message(ins), ins.code)
            elif kind is P.Resume:
                raise _Resumed()
            else:  # pragma: no cover - validation emits nothing else
                raise AssertionError(f"unknown instruction {ins!r}")

    def op_at(self, code: list, pc: int) -> int:
        """The index of the step the run reaches next from `pc` (past jumps and markers)."""
        for _ in range(len(code) + 1):
            ins = code[pc] if pc < len(code) else None
            if type(ins) is Op:
                return ins.index
            if type(ins) is P.Jump:
                pc = ins.target
            elif type(ins) in (P.CycleEnd, P.LoopStart, P.Assign):
                pc += 1
            else:
                break
        return next((op.index for op in code[pc:] if type(op) is Op), len(self.plan.steps))

    def _following(self, code: list, pc: int) -> Op | None:
        while pc < len(code) and type(code[pc]) is P.CycleEnd:
            pc += 1
        nxt = code[pc] if pc < len(code) else None
        return nxt if type(nxt) is Op else None

    def resolved(self, op: Op) -> Op:
        """The step with its run-time values (read again over the store), or as validated."""
        if op.reread is None:
            return op
        reader, frame, node, key = op.reread
        capture = _Capture()
        from dataclasses import replace

        reader(capture, replace(frame, scope=P.Bound(frame.scope, self.store)), node, key)
        if capture.problems.items or capture.op is None:
            problem = capture.problems.items[0] if capture.problems.items else None
            raise Lite6Error(f"{problem.mark if problem else op.mark}: with the values the run reached: "
                             f"{problem.message if problem else 'the step cannot be read'}")
        new = capture.op
        new.index, new.pc, new.trail, new.calls = op.index, op.pc, op.trail, op.calls
        return new

    def stop_message(self, ins: P.Stop) -> str:
        """A stop's message with its {expressions} read now: a run-time variable has the value the
        run reached (recipes/README.md, run-time variables)."""
        if ins.text is None:
            return ins.message
        text = F.interpolate(F.Problems(), ins.text, P.Bound(ins.scope or {}, self.store))
        return ins.message if text is None else text

    def evaluate(self, expr, scope: dict, mark: Mark):
        try:
            return expr.evaluate(P.Bound(scope, self.store), self.reads)
        except ExprError as exc:
            raise Lite6Error(f"{mark}: {exc}") from None

    def loop_next(self, ins: P.LoopNext, pc: int) -> int:
        info = ins.info
        n = self.store[info.key] = self.store.get(info.key, 0) + 1
        # an iteration counts once it begins: the rehearsal's cap and max: end the loop before the nth
        taken = n - 1 if (info.max is not None and n > info.max) else n
        if ins.index_key is not None:
            self.store[ins.index_key] = n - 1
        if self.options.simulated and not info.counted and self._rehearsed_enough(info.key, n):
            self.loop_counts[info.key] = max(self.loop_counts.get(info.key, 0), n - 1)
            self.notes.append(f"{info.mark.where}: the {info.kind} loop was taken {n - 1} times in "
                              "the rehearsal, then left (its condition did not end it)")
            return ins.end
        self.loop_counts[info.key] = max(self.loop_counts.get(info.key, 0), taken)
        if info.max is not None and n > info.max:
            raise LoopLimit(f"the {info.kind} loop at {info.mark.where} reached its max: {info.max} iterations",
                            hint="raise max:, or check why its condition never ended it")
        return pc + 1

    def _rehearsed_enough(self, key: str, n: int) -> bool:
        """A rehearsal leaves a loop on a condition after REHEARSAL_LOOPS iterations; with an input
        script, after that many once the script has nothing more to change (until then each
        iteration takes at least one poll of simulated time, so the script moves on)."""
        if self.inputs_pending is None:
            return n > REHEARSAL_LOOPS
        if n == 1:
            self.idle_rounds[key] = 0
        if self.inputs_pending():
            if self.clock() == self.loop_clock.get(key):  # no time passed: it polls the arm
                self.sleep(POLL)
            self.loop_clock[key] = self.clock()
            return n > MAX_SCRIPTED_LOOPS
        self.idle_rounds[key] = self.idle_rounds.get(key, 0) + 1
        return self.idle_rounds[key] > REHEARSAL_LOOPS

    def _note(self, text: str) -> None:
        self.notes.append(text)
        self.events.note(text)

    def cycle_requested(self) -> bool:
        if self.options.cycle_end is not None and self.options.cycle_end():
            return True
        w = self.plan.stop_input
        return w is not None and self.arm.digital_input(w.io, w.pin) == w.value

    def input_events(self) -> None:
        """Each on: whose input has just reached its level runs now, between two steps."""
        for i, event in enumerate(self.plan.events):
            level = self.arm.digital_input(event.io, event.pin)
            fired = level == event.value and self.events_last[i] != event.value
            self.events_last[i] = level
            if fired:
                self.events.note(f"input event {event.mark.where}: {event.io} input {event.pin} = {event.value}")
                saved, self.mode = self.mode, "on"
                try:
                    self.run_code(event.code, 0, "on")
                    if self.chain:
                        self.flush()
                finally:
                    self.mode = saved

    # -- resolving and resuming -----------------------------------------------------------
    def _resolve(self, op: Op, main: bool) -> None:
        """The step's record, made once now (the check runs here); kept for the checkpoint in the main code."""
        self.ctx.step = None  # a step run again (a loop) is resolved again
        record = resolved(self.ctx, op)
        if main and record is not None:
            self.targets[op.index] = record

    def checkpoint_fields(self, index: int) -> dict:
        """What a checkpoint needs to finish step `index` as the recipe meant it (wire units)."""
        out: dict = {"finished": self.finished}
        if index in self.targets:
            out["target"] = self.targets[index].target
        return out

    def _partway(self, pc: int) -> dict | None:
        """on_error's resume: a relative or tool step that stopped away from where it started
        finishes at the target it had (a checkpoint's word on it); None: it runs again as read now
        (it never moved, e.g. the controller refused it: the handler may have changed its values)."""
        index, target, start = self.stopped_at
        op = self.plan.code[pc] if pc < len(self.plan.code) else None
        if type(op) is not Op or op.index != index or target is None or start is None:
            return None
        if "joints" in start:
            moved = not _near_joints(self.arm.joints(), start["joints"])
        else:
            moved = not _near(self.arm.pose(), start["pose"])
        return {"target": target, "finished": "no"} if moved else None

    def _resume_point(self, pc: int, info: dict | None = None) -> tuple[int, Op | None] | None:
        """--resume (or on_error's resume, `info`): (the pc of the interrupted step, the step to send in
        its place or None when it is done), decided from the arm's pose; None to run the code as it is."""
        info = self.options.resume if info is None else info
        code = self.plan.code
        if info is None or self.arm.dry_run or pc >= len(code) or type(code[pc]) is not Op:
            return None
        op = code[pc]
        target, action, n = info.get("target"), vocabulary.get(op.action), op.index + 1
        name = f"step {n} ({op.where}, {op.label})"
        if target is None:
            if info.get("finished") == "unknown" and _offset(op):
                raise ResumeRefused(f"{name} may have finished before the connection was lost, and the "
                                    "checkpoint does not say where it was going: resuming could move past it",
                                    hint=f"check the arm's pose, then --start-at {n} or {n + 1}")
            return None
        if op.reread is not None:
            op = self.resolved(op)
        if "arc_start" in target:
            here = self.arm.pose()
            if _near(here, target["arc_start"]):
                return None
            arrives = action.arrives(self.ctx, op) if action.arrives is not None else None
            if arrives is not None and _near(here, arrives):
                return pc, None
            x, y, z = (round(v, 1) for v in target["arc_start"][:3])
            raise ResumeRefused(f"{name} stopped partway along its arc: resuming from here would draw "
                                "a different arc", hint=f"move the arm back to where the arc began ({x}, {y}, "
                                f"{z} mm) and --resume, or --start-at {n + 1} to continue after it")
        if "joints" in target:
            at = _near_joints(self.arm.joints(), target["joints"])
        else:
            at = _near(self.arm.pose(), target["pose"])
        if at:
            return pc, None
        if action.resume is None:
            return None
        new = action.resume(op, target)
        if new is not op:
            new.index, new.pc, new.trail = op.index, op.pc, op.trail
        return pc, new

    def _done(self, op: Op) -> None:
        code = self.plan.code
        after = code[op.pc + 1] if op.pc + 1 < len(code) else None
        then = (f"continuing with step {after.index + 1}" if type(after) is Op
                else "the recipe is done" if after is None else "continuing after it")  # a loop, a branch
        self.events.message(op, f"step {op.index + 1} had reached its target before the run stopped: {then}")
        self.next = op.index + 1
        self.pc = op.pc + 1

    @staticmethod
    def _chains(op: Op) -> bool:
        """Can this step be queued behind a blended move? (An arc needs to know where it starts.)"""
        action = vocabulary.get(op.action)
        return action.motion and action.follows_blend

    def _finished(self, op: Op, duration: float) -> None:
        if self.mode != "main" or op.index < 0:
            self.events.handler(self.mode, op, duration)
            return
        self.steps_run += 1
        self.resumes_at.pop(op.pc, None)
        self.targets.pop(op.index, None)
        self.in_flight.discard(op.index)
        self.next = op.index + 1
        self.pc = op.pc + 1  # a stop from here on continues after it
        self.events.finished(op.index, op, duration)

    def flush(self) -> None:
        """Wait for the queue to empty, reporting each queued step as the controller finishes it."""
        sent = len(self.chain)
        last = [self.chain[0][1] if self.chain else self.clock()]

        def complete(n: int) -> None:
            while self.chain and sent - len(self.chain) < n:
                op, when = self.chain.pop(0)
                now = self.clock()
                self._finished(op, now - max(when, last[0]))
                last[0] = now

        def on_poll(arm: Arm, state: int) -> None:
            if sent > 1:  # the last one finishes when the wait is over
                complete(min(sent - 1, sent - arm.request("get_cmdnum").params["cmdnum"]))

        if self.mode != "main" and self.halted and not any(vocabulary.get(op.action).motion for op, _ in self.chain):
            complete(sent)  # a stopped arm still sets outputs; there is no motion to wait for
            return
        self.wait(on_poll)
        complete(sent)
        self._drained()

    def _drained(self) -> None:
        """The queue is empty: the next step starts from the arm, not from a queued record."""
        self.chain = []
        if hasattr(self, "ctx"):
            self.ctx.planned = None

    # -- stopping safely -----------------------------------------------------------------
    def stop_arm(self) -> bool:
        """Stop and confirm; over a fresh connection when the old one is gone."""
        stopped, arm = stop_arm(self.arm, self.reconnect)
        if arm is not None:
            self.arm = arm
            if hasattr(self, "ctx"):
                self.ctx.arm = arm
        return stopped

    def fail(self, index: int, exc: BaseException, handlers: bool = True) -> int:
        """Stop the arm, report, write the checkpoint (on_stop), run on_error; raise the same kind of
        error, or return the instruction to continue at when on_error said `resume`."""
        interrupted = isinstance(exc, KeyboardInterrupt)
        with signals.stopping():  # a second signal waits until the checkpoint is written
            new, resume_pc = self._stop_and_report(exc, interrupted)
        if handlers and not interrupted and "on_error" in self.plan.handlers and self.mode == "main":
            self._drained()
            try:
                self.run_handler("on_error")
            except _Resumed:
                tries = self.resumes_at[resume_pc] = self.resumes_at.get(resume_pc, 0) + 1
                if tries <= self.plan.max_resumes:
                    self.events.note(f"on_error resumed the recipe at {self.stop_state.get('path')}")
                    self.resume_info = self._partway(resume_pc)
                    return resume_pc
                new = _bounded(new, self.plan.max_resumes)  # the error stands, checkpoint and all
            except _Failed:
                raise
            except RecipeStopped as stop:
                self.ended_by = stop
            except (Lite6Error, KeyboardInterrupt) as second:
                self.handler_failed("on_error", second)
        if not interrupted:
            self.run_finally(new)
        raise _Failed(new) from (None if interrupted else exc)

    def run_handler(self, kind: str) -> None:
        saved, self.mode = self.mode, kind
        err, _ = self.arm.codes()
        self.halted = bool(err) or self.arm.state() in (4, 5)  # stopped: its queue runs IO, not motion
        try:
            self.run_code(self.plan.handlers[kind], 0, kind)
            if self.chain:
                self.flush()
        finally:
            self.mode = saved

    def handler_failed(self, kind: str, exc: BaseException) -> None:
        with signals.stopping():
            arm_stopped = self.stop_arm()
        self._drained()
        state = "the arm is stopped" if arm_stopped else "the arm did NOT confirm the stop: check it now!"
        self.events.problem(f"{kind} failed: "
                            f"{signals.describe(exc) if isinstance(exc, KeyboardInterrupt) else exc}; {state}")

    def run_finally(self, error: Lite6Error | None) -> None:
        if "finally" not in self.plan.handlers or getattr(self, "_in_finally", False):
            return
        self._in_finally = True
        try:
            self.run_handler("finally")
        except RecipeStopped:
            pass
        except (Lite6Error, KeyboardInterrupt) as exc:
            self.handler_failed("finally", exc)
            if error is None:
                raise
        finally:
            self._in_finally = False

    def _stop_and_report(self, exc: BaseException, interrupted: bool) -> tuple[Lite6Error, int]:
        arm_stopped = self.stop_arm()  # first of all
        steps, code = self.plan.steps, self.plan.code
        resume_pc = self.chain[0][0].pc if self.chain else self.pc
        at = next((code[i] for i in range(resume_pc, len(code)) if type(code[i]) is Op), None)
        pending = self.chain[0][0].index if self.chain else (at.index if at is not None else len(steps))
        # a lost connection (a drop, silence, a stall) hides whether a step that was sent finished
        lost = isinstance(exc, ConnectionFailed) and not isinstance(exc, WaitTimeout)
        self.finished = "unknown" if lost and pending in self.in_flight else "no"
        if self.mode == "main":
            self.in_flight.clear()  # nothing is queued any more: the stop ended it
        if self.in_setup or pending >= len(steps):
            op = self.current or Op("none", {}, Mark(str(self.plan.path), 1, 1), "before the first step")
        else:
            op = at if not self.chain else self.chain[0][0]
            if steps[op.index].reread is not None and self.current is not None and self.current.index == op.index:
                op = self.current  # named with the values it ran with, not those it was validated with
            elif op.reread is None:
                op = steps[op.index]
        self._drained()
        reason = (signals.describe(exc) + (" (Ctrl-C)" if signals.signum_of(exc) == signals.SIGINT else "")
                  if interrupted else str(exc))
        path = P.describe_path(op.trail, op.mark.line, self.store) if op.trail else op.where
        self.stop_state = {"pc": resume_pc, "store": dict(self.store), "path": path}
        self.events.stopped(pending, op, reason, arm_stopped)
        resume = self.on_stop(pending, op, reason) if self.on_stop is not None else None
        record = self.targets.get(pending)
        self.stopped_at = (pending, record.target if record else None, record.start if record else None)
        self.targets.clear()  # written: a step run again (on_error's resume) is resolved again,
        # unless it stopped partway (_partway)
        hint = "; then ".join(h for h in (getattr(exc, "hint", None), resume) if h) or None
        where = f"step {pending + 1} of {len(steps)} ({op.where}, {op.label})"
        if op.trail and len(op.trail) > 1:
            where += f" at {path}"
        state = "the arm is stopped" if arm_stopped else "the arm did NOT confirm the stop: check it now!"
        kind = Interrupted if interrupted else type(exc) if isinstance(exc, Lite6Error) else Lite6Error
        if isinstance(exc, ConnectionFailed) and exc.kind == "connection" and not arm_stopped:  # not a wait
            state = UNREACHED  # the words every front end uses (app/stop.py)
        new = kind(f"{where}: {reason}; {state}", hint=hint, code=getattr(exc, "code", None))
        if interrupted:
            new.exit_code = signals.exit_code_of(exc)
        new.__cause__ = None if interrupted else exc
        return new, resume_pc


def _bounded(error: Lite6Error, limit: int) -> Lite6Error:
    """The step's error once on_error has resumed it `limit` times in a row: it stands."""
    said = f"on_error resumed this step {limit} time{'s' if limit != 1 else ''} in a row (max_resumes: {limit})"
    new = type(error)(f"{error}; {said}, so the error stands", hint=error.hint, code=error.code,
                      exit_code=error.exit_code)
    new.__cause__ = error.__cause__
    return new


class _Failed(Lite6Error):
    """Carries the reported error out of the handlers (raised as the error itself by run())."""

    def __init__(self, error: Lite6Error):
        super().__init__(str(error))
        self.error = error


def _near(pose: list[float], target: list[float]) -> bool:
    """Within 0.1 mm and 2 mrad on every axis (angles compared modulo a turn)."""
    return (all(abs(a - b) <= AT_TARGET_MM for a, b in zip(pose[:3], target[:3]))
            and all(abs(math.remainder(a - b, 2 * math.pi)) <= AT_TARGET_RAD
                    for a, b in zip(pose[3:6], target[3:6])))


def _offset(op: Op) -> bool:
    """A step given as an offset from where it starts (relative, or in the tool frame)."""
    return bool(op.args.get("relative") or op.args.get("tool"))


def _near_joints(joints: list[float], target: list[float]) -> bool:
    return all(abs(a - b) <= AT_TARGET_RAD for a, b in zip(joints[:6], target[:6]))


class _Capture:
    """What a step reader needs to read a step again at run time: problems, and the Op it emits."""

    def __init__(self) -> None:
        self.problems = F.Problems()
        self.op: Op | None = None

    def emit(self, frame, op: Op) -> None:
        self.op = op
