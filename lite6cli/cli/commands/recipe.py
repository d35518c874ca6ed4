"""`lite6 recipe check FILE`: validate, then run on a throwaway simulator, without moving the arm."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.output import emit, print_table
from ...errors import ControllerError
from ..options import json_option, number


@click.group(epilog="\b\nExamples:\n  lite6 recipe check recipes/palletize.yaml\n"
             "  lite6 --json recipe check recipes/pick_and_place.yaml")
def command() -> None:
    """Recipe tools: check a recipe without moving the arm."""


@command.command("check", epilog="\b\nExamples:\n  lite6 recipe check recipes/draw_square_circle.yaml\n"
                 "  lite6 recipe check recipes/palletize.yaml --speed-scale 0.5")
@click.argument("file", type=click.Path(dir_okay=False), metavar="FILE")
@click.option("--speed-scale", type=number(0, 1, min_open=True), default=1.0, show_default=True,
              metavar="F", help="Time the run as `lite6 run --speed-scale F` would.")
@json_option
@click.pass_obj
def check(env: Environment, file: str, speed_scale: float) -> None:
    """Validate FILE (and every file it calls), then run it on a throwaway, fast simulator.

    Every target must be reachable and no joint limit, speed limit or safety
    boundary may be hit, starting from a freshly powered-on arm (all joints at
    zero). Inputs that wait_for steps wait for are taken as arrived. Prints the
    simulated duration of each step and of the whole; exit 2 for an invalid
    recipe, 4 when a step fails on the simulator.
    """
    from ...recipe.simcheck import check as simulate
    from ...recipe.validate import display_path, load_plan

    plan = load_plan(file)
    result = simulate(plan, speed_scale)
    total = len(plan.steps)
    if result.failure is not None:
        index = result.failed_step if result.failed_step is not None else 0
        op = plan.steps[index] if index < total else None
        where = f"step {index + 1} of {total} ({op.where}, {op.label})" if op else "the setup"
        cause = result.failure.__cause__ or result.failure
        raise ControllerError(f"{where} fails on the simulator: {cause}",
                              hint="change the step (or what comes before it); `lite6 run` would stop there")
    steps = [{"step": i + 1, **op.describe(), "duration": round(result.durations.get(i, 0.0), 3)}
             for i, op in enumerate(plan.steps)]
    data = {"recipe": plan.name, "file": display_path(plan.path), "valid": True, "simulated": True,
            "steps": steps, "total": round(result.total, 3)}

    def human(e: Environment, d: dict) -> None:
        e.stdout.write(f"{d['file']}: valid; {total} steps, every one runs on the simulator\n")
        print_table(e, ("step", "action", "where", "duration", "what"),
                    [(s["step"], s["action"], f"{s['file']}:{s['line']}", f"{s['duration']:.2f} s", s["label"])
                     for s in d["steps"]])
        e.stdout.write(f"total {d['total']:.2f} s (simulated)\n")

    emit(env, data, human)
