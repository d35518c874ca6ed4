"""`lite6 apply FILE.yaml`: make a declarative arm configuration true (app/armconfig.py)."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.output import emit
from ..options import json_option


@click.command(epilog="\b\nA FILE maps `lite6 set` settings to their values, for example:\n\n"
               "\b\n  tcp-offset: [0, 0, 60, 0, 0, 0]\n  tcp-load: [0.5, 0, 0, 30]\n"
               "  collision-sensitivity: 3\n  fence: off\n\n"
               "\b\nExamples:\n  lite6 apply cell.yaml\n  lite6 apply cell.yaml --check --diff\n"
               "  lite6 -i lab.yaml -r @cell --json apply cell.yaml")
@click.argument("file", type=click.Path(dir_okay=False))
@click.option("--check", is_flag=True, help="Read the arm and say what would change; write nothing.")
@click.option("--diff", is_flag=True, help="Show each changed setting before and after.")
@json_option
@click.pass_obj
def command(env: Environment, file: str, check: bool, diff: bool) -> None:
    """Make the settings in FILE true: checked whole first, then read, and only what differs written."""
    from ...app import armconfig, converge

    entries = armconfig.load(file, env.units)  # every mistake at file:line:column, nothing sent
    reading = None if env.dry_run else converge.Reading(env.arm, env.units)
    changes = armconfig.apply(reading, env.units, entries, check, env.arm)
    data = armconfig.document(file, changes, check, diff)

    def human(e: Environment, d: dict) -> None:
        for c in changes:
            shown = converge.words(c.values)
            verb = ("would change to" if check else "set to") if c.changed else "already"
            e.stdout.write(f"{c.what} {verb} {shown}\n")
            if diff and c.changed and c.before is not None:
                e.stdout.write(f"- {converge.words(c.before)}\n+ {shown}\n")
        count = sum(c.changed for c in changes)
        e.stdout.write(f"{count} of {len(changes)} setting(s) {'would change' if check else 'changed'}\n")

    emit(env, data, human)
