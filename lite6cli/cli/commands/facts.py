"""`lite6 facts`: everything a playbook branches on, in one document (the reads: app/facts.py)."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.output import emit, print_table
from ..options import json_option


@click.command(epilog="\b\nExamples:\n  lite6 facts\n  lite6 --json facts\n  lite6 -i lab.yaml -r @cell --json facts")
@json_option
@click.pass_obj
def command(env: Environment) -> None:
    """Versions, serial, state, mode, errors, settings, limits, reduced mode and IO, read only."""
    from ...app import facts
    from ...errors import BadInput

    if env.dry_run:
        raise BadInput("dry run: `facts` reads the arm, which a dry run does not connect to: nothing was read")
    data = facts.gather(env.arm(), env.units)
    emit(env, data, lambda e, d: print_table(e, ("fact", "value"), facts.rows(d)))
