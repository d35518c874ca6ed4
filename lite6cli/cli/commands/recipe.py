"""`lite6 recipe check FILE`: validate, then run on a throwaway simulator, without moving the arm."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.output import emit, print_table
from ...errors import ControllerError
from ..options import json_option


@click.group(epilog="\b\nExamples:\n  lite6 recipe check recipes/palletize.yaml\n"
             "  lite6 --json recipe check recipes/pick_and_place.yaml")
def command() -> None:
    """Recipe tools: check a recipe without moving the arm."""


@command.command("check", epilog="\b\nExamples:\n  lite6 recipe check recipes/draw_square_circle.yaml\n"
                 "  lite6 recipe check recipes/palletize.yaml --speed-scale 0.5\n"
                 "  lite6 recipe check recipes/until_input.yaml --input controller.3=1")
@click.argument("file", type=click.Path(dir_okay=False), metavar="FILE")
@click.option("--speed-scale", type=click.FloatRange(0, 1, min_open=True), default=1.0, show_default=True,
              metavar="F", help="Time the run as `lite6 run --speed-scale F` would.")
@click.option("--input", "inputs", multiple=True, metavar="IO.N=L",
              help="An input level for the rehearsal: controller.3=1, tool.0=1 (repeatable).")
@json_option
@click.pass_obj
def check(env: Environment, file: str, speed_scale: float, inputs: tuple[str, ...]) -> None:
    """Validate FILE (and every file it calls), then run it on a throwaway, fast simulator.

    Every target must be reachable and no joint limit, speed limit or safety
    boundary may be hit, starting from a freshly powered-on arm (all joints at
    zero). Inputs that wait_for steps wait for are taken as arrived. Prints the
    simulated duration of each step and of the whole; exit 2 for an invalid
    recipe, 4 when a step fails on the simulator. Conditions read the
    simulator's inputs (all 0 unless --input sets them); a loop that ends on
    a condition is taken at most 3 times, and the check says how often each
    was taken.
    """
    from ...recipe.simcheck import check as simulate
    from ...recipe.validate import display_path, load_plan

    levels = _inputs(inputs)
    plan = load_plan(file)
    result = simulate(plan, speed_scale, inputs=levels)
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
    if result.loops:
        data["loops"] = result.loops
        data["notes"] = result.notes

    def human(e: Environment, d: dict) -> None:
        e.stdout.write(f"{d['file']}: valid; {total} steps, every one runs on the simulator\n")
        print_table(e, ("step", "action", "where", "duration", "what"),
                    [(s["step"], s["action"], f"{s['file']}:{s['line']}", f"{s['duration']:.2f} s", s["label"])
                     for s in d["steps"]])
        for where, n in d.get("loops", {}).items():
            e.stdout.write(f"loop {where}: taken {n} time{'s' if n != 1 else ''} in the rehearsal\n")
        for note in d.get("notes", ()):
            e.stdout.write(f"note: {note}\n")
        e.stdout.write(f"total {d['total']:.2f} s (simulated)\n")

    emit(env, data, human)


def _inputs(given: tuple[str, ...]) -> dict[tuple[str, int], int]:
    from ...app.pins import pin_range
    from ...errors import BadInput

    out = {}
    for text in given:
        where, _, level = text.partition("=")
        kind, _, pin = where.partition(".")
        if kind not in ("controller", "tool") or not pin.isdigit() or level not in ("0", "1") \
                or int(pin) not in pin_range(kind, True):
            raise BadInput(f"--input {text}: expected controller.N=0|1 or tool.N=0|1 (an input pin)")
        out[(kind, int(pin))] = int(level)
    return out
