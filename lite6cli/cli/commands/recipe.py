"""`lite6 recipe check FILE`: validate, then run on a throwaway simulator, without moving the arm."""

from __future__ import annotations

from typing import Any

import click

from ...app import values as A
from ...app.env import Environment
from ...app.output import emit, format_value, print_table
from ...errors import BadInput, ControllerError
from ..options import VIEW_OPTIONS, json_option, number, view_options


@click.group(epilog="\b\nExamples:\n  lite6 recipe check recipes/palletize.yaml\n"
             "  lite6 --json recipe check recipes/pick_and_place.yaml\n"
             "  lite6 recipe plot recipes/pick_and_place.yaml -o path.svg")
def command() -> None:
    """Recipe tools: check or plot a recipe without moving the arm."""


def _rehearsal_options(fn):
    """How the throwaway simulator rehearses, the same for `check` and `plot`."""
    for option in (
        json_option,
        click.option("--input-script", "script_file", type=click.Path(dir_okay=False, exists=True),
                     metavar="SCRIPT", help="Timed inputs for the rehearsal: a schedule as `lite6 sim script` plays."),
        click.option("--input", "inputs", multiple=True, metavar="IO.N=L",
                     help="An input level for the rehearsal: controller.3=1, tool.0=1 (repeatable)."),
        click.option("--speed-scale", type=number(0, 1, min_open=True), default=1.0, show_default=True,
                     metavar="F", help="Rehearse as `lite6 run --speed-scale F` would move."),
    ):
        fn = option(fn)
    return click.pass_obj(fn)


def _rehearsal_inputs(env: Environment, inputs: tuple[str, ...], script_file: str | None):
    """The --input levels and the --input-script schedule, checked before anything runs."""
    from ...app.siminputs import input_levels, read_script

    return input_levels(inputs), read_script(script_file, env.units) if script_file else None


@command.command("check", epilog="\b\nExamples:\n  lite6 recipe check recipes/draw_square_circle.yaml\n"
                 "  lite6 recipe check recipes/palletize.yaml --speed-scale 0.5\n"
                 "  lite6 recipe check recipes/control/until_input.yaml --input controller.3=1\n"
                 "  lite6 recipe check recipes/rehearsal/wait_for_part.yaml "
                 "--input-script recipes/rehearsal/wait_for_part.inputs.yaml\n"
                 "  lite6 recipe check recipes/pick_and_place.yaml --view --port 8082 --seconds 1")
@click.argument("file", type=click.Path(dir_okay=False), metavar="FILE")
@click.option("--view", "view", is_flag=True,
              help="Then serve the rehearsal as `lite6 view FILE` does (contacts and a failing step in red) "
                   "until Ctrl-C; the exit code is still the check's.")
@view_options
@_rehearsal_options
def check(env: Environment, file: str, speed_scale: float, inputs: tuple[str, ...], script_file: str | None,
          view: bool, **page: Any) -> None:
    """Validate FILE (and every file it calls), then run it on a throwaway, fast simulator.

    Every target must be reachable and no joint limit, speed limit or safety
    boundary may be hit, starting from the target's current joints and
    settings (TCP offset, payload, limits, reduced mode, boundary, world
    offset, gravity: read over the protocol, nothing written), or from a
    freshly powered-on arm with --dry-run or when the target cannot be
    reached (said on stderr). Inputs that wait_for steps wait for are taken
    as arrived. Prints the simulated duration of each step and of the whole,
    and the pose the arm ends at; exit 2 for an invalid recipe, 4 when a step
    fails on the simulator. Conditions read the simulator's inputs (all 0
    unless --input sets them); a loop that ends on a condition is taken at
    most 3 times, and the check says how often each was taken. With
    --input-script the inputs change on the simulator's clock as the schedule
    says (`{after: 2, input: {controller: 3, value: 1}}`, the format of `lite6
    sim script`): wait_for waits for them, and a loop on a condition runs until
    the schedule has nothing more to change.

    With --view the rehearsal is then served as a page, the one `lite6 view
    FILE` serves (--port, --bind, --open, --fps, --seconds as there): the path,
    the steps, contacts with the scene and a failing step in red, a ghost arm
    to scrub along it, and the live arm. Needs viser: pip install 'lite6cli[view]'.
    """
    from ...app.scene import merged
    from ...app.startpoint import describe, from_target, say_not_copied
    from ...recipe.simcheck import check as simulate
    from ...recipe.simcheck import contacts_error
    from ...recipe.validate import display_path, load_plan

    _page_options(view)
    levels, script = _rehearsal_inputs(env, inputs, script_file)
    plan = load_plan(file)
    start = from_target(env, plan.robot)
    result = simulate(plan, speed_scale, inputs=levels, start=start, script=script,
                      scene=merged(env.scene(), plan.scene), trace=view)
    say_not_copied(env, start)
    total = len(plan.steps)
    problem: Exception | None = None
    if result.contacts:
        problem = contacts_error(plan, result.contacts)
    elif result.failure is not None:
        index = result.failed_step if result.failed_step is not None else 0
        op = plan.steps[index] if index < total else None
        where = f"step {index + 1} of {total} ({op.where}, {op.label})" if op else "the setup"
        cause = result.failure.__cause__ or result.failure
        problem = ControllerError(f"{where} fails on the simulator: {cause}",
                                  hint="change the step (or what comes before it); `lite6 run` would stop there")
    if problem is not None:
        if view:  # the verdict first, the page to look at it, and the verdict's exit code at the end
            env.stderr.write(f"lite6: warning: {problem} (drawn in red on the page)\n")
            _serve(env, plan, result, page)
        raise problem
    # a step's duration sums every time it ran; "runs" says how often (0: a branch not taken)
    steps = [{"step": i + 1, **op.describe(), "duration": round(result.durations.get(i, 0.0), 3),
              "runs": result.runs.get(i, 0)} for i, op in enumerate(plan.steps)]
    data = {"recipe": plan.name, "file": display_path(plan.path), "valid": True, "simulated": True,
            "start": describe(env, start), "steps": steps, "total": round(result.total, 3),
            "end": {"joints": [round(v, 6) for v in A.joints_from_wire(env.units, result.end_joints)],
                    "pose": [round(v, 6) for v in A.pose_from_wire(env.units, result.end_pose)]}}
    if result.loops:
        data["loops"] = result.loops
        data["notes"] = result.notes
    factor = _sim_speed(env, start)
    if factor is not None and factor != 1.0:  # the simulator in force moves this much faster
        data["target_speed"] = factor
        data["target_seconds"] = round(result.total / factor, 3)

    def human(e: Environment, d: dict) -> None:
        e.stdout.write(f"{d['file']}: valid; {total} steps, every one runs on the simulator\n")
        e.stdout.write(f"start: {_start_line(d['start'])}\n")
        print_table(e, ("step", "action", "where", "runs", "duration", "what"),
                    [(s["step"], s["action"], f"{s['file']}:{s['line']}", s["runs"] or "-", _duration(s),
                      s["label"]) for s in d["steps"]])
        if any(s["runs"] > 1 for s in d["steps"]):
            e.stdout.write("duration: the step's simulated time summed over all its runs\n")
        for where, n in d.get("loops", {}).items():
            e.stdout.write(f"loop {where}: taken {n} time{'s' if n != 1 else ''} in the rehearsal\n")
        for note in d.get("notes", ()):
            e.stdout.write(f"note: {note}\n")
        unit = A.angle_unit(e.units)
        e.stdout.write(f"end: pose (mm, {unit}) {format_value(tuple(round(v, 3) for v in d['end']['pose']))}\n")
        e.stdout.write(f"total {d['total']:.2f} s (simulated)\n")
        if "target_speed" in d:
            e.stdout.write(f"at the simulator's speed ({d['target_speed']:g}x, LITE6_SIM_SPEED) that is about "
                           f"{d['target_seconds']:.2f} s of wall time\n")

    emit(env, data, human)
    if view:
        _serve(env, plan, result, page)


def _page_options(view: bool) -> None:
    """The page's options need --view (they would be ignored without it)."""
    ctx = click.get_current_context()
    given = [name for name in VIEW_OPTIONS
             if ctx.get_parameter_source(name) not in (click.core.ParameterSource.DEFAULT, None)]
    if given and not view:
        flag = "--open" if given[0] == "open_browser" else f"--{given[0]}"
        raise BadInput(f"{flag} is an option of the page: add --view")
    if view:
        from ...plot.viewserver import load_viser
        from ..liveview import address

        address(ctx.params["bind"])
        load_viser()  # before the rehearsal: a missing extra is said at once


def _serve(env: Environment, plan, result, page: dict[str, Any]) -> None:
    """The page of this rehearsal, as `lite6 view FILE` serves it; the URL on stderr under --json
    (stdout holds the one document)."""
    from ...recipe.pathview import view as path_of
    from ...recipe.validate import display_path
    from ..liveview import serve

    path = path_of(plan, result, display_path(plan.path))
    serve(env, **page, path=path, recipe=str(plan.path), digest=plan.digest,
          out=env.stderr if env.json else None)


def _sim_speed(env: Environment, start) -> float | None:
    """The time factor of the simulator the check read its start from (None: an arm, or none)."""
    from ...app.simhost import speed_of
    from ...client.targets import parse_target

    if start is None or not start.target.startswith("sim"):
        return None
    return speed_of(parse_target(start.target).name, env.environ, env.config)


def _duration(step: dict) -> str:
    if not step["runs"]:
        return "not taken"  # a branch the rehearsal did not enter (or after a stop)
    if step["runs"] == 1:
        return f"{step['duration']:.2f} s"
    return f"{step['duration']:.2f} s ({step['duration'] / step['runs']:.2f} s each)"


def _start_line(start: dict) -> str:
    if start["from"] == "fresh":
        return "a freshly powered-on arm"
    copied = start["settings_copied"]
    settings = f"its {', '.join(copied)}" if copied else "settings as on a fresh arm"
    return f"{start['target']} as it is now (its joints, {settings})"


@command.command("plot", epilog="\b\nExamples:\n  lite6 recipe plot recipes/pick_and_place.yaml -o path.svg\n"
                 "  lite6 recipe plot recipes/palletize.yaml -o part.png --steps 3-10\n"
                 "  lite6 recipe plot recipes/draw_square_circle.yaml -o joints.pdf --joints\n"
                 "  lite6 recipe plot recipes/pick_and_place.yaml -o both.svg --log arm.csv\n"
                 "  lite6 recipe plot recipes/pick_and_place.yaml -o now.svg --from-target\n"
                 "  lite6 recipe plot recipes/control/until_input.yaml -o cycle.svg --input controller.3=1")
@click.argument("file", type=click.Path(dir_okay=False), metavar="FILE")
@click.option("-o", "--output", required=True, type=click.Path(dir_okay=False), metavar="PICTURE",
              help="The picture to write: .svg, .png or .pdf.")
@click.option("--steps", "steps_text", metavar="A-B", help="Only steps A to B (numbers as `recipe check` lists them).")
@click.option("--joints", is_flag=True, help="Joint angles over time against their limits, instead of the path.")
@click.option("--log", "log_file", type=click.Path(dir_okay=False, exists=True), metavar="LOG",
              help="Draw a `lite6 log` file's TCP path too, over the planned one.")
@click.option("--from-target", is_flag=True,
              help="Start from the target's joints and settings, as `recipe check` does (read only).")
@_rehearsal_options
def plot(env: Environment, file: str, output: str, steps_text: str | None, joints: bool, log_file: str | None,
         from_target: bool, speed_scale: float, inputs: tuple[str, ...], script_file: str | None) -> None:
    """Draw the TCP path FILE makes, as rehearsed on a throwaway simulator.

    The path is the simulated controller's own (blends, arcs and joint moves
    as the arm moves them), in top, front and side views and in 3D, with the
    Lite 6's reach, the safety boundary when the recipe turns it on, named
    poses, where the gripper, vacuum or outputs switch, the start and the end;
    line style shows the kind of move. A step that would fail is drawn red with
    its file:line (and the command exits 4). The rehearsal starts from a
    freshly powered-on arm and nothing is sent to the arm; with --from-target
    it starts from the target's joints and settings, as `recipe check` does
    (those are read; nothing is written). Needs matplotlib: pip install
    'lite6cli[plot]'.
    """
    from ...plot.draw import draw, format_of, load_matplotlib
    from ...plot.scene import parse_steps
    from ...recipe.pathplot import scene as plan_scene
    from ...recipe.simcheck import check as simulate
    from ...recipe.validate import display_path, load_plan

    format_of(output)
    load_matplotlib()  # before the rehearsal: a missing extra is said at once
    levels, script = _rehearsal_inputs(env, inputs, script_file)
    plan = load_plan(file)
    first, last = parse_steps(steps_text, len(plan.steps))
    start = None
    if from_target:
        from ...app.startpoint import from_target as read_start

        start = read_start(env, plan.robot, "the plot")
    from ...app.scene import merged

    keepout = merged(env.scene(), plan.scene)
    result = simulate(plan, speed_scale, inputs=levels, trace=True, start=start, script=script, scene=keepout)
    if start is not None:
        from ...app.startpoint import say_not_copied

        say_not_copied(env, start)
    picture = plan_scene(plan, result, first, last, display_path(plan.path), joints=joints,
                         keepout=keepout if keepout is not None and keepout.objects else None)
    if log_file:
        from ...app.reportlog import read_log
        from ...plot.logscene import path_segment

        seg = path_segment(read_log(log_file))
        if seg is not None:
            picture.segments.append(seg)
    draw(picture, output, views=not joints)
    data = {"recipe": plan.name, "file": display_path(plan.path), "picture": output,
            "steps": [first + 1, last + 1], "points": len(picture.points()), "digest": picture.digest(),
            "ok": result.failure is None}
    if result.failure is not None:
        data["failure"] = picture.notes[0] if picture.notes else str(result.failure)
    if result.contacts:
        data["contacts"] = [{"step": i + 1, "link": c.link, "object": c.obstacle,
                             "point": [round(v, 3) for v in c.point]} for i, c in result.contacts]
    failing = bool(result.contacts) or result.failure is not None
    if not (failing and env.json):  # --json: one document, the error's, which carries the picture's data
        emit(env, data, lambda e, d: e.stdout.write(f"{d['file']}: drew {d['points']} points to {output}\n"))
    if result.contacts:
        from ...recipe.simcheck import contacts_error

        error = contacts_error(plan, result.contacts)
        raise BadInput(f"{error} (drawn in red in {output})", hint=error.hint, details=[data])
    if result.failure is not None:
        raise ControllerError(str(data["failure"]) + f" (drawn in red in {output})", details=[data],
                              hint="change the step (or what comes before it); `lite6 run` would stop there")
