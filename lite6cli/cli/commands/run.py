"""`lite6 run FILE`: a YAML recipe, validated completely first, run step by step, stopped safely.

The run itself (checkpoint, resume, estimate, progress, log, cycle end, the result) is
recipe/session.py; this module is the Click command and its --step question."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.output import emit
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
               "  lite6 --json run recipes/tool_io_check.yaml           # one JSON event per step\n"
               "  lite6 run recipes/palletize.yaml --detach && lite6 job wait last   # a job (`lite6 job`)")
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
@click.option("--detach", is_flag=True,
              help="Run it as a job in the background: print its id and return (see `lite6 job`).")
@json_option
@click.pass_obj
def command(env: Environment, file: str, step_mode: bool, start_at: int | None, speed_scale: float,
            checkpoint_file: str | None, resume: bool, until_cycle_end: bool, allow_recover: bool,
            quiet: bool, log_file: str | None, log_fields: str | None, detach: bool) -> None:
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

    --detach checks the recipe, then runs it as a job of its own that goes
    on after this command returns: `lite6 job status|wait|stop ID`. With
    -r @GROUP each arm gets a job of its own.
    """
    from ...recipe.session import RunRequest, RunSession

    request = RunRequest(file, start_at=start_at, resume=resume, speed_scale=speed_scale,
                         checkpoint_file=checkpoint_file, until_cycle_end=until_cycle_end,
                         allow_recover=allow_recover, quiet=quiet, log_file=log_file, log_fields=log_fields,
                         step=(lambda plan: _confirm(env, len(plan.steps))) if step_mode else None)
    session = RunSession(env, request)  # the recipe checked, --resume's checkpoint read: nothing sent
    if detach:
        _detach(env, session, request)
        return
    outcome = session.run()
    emit(env, outcome.document, lambda e, d: e.stdout.write(outcome.summary + "\n"))
    if outcome.exit_code:
        raise click.exceptions.Exit(outcome.exit_code)  # the recipe's `stop: {exit: N}`


def _detach(env: Environment, session, request) -> None:
    """Start the checked run as a job (app/jobs.py): the same line, with --json for its step events."""
    import os

    from ...app import jobs
    from ...errors import BadInput

    if request.step is not None:
        raise BadInput("--step asks on the terminal, and a detached job has none: use one")
    _say_if_in_process(env, session.plan.robot)
    argv: list[str] = [*(["-r", env.robot] if env.robot else []),
                       *(["-i", env.inventory_option] if env.inventory_option else []),
                       *(["--scene", env.scene_option] if env.scene_option else []),
                       "--timeout", repr(env.timeout), *(["--wait-lease", repr(env.wait_lease)] if env.wait_lease else []),
                       *(["--radians"] if env.radians else []), *(["--trace"] if env.trace else []),
                       *(["--dry-run"] if env.dry_run else []), *(["-v"] * env.verbose), "--json",
                       "run", request.file, "--speed-scale", repr(request.speed_scale),
                       *(["--start-at", str(request.start_at)] if request.start_at else []),
                       *(["--resume"] if request.resume else []),
                       *(["--checkpoint", request.checkpoint_file] if request.checkpoint_file else []),
                       *(["--until-cycle-end"] if request.until_cycle_end else []),
                       *(["--allow-recover"] if request.allow_recover else []), *(["--quiet"] if request.quiet else []),
                       *(["--log", request.log_file] if request.log_file else []),
                       *(["--log-fields", request.log_fields] if request.log_fields else [])]
    record = jobs.start(env.environ, argv, cwd=os.getcwd(), recipe=request.file, robot=env.robot,
                        checkpoint=str(session.checkpoint.absolute()))
    data = {"job": record["job"], "status": "running", "pid": record["pid"], "recipe": request.file,
            "robot": env.robot, "checkpoint": record["checkpoint"], "log": jobs.status(env.environ, record["job"])["log"]}

    def human(e: Environment, d: dict) -> None:
        e.stdout.write(f"job {d['job']} started: {d['recipe']} on {d['robot'] or 'the default arm'} (pid {d['pid']})\n"
                       f"  `lite6 job status {d['job']}`, `lite6 job wait {d['job']}`, `lite6 job stop {d['job']}`\n")

    emit(env, data, human)


def _say_if_in_process(env: Environment, recipe_robot: str | None) -> None:
    """A job on an in-process simulator moves an arm of its own: say so (docs/AUTOMATION.md §6)."""
    from ...app.inventory import lookup
    from ...app.simhost import in_process
    from ...client.targets import parse_target, resolve_target

    robot = env.robot or recipe_robot
    host = lookup(robot, env.inventory_option, env.environ, env.config)
    target = parse_target(host.target) if host is not None else resolve_target(robot, env.environ, env.config)
    if target.kind == "sim" and not env.dry_run and in_process(env.environ, env.config):
        env.warn(f"the job runs {target} in its own process (in-process simulator): other commands see that arm "
                 "as it was saved, until the job ends")
