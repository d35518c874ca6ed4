"""`lite6 servo joint|line|line-aa|stream`: servo mode (1) targets, one at a time or from a CSV."""

from __future__ import annotations

from pathlib import Path

import click

from ...app import values as A
from ...app.env import Environment
from ...app.output import emit
from ...app.servocsv import parse_targets
from ...app.waiting import stop_after_interrupt
from ...client.streaming import Pacer, stream_targets
from ...errors import BadInput
from ..options import NUMBER, NUMBERS, json_option, number


@click.group(epilog="\b\nExamples:\n  lite6 mode set servo\n  lite6 servo joint 10 0 20 0 20 0\n"
             "  lite6 servo stream path.csv --rate 250")
def command() -> None:
    """Servo mode: the arm follows each target at once (set `lite6 mode set servo` first)."""


@command.command(context_settings=NUMBERS, epilog="\b\nExample:\n  lite6 servo joint 10 0 20 0 20 0   # after `lite6 mode set servo`")
@click.argument("joints", nargs=6, type=NUMBER, metavar="J1 J2 J3 J4 J5 J6")
@json_option
@click.pass_obj
def joint(env: Environment, joints) -> None:
    """One joint target (MOVE_SERVOJ)."""
    q = A.joints_to_wire(env.units, joints)
    env.arm().move("move_servoj", {"joints": (*q, 0.0), "speed": 0.0, "acc": 0.0, "mvtime": 0.0})
    emit(env, {"target": list(joints)}, lambda e, d: e.stdout.write("target sent\n"))


@command.command(context_settings=NUMBERS, epilog="\b\nExample:\n  lite6 servo line 0 0 5 0 0 0 --tool   # 5 mm along the tool's Z")
@click.argument("pose", nargs=6, type=NUMBER, metavar="X Y Z ROLL PITCH YAW")
@click.option("--tool", is_flag=True, help="The target is relative to the tool frame.")
@json_option
@click.pass_obj
def line(env: Environment, pose, tool) -> None:
    """One Cartesian target (MOVE_SERVO_CART)."""
    p = A.pose_to_wire(env.units, pose, absolute=not tool)
    env.arm().move("move_servo_cart", {"pose": tuple(p), "speed": 0.0, "acc": 0.0, "coord": 1.0 if tool else 0.0})
    emit(env, {"target": list(pose)}, lambda e, d: e.stdout.write("target sent\n"))


@command.command("line-aa", context_settings=NUMBERS,
                 epilog="\b\nExample:\n  lite6 servo line-aa 0 0 -5 0 0 0 --relative   # 5 mm down from here")
@click.argument("pose", nargs=6, type=NUMBER, metavar="X Y Z RX RY RZ")
@click.option("--tool", is_flag=True, help="In the tool frame.")
@click.option("--relative", is_flag=True, help="Relative to the current pose.")
@json_option
@click.pass_obj
def line_aa(env: Environment, pose, tool, relative) -> None:
    """One Cartesian target with axis-angle orientation (MOVE_SERVO_CART_AA)."""
    p = A.pose_to_wire(env.units, pose, absolute=not (tool or relative), axis_angle=True)
    env.arm().move("move_servo_cart_aa", {"pose_aa": tuple(p), "speed": 0.0, "acc": 0.0,
                                          "tool_coord": 1 if tool else 0, "relative": 1 if relative else 0})
    emit(env, {"target": list(pose)}, lambda e, d: e.stdout.write("target sent\n"))


def read_targets(env: Environment, path: Path) -> tuple[str, list[list[float]]]:
    """A CSV of targets (app/servocsv.py), every row checked."""
    try:
        text = path.read_text()
    except OSError as exc:
        raise BadInput(f"cannot read {path}: {exc.strerror}") from None
    return parse_targets(text, str(path), env.units)


@command.command(epilog="\b\nThe CSV has six columns: j1..j6 (header optional) or x,y,z,roll,pitch,yaw\n"
                 "(header 'x,...' required). Every row is checked before the first is sent.\n\n"
                 "Example:\n  lite6 servo stream wave.csv --rate 250")
@click.argument("file", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--rate", type=number(1, 1000), default=100.0, show_default=True, help="Targets per second.")
@json_option
@click.pass_obj
def stream(env: Environment, file: Path, rate: float) -> None:
    """Stream targets from a CSV at a steady rate, with a live rate and jitter readout."""
    kind, targets = read_targets(env, file)
    arm = env.arm()
    every = max(1, int(rate / 4))

    def show(i: int, pacer: Pacer) -> None:
        if env.stderr_isatty and not env.json and i and i % every == 0:
            env.stderr.write(f"\r  {i}/{len(targets)} targets, {pacer.stats()['rate_achieved']:7.1f} Hz   ")
            env.stderr.flush()

    try:
        pacer = stream_targets(arm, kind, targets, rate, show)
    except KeyboardInterrupt as exc:
        stop_after_interrupt(env, arm, exc)
    if env.stderr_isatty and not env.json:
        env.stderr.write("\r" + " " * 50 + "\r")
    data = {"targets": len(targets), "kind": kind, "rate_requested": rate, **pacer.stats()}
    emit(env, data, lambda e, d: e.stdout.write(
        f"streamed {d['targets']} {kind} targets at {d['rate_achieved']:.1f} Hz "
        f"(asked {rate:g}); p99 period jitter {d['jitter_p99_ms']:.3f} ms\n"))
