"""`lite6 enable` / `lite6 disable`: motors on (and ready) or off."""

from __future__ import annotations

from collections.abc import Callable

import click

from ...app.env import Environment
from ...app.output import emit
from ..options import json_option


def _one_joint_or_all(epilog: str) -> Callable[[Callable[..., None]], click.Command]:
    def make(fn: Callable[..., None]) -> click.Command:
        option = click.option("--joint", type=click.IntRange(1, 6), help="Only this joint (1-6); default all.")
        return click.command(name=fn.__name__, epilog=epilog)(option(json_option(click.pass_obj(fn))))
    return make


@_one_joint_or_all("\b\nExamples:\n  lite6 enable          # all joints, then state ready\n"
                   "  lite6 enable --joint 3")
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


@_one_joint_or_all("\b\nExample:\n  lite6 disable   # all joints: the arm is held by its brakes")
def disable(env: Environment, joint: int | None) -> None:
    """Disable the motors (all joints, or one)."""
    arm = env.arm()
    arm.enable(False, servo=joint or 8)
    emit(env, {"disabled": joint or "all"},
         lambda e, d: e.stdout.write(f"motors disabled ({d['disabled']})\n"))
