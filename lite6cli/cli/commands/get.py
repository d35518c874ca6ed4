"""`lite6 get WHAT`: read one value from the controller (registers or the rich report)."""

from __future__ import annotations

import click

from ...app.env import Environment
from ..options import json_option
from ..reads import READERS, show_joints, show_value

HELP = "\b\n" + "\n".join(f"  {k:<22} {v[0]}" for k, v in READERS.items())


@click.command(epilog="\b\nExamples:\n  lite6 get position\n  lite6 --json get joints\n"
               "  lite6 get joints --real          # the measured joint positions\n"
               "  lite6 get joints --joint 3       # J3 only\n\n" + HELP)
@click.argument("what", type=click.Choice(tuple(READERS)), metavar="WHAT")
@click.option("--real", is_flag=True,
              help="joints: the measured positions (the SDK's get_servo_angle(is_real=True): GET_JOINT_POS "
                   "with num 1) rather than the plain read.")
@click.option("--joint", type=click.IntRange(1, 6), metavar="N",
              help="joints: show joint N (1-6) only (the SDK's get_servo_angle(servo_id=N)).")
@json_option
@click.pass_obj
def command(env: Environment, what: str, real: bool, joint: int | None) -> None:
    """Read a value: position, joints, tcp-offset, tcp-load, reduced-state, ... (see below)."""
    if what != "joints" and (real or joint is not None):
        raise click.UsageError(f"--real and --joint are for `get joints`, not `get {what}` (nothing was sent)")
    if what == "joints":
        show_joints(env, real, joint)
    else:
        show_value(env, what)
