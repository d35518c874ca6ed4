"""`lite6 status`: everything a user checks first."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.output import emit
from ..options import json_option
from ..reads import render_status, status_data


@click.command(epilog="\b\nExamples:\n  lite6 status\n  lite6 --json status | jq .joints")
@json_option
@click.pass_obj
def command(env: Environment) -> None:
    """State, mode, error and warning codes with their meaning, joints, pose, command count."""
    emit(env, status_data(env), render_status)
