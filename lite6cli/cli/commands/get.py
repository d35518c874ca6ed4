"""`lite6 get WHAT`: read one value from the controller (registers or the rich report)."""

from __future__ import annotations

import click

from ...app.env import Environment
from ..options import json_option
from ..reads import READERS, show_value

HELP = "\b\n" + "\n".join(f"  {k:<22} {v[0]}" for k, v in READERS.items())


@click.command(epilog="\b\nExamples:\n  lite6 get position\n  lite6 --json get joints\n\n" + HELP)
@click.argument("what", type=click.Choice(tuple(READERS)), metavar="WHAT")
@json_option
@click.pass_obj
def command(env: Environment, what: str) -> None:
    """Read a value: position, joints, tcp-offset, tcp-load, reduced-state, ... (see below)."""
    show_value(env, what)
