"""`lite6 run FILE`: a YAML recipe, validated completely first, run step by step, stopped safely."""

from __future__ import annotations

from pathlib import Path

import click

from ...app import signals
from ...app import values as A
from ...app.env import Environment
from ...app.output import emit
from ...errors import BadInput
from ..options import json_option, number

ANSWERS = {"": "run", "y": "run", "yes": "run", "n": "skip", "s": "skip", "skip": "skip", "q": "quit",
           "quit": "quit"}


def _confirm(env: Environment, total: int):
    stdin = click.get_text_stream("stdin")

    def ask(index: int, op) -> str:
        while True:
            env.stderr.write(f"step {index + 1} of {total}: {op.label} ({op.where}) - run it? "
                             "[Y]es / [s]kip / [q]uit ")
            env.stderr.flush()
            line = stdin.readline()
            if not stdin.isatty():
                env.stderr.write("\n")  # the answer was not echoed
            if not line:
                return "quit"
            answer = ANSWERS.get(line.strip().lower())
            if answer is not None:
                return answer

    return ask


@click.command(epilog="\b\nExamples:\n  lite6 run recipes/pick_and_place.yaml\n"
               "  lite6 run recipes/palletize.yaml --speed-scale 0.5 --step\n"
               "  lite6 --dry-run run recipes/draw_square_circle.yaml   # show the frames only\n"
               "  lite6 run recipes/main_cell.yaml --resume             # after a stop\n"
               "  lite6 run recipes/palletize.yaml -v                   # a line per step\n"
               "  lite6 run recipes/palletize.yaml --quiet              # the result only\n"
               "  lite6 --json run recipes/tool_io_check.yaml           # one JSON event per step")
@click.argument("file", type=click.Path(dir_okay=False), metavar="FILE")
@click.option("--step", "step_mode", is_flag=True, help="Confirm each step before it runs (no blending).")
@click.option("--start-at", type=click.IntRange(min=1), metavar="N", help="Begin at step N (setup still applies).")
@click.option("--speed-scale", type=number(0, 1, min_open=True), default=1.0, show_default=True,
              metavar="F", help="Scale every speed by F (0 < F <= 1).")
@click.option("--checkpoint", "checkpoint_file", type=click.Path(dir_okay=False), metavar="FILE",
              help="Where a stopped run writes its checkpoint (default: $XDG_STATE_HOME/lite6/recipes/).")
@click.option("--resume", is_flag=True, help="Continue from the step a stopped run did not finish.")
@click.option("--until-cycle-end", is_flag=True,
              help="Ctrl-C asks for a stop at the end of the cycle (a second one stops at once); SIGUSR1 "
                   "always does.")
@click.option("--allow-recover", is_flag=True, help="Let the recipe's `recover` steps clear a controller error.")
@click.option("-q", "--quiet", is_flag=True, help="Nothing on stderr but errors; stdout keeps the result.")
@click.option("--log", "log_file", type=click.Path(dir_okay=False), metavar="FILE",
              help="Record the report stream to FILE meanwhile, as `lite6 log FILE` does.")
@click.option("--log-fields", metavar="LIST", help="The fields --log records (as `lite6 log --fields`).")
@json_option
@click.pass_obj
def command(env: Environment, file: str, step_mode: bool, start_at: int | None, speed_scale: float,
            checkpoint_file: str | None, resume: bool, until_cycle_end: bool, allow_recover: bool,
            quiet: bool, log_file: str | None, log_fields: str | None) -> None:
    """Run a YAML recipe on the arm (see recipes/ for examples).

    The whole recipe, with every file it calls, is validated before the first
    frame is sent. On a controller error, a lost connection or Ctrl-C the arm
    is stopped first; then the step is reported and a checkpoint is written,
    so that --resume continues from the step that did not finish (a relative
    step ends at the target it had when it started, never past it, inside a
    loop too).

    SIGUSR1 (`kill -USR1 PID`) asks for a stop at the end of the current
    cycle (an iteration of the outermost loop): the run ends there with a
    checkpoint, exit 0, and --resume continues with the next cycle. In the
    shell, F4 asks the same.

    On a terminal one line shows the run's progress: a bar, the elapsed and
    the estimated remaining time, the cycle and the step (by its path).
    -v adds a line per step; --quiet leaves errors and the result only.
    """
    from ...app.reportlog import Background, Recording, parse_fields
    from ...recipe import checkpoint as cp
    from ...recipe.estimate import estimate
    from ...recipe.progress import HumanProgress, JsonProgress
    from ...recipe.runner import Options, Runner
    from ...recipe.validate import display_path, load_plan

    if quiet and env.verbose:
        raise BadInput("--quiet and -v ask for less and for more: use one")
    plan = load_plan(file)
    total = len(plan.steps)
    if resume and start_at:
        raise BadInput("--resume and --start-at both choose the first step: use one")
    if start_at and start_at > total:
        raise BadInput(f"--start-at {start_at}: the recipe has {total} step{'s' if total != 1 else ''}")
    where = Path(checkpoint_file) if checkpoint_file else cp.default_path(plan.path, env.environ)
    pc = store = None
    if resume:
        start, pc, store = cp.resume_state(where, plan)
    else:
        start = (start_at or 1) - 1
    if env.robot is None and plan.robot:
        env.robot = plan.robot  # the command line (and LITE6_ROBOT) win over the recipe
    arm = env.arm()
    estimates = estimate(plan.steps, [0.0] * 6 if arm.dry_run else arm.joints(), plan.setup, speed_scale)
    display = display_path(plan.path)
    if env.json:
        events = JsonProgress(env, plan, display, quiet=quiet)
    else:
        # --step asks its questions on stderr, --trace and --dry-run print every frame there
        live = env.stderr_isatty and not (step_mode or env.trace or arm.dry_run)
        events = HumanProgress(env, plan, display, steps=env.verbose > 0, quiet=quiet, live=live,
                               key=env.cycle_key, store=lambda: runner.store)
    again = f"lite6 run {file} --resume" + (f" --checkpoint {checkpoint_file}" if checkpoint_file else "")

    def on_stop(index: int, op, reason: str) -> str:
        fields = runner.checkpoint_fields(index)
        try:
            cp.write(where, cp.record(plan, index, op.where, reason, runner.stop_state, **fields))
        except OSError as exc:  # a full disk, a parent that is a file: the stop's reason still comes first
            again_at = f"lite6 run {file} --start-at {index + 1}"
            relative = op.args.get("relative") or op.args.get("tool")
            moved = " (its whole offset again, from where the arm is)" if relative else ""
            why = f"{where.parent} is not a directory" if isinstance(exc, (FileExistsError, NotADirectoryError)) \
                else f"{where}: {exc.strerror or exc}"
            return (f"the checkpoint could not be written ({why}); "
                    f"`{again_at}` runs step {index + 1} again{moved}")
        return f"`{again}` continues from step {index + 1} (checkpoint {where})"

    options = Options(start=start, scale=speed_scale, estimates=estimates, pc=pc, store=store,
                      confirm=_confirm(env, total) if step_mode else None, allow_recover=allow_recover,
                      cycle_end=signals.cycle_end_requested, resume=cp.carried(where) if resume else None)
    runner = Runner(arm, plan, events, options, reconnect=env.reconnect, on_stop=on_stop)
    recording = Recording(log_file, parse_fields(log_fields), env.units) if log_file else None
    logger = Background(recording, arm.reports(recording.stream)).start() if recording else None
    signals.listen_for_cycle_end(ctrl_c=until_cycle_end, on_request=events.cycle_end_asked)
    try:
        elapsed = runner.run()
    finally:
        events.close()  # the progress line goes before anything else is said
        signals.listen_for_cycle_end(off=True)
        if logger is not None:
            writer = logger.stop()  # after the arm has stopped: the last row is where it ended
            if logger.error is not None:
                env.info(f"log: stopped early: {logger.error}")
            if writer is not None and not quiet:
                env.info(writer.summary(log_file))
    if not arm.dry_run:
        if runner.cycle_stop:
            state = {**runner.stop_state, "path": runner.stop_state.get("path")}
            try:
                cp.write(where, cp.record(plan, runner.next, "the end of a cycle", "stopped at the end of a cycle",
                                          state))
            except OSError as exc:  # the run itself ended well: say so, and that --resume cannot continue
                env.info(f"the checkpoint could not be written ({where}: {exc.strerror or exc}): "
                         "--resume cannot continue from this cycle")
        else:
            cp.clear(where)
    data = {"event": "end", "recipe": plan.name, "file": display, "steps": total, "start_at": start + 1,
            "steps_run": runner.steps_run, "elapsed": round(elapsed, 3), "ok": True}
    if runner.cycle_stop:
        data["stopped"] = "end of cycle"
        data["resume"] = again
    elif runner.ended_by is not None:
        data["stopped"] = str(runner.ended_by)
        data["exit"] = runner.ended_by.code
    if not arm.dry_run:
        data["joints"] = [round(v, 4) for v in A.joints_from_wire(env.units, runner.arm.joints())]
        data["pose"] = [round(v, 4) for v in A.pose_from_wire(env.units, runner.arm.pose())]
    done = (f"{d_run} of {total} steps" if (d_run := runner.steps_run) <= total and not plan.loops
            else f"{d_run} steps run ({total} in the recipe)")
    note = (f"; stopped at the end of a cycle: `{again}` continues" if runner.cycle_stop
            else f"; {runner.ended_by}" if runner.ended_by is not None else "")
    emit(env, data, lambda e, d: e.stdout.write(f"{plan.name}: {done} done in {elapsed:.1f} s{note}\n"))
    if runner.ended_by is not None and runner.ended_by.code:
        raise click.exceptions.Exit(runner.ended_by.code)  # the recipe's `stop: {exit: N}`
