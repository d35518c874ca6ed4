"""`lite6 enable` / `lite6 disable`: motors on (and ready) or off."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.output import emit
from ..options import json_option

JOINT = click.IntRange(1, 6)


@click.command(epilog="\b\nExamples:\n  lite6 enable          # all joints, then state ready\n"
               "  lite6 enable --joint 3")
@click.option("--joint", type=JOINT, help="Only this joint (1-6); default all.")
@json_option
@click.pass_obj
def command(env: Environment, joint: int | None) -> None:
    """Enable the motors and set state ready (0), so the arm accepts motion."""
    arm = env.arm()
    arm.enable(True, servo=joint or 8)
    if arm.dry_run:
        emit(env, {"enabled": joint or "all", "dry_run": True},
             lambda e, d: e.stdout.write(f"dry run: the frames above would enable the motors ({d['enabled']}) "
                                         "and set state ready; nothing was sent\n"))
        return
    emit(env, {"enabled": joint or "all", "state": arm.state()},
         lambda e, d: e.stdout.write(f"motors enabled ({d['enabled']}); state {d['state']}\n"))


@click.command(epilog="\b\nExample:\n  lite6 disable   # all joints: the arm is held by its brakes")
@click.option("--joint", type=JOINT, help="Only this joint (1-6); default all.")
@json_option
@click.pass_obj
def disable(env: Environment, joint: int | None) -> None:
    """Disable the motors (all joints, or one)."""
    arm = env.arm()
    arm.enable(False, servo=joint or 8)
    emit(env, {"disabled": joint or "all"},
         lambda e, d: e.stdout.write(f"motors disabled ({d['disabled']})\n"))
