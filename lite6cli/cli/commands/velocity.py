"""`lite6 velocity joint|line|stop`: velocity control (modes 4 and 5)."""

from __future__ import annotations

import click

from ...app import velocity as V
from ...app.env import Environment
from ...app.output import emit
from ..options import NUMBER, NUMBERS, json_option, number

DURATION = click.option("--duration", type=number(min=0.001, max=V.MAX_DURATION), default=None,
                        help="Stop by itself after this many seconds (default: until `velocity stop`).")


@click.group(epilog="\b\nExamples:\n  lite6 mode set joint-velocity\n  lite6 velocity joint 10 0 0 0 0 0 --duration 2\n"
             "  lite6 mode set cartesian-velocity\n  lite6 velocity line 20 0 0 0 0 0 --duration 1")
def command() -> None:
    """Velocity control: joint speeds (mode 4) or TCP velocity (mode 5)."""


@command.command(context_settings=NUMBERS,
                 epilog="\b\nExample:\n"
                 "  lite6 velocity joint 10 0 0 0 0 0 --duration 2   # after `lite6 mode set joint-velocity`\n"
                 "  lite6 velocity joint 10 -5 0 0 0 0 --unsync --duration 1")
@click.argument("speeds", nargs=6, type=NUMBER, metavar="V1 V2 V3 V4 V5 V6")
@click.option("--unsync", is_flag=True,
              help="Each joint accelerates and decelerates on its own (the SDK's is_sync=False).")
@DURATION
@json_option
@click.pass_obj
def joint(env: Environment, speeds, unsync, duration) -> None:
    """Joint speeds in deg/s (rad/s with --radians), all joints in sync unless --unsync."""
    register, params = V.joint(env.units, speeds, duration, sync=not unsync)  # checked before connecting
    env.arm().move(register, params)
    emit(env, {"speeds": list(speeds), "sync": not unsync, "duration": duration},
         lambda e, d: e.stdout.write("joint velocity set" + ("" if d["sync"] else " (joints unsynchronised)") + "\n"))


@command.command(context_settings=NUMBERS,
                 epilog="\b\nExamples:\n  lite6 velocity line 20 0 0 0 0 0 --duration 1\n"
                 "  lite6 velocity line 0 0 10 0 0 0 --tool --duration 1")
@click.argument("speeds", nargs=6, type=NUMBER, metavar="VX VY VZ WX WY WZ")
@click.option("--tool", is_flag=True, help="In the tool frame.")
@DURATION
@json_option
@click.pass_obj
def line(env: Environment, speeds, tool, duration) -> None:
    """TCP velocity: mm/s and deg/s (rad/s with --radians)."""
    register, params = V.cartesian(env.units, speeds, tool, duration)  # checked before connecting
    env.arm().move(register, params)
    emit(env, {"speeds": list(speeds), "duration": duration}, lambda e, d: e.stdout.write("TCP velocity set\n"))


@command.command(epilog="\b\nExample:\n  lite6 velocity line 20 0 0 0 0 0 && lite6 velocity stop")
@json_option
@click.pass_obj
def stop(env: Environment) -> None:
    """Zero velocity (the mode stays)."""
    arm = env.arm()
    arm.move(*V.zero(arm.mode()))
    emit(env, {"stopped": True}, lambda e, d: e.stdout.write("velocity zero\n"))


