"""One run of a recipe, start to end, for any front end: `lite6 run`, the shell, a Python script.

A `RunSession` does what a run is beyond stepping through the plan (runner.py):
it loads and checks the request (--resume against --start-at, the step number,
the checkpoint), chooses where the run begins, estimates each step, picks the
progress display, records the report stream to a log meanwhile, listens for a
cycle-end request, writes the checkpoint when the run stops (early, or at the
end of a cycle) and clears it when the run completes, and builds the result
document. It knows nothing of Click: the front end passes plain values and an
`Environment`, renders `RunOutcome`, and asks its own questions (`--step`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..app import signals
from ..app import values as A
from ..app.env import Environment
from ..errors import BadInput
from . import checkpoint as cp
from .model import Op, Plan

if TYPE_CHECKING:
    from .liverun import Recorded
    from .runner import Events

Confirm = Callable[[int, Op], str]  # --step: "run", "skip" or "quit" for step index, op


@dataclass
class RunOutcome:
    """What the run ended with: the result document (`--json`), its line for people, the exit code."""

    document: dict[str, Any]
    summary: str
    exit_code: int = 0  # the recipe's `stop: {exit: N}`; 0 otherwise


@dataclass
class RunRequest:
    """What is asked of the run, as `lite6 run`'s options say it."""

    file: str
    start_at: int | None = None  # 1-based
    resume: bool = False
    speed_scale: float = 1.0
    checkpoint_file: str | None = None
    until_cycle_end: bool = False  # Ctrl-C asks for a stop at the end of the cycle
    allow_recover: bool = False
    quiet: bool = False
    log_file: str | None = None
    log_fields: str | None = None
    step: Callable[[Plan], Confirm] | None = None  # --step: the front end's question, given the plan


class RunSession:
    """Load and check a request (BadInput: nothing was sent), then `run()` it once."""

    def __init__(self, env: Environment, request: RunRequest):
        from .validate import load_plan

        self.env, self.request = env, request
        if request.quiet and env.verbose:
            raise BadInput("--quiet and -v ask for less and for more: use one")
        self.plan = plan = load_plan(request.file)
        total = len(plan.steps)
        if request.resume and request.start_at:
            raise BadInput("--resume and --start-at both choose the first step: use one")
        if request.start_at and request.start_at > total:
            raise BadInput(f"--start-at {request.start_at}: the recipe has {total} step{'s' if total != 1 else ''}")
        from ..app.inventory import arm_key

        robot = env.robot or plan.robot  # as run() chooses: the command line wins over the recipe
        self.checkpoint = (Path(request.checkpoint_file) if request.checkpoint_file else
                           cp.default_path(plan.path, env.environ,
                                           arm_key(robot, env.inventory_option, env.environ, env.config)))
        self.pc: int | None = None
        self.store: dict | None = None
        if request.resume:
            self.start, self.pc, self.store = cp.resume_state(self.checkpoint, plan)
        else:
            self.start = (request.start_at or 1) - 1
        self.again = f"lite6 {f'-r {env.robot} ' if env.robot else ''}run {request.file} --resume" + (
            f" --checkpoint {request.checkpoint_file}" if request.checkpoint_file else "")

    # -- the checkpoint ------------------------------------------------------------------------
    def on_stop(self, index: int, op: Op, reason: str) -> str:
        """The run stopped early at step `index`: write the checkpoint; the hint on how to go on."""
        where, file = self.checkpoint, self.request.file
        fields = self.runner.checkpoint_fields(index)
        try:
            cp.write(where, cp.record(self.plan, index, op.where, reason, self.runner.stop_state, **fields))
        except OSError as exc:  # a full disk, a parent that is a file: the stop's reason still comes first
            again_at = f"lite6 run {file} --start-at {index + 1}"
            relative = op.args.get("relative") or op.args.get("tool")
            moved = " (its whole offset again, from where the arm is)" if relative else ""
            why = f"{where.parent} is not a directory" if isinstance(exc, (FileExistsError, NotADirectoryError)) \
                else f"{where}: {exc.strerror or exc}"
            return (f"the checkpoint could not be written ({why}); "
                    f"`{again_at}` runs step {index + 1} again{moved}")
        return f"`{self.again}` continues from step {index + 1} (checkpoint {where})"

    def _end_checkpoint(self) -> None:
        """A cycle-end stop keeps a checkpoint for --resume; a completed run removes it."""
        runner, where = self.runner, self.checkpoint
        if runner.cycle_stop:
            state = {**runner.stop_state, "path": runner.stop_state.get("path")}
            try:
                cp.write(where, cp.record(self.plan, runner.next, "the end of a cycle",
                                          "stopped at the end of a cycle", state))
            except OSError as exc:  # the run itself ended well: say so, and that --resume cannot continue
                self.env.info(f"the checkpoint could not be written ({where}: {exc.strerror or exc}): "
                              "--resume cannot continue from this cycle")
        else:
            cp.clear(where)

    # -- the run -------------------------------------------------------------------------------
    def _events(self, arm):
        from .progress import HumanProgress, JsonProgress
        from .validate import display_path

        env, req, plan = self.env, self.request, self.plan
        self.display = display = display_path(plan.path)
        if env.json:
            return JsonProgress(env, plan, display, quiet=req.quiet)
        # --step asks its questions on stderr, --trace and --dry-run print every frame there
        live = env.stderr_isatty and not (req.step is not None or env.trace or arm.dry_run)
        return HumanProgress(env, plan, display, steps=env.verbose > 0, quiet=req.quiet, live=live,
                             key=env.cycle_key, store=lambda: self.runner.store)

    def run(self) -> RunOutcome:
        """Connect, run every step from the start chosen, stop safely; raises as the runner does."""
        from ..app.reportlog import Background, Recording, parse_fields
        from .estimate import estimate
        from .runner import Options, Runner

        env, req, plan = self.env, self.request, self.plan
        if env.robot is None and plan.robot:
            env.robot = plan.robot  # the command line (and LITE6_ROBOT) win over the recipe
        self._check_scene()
        arm = env.arm()
        estimates = estimate(plan.steps, [0.0] * 6 if arm.dry_run else arm.joints(), plan.setup, req.speed_scale)
        events = self._events(arm)
        record = None if arm.dry_run else self._recorded(events, str(arm.target))
        options = Options(start=self.start, scale=req.speed_scale, estimates=estimates, pc=self.pc,
                          store=self.store, confirm=req.step(plan) if req.step is not None else None,
                          allow_recover=req.allow_recover, cycle_end=signals.cycle_end_requested,
                          resume=cp.carried(self.checkpoint) if req.resume else None)
        self.runner = runner = Runner(arm, plan, record or events, options, reconnect=env.reconnect,
                                      on_stop=self.on_stop)
        recording = Recording(req.log_file, parse_fields(req.log_fields), env.units) if req.log_file else None
        logger = Background(recording, arm.reports(recording.stream)).start() if recording else None
        signals.listen_for_cycle_end(ctrl_c=req.until_cycle_end, on_request=events.cycle_end_asked)
        try:
            elapsed = runner.run()
        finally:
            events.close()  # the progress line goes before anything else is said
            if record is not None:
                record.close(runner)
            signals.listen_for_cycle_end(off=True)
            if logger is not None:
                writer = logger.stop()  # after the arm has stopped: the last row is where it ended
                if logger.error is not None:
                    env.info(f"log: stopped early: {logger.error}")
                if writer is not None and not req.quiet and req.log_file:
                    env.info(writer.summary(req.log_file))
        if not arm.dry_run:
            self._end_checkpoint()
        return self._outcome(elapsed, arm.dry_run)

    def _recorded(self, events: Events, target: str) -> Recorded:
        """The progress display, and the step the arm is on in the record `lite6 view RECIPE`
        follows (app/runrecord.py)."""
        from .liverun import recorded

        return recorded(events, self.env.environ, self.plan, target, store=lambda: self.runner.store)

    def _check_scene(self) -> None:
        """With keep-out volumes in force (the cell's and the recipe's own), the whole recipe is
        rehearsed from where the arm is and refused, nothing sent, at any contact: the verdict
        `recipe check` gives (docs/KINEMATICS.md §8). The guard on every motion request
        (app/scene.py) then checks each step again as it is sent, with the same scene."""
        from ..app.scene import merged

        env, plan = self.env, self.plan
        scene = merged(env.scene(), plan.scene)
        env.use_scene(scene)
        if scene is None or not scene.objects or env.dry_run:
            return
        from ..app.startpoint import from_target
        from .simcheck import check, contacts_error

        result = check(plan, self.request.speed_scale, start=from_target(env, plan.robot), scene=scene)
        if result.contacts:
            raise contacts_error(plan, result.contacts)

    def _outcome(self, elapsed: float, dry_run: bool) -> RunOutcome:
        env, plan, runner = self.env, self.plan, self.runner
        total = len(plan.steps)
        data: dict[str, Any] = {"event": "end", "recipe": plan.name, "file": self.display, "steps": total,
                                "start_at": self.start + 1, "steps_run": runner.steps_run,
                                "elapsed": round(elapsed, 3), "ok": True}
        if runner.cycle_stop:
            data["stopped"] = "end of cycle"
            data["resume"] = self.again
        elif runner.ended_by is not None:
            data["stopped"] = str(runner.ended_by)
            data["exit"] = runner.ended_by.code
        if not dry_run:
            data["joints"] = [round(v, 4) for v in A.joints_from_wire(env.units, runner.arm.joints())]
            data["pose"] = [round(v, 4) for v in A.pose_from_wire(env.units, runner.arm.pose())]
        n = runner.steps_run
        done = f"{n} of {total} steps" if n <= total and not plan.loops else f"{n} steps run ({total} in the recipe)"
        note = (f"; stopped at the end of a cycle: `{self.again}` continues" if runner.cycle_stop
                else f"; {runner.ended_by}" if runner.ended_by is not None else "")
        code = runner.ended_by.code if runner.ended_by is not None else 0
        return RunOutcome(data, f"{plan.name}: {done} done in {elapsed:.1f} s{note}", code)
