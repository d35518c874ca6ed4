"""`lite6 sim input|object|guide|script`: a simulator's sensors and hands, for rehearsals.

Each command is one request on the simulator's admin channel (`app/simadmin.py`'s `admin_call`); the
checks and the schedule file are in app/siminputs.py.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from ...app import siminputs as S
from ...app.env import Environment
from ...app.output import emit
from ...app.simadmin import admin_call
from ..options import NUMBER, NUMBERS, json_option, number

LEVEL = click.IntRange(0, 1)
PIN = click.IntRange(0, 15)  # the full check (which pins exist) is S.digital / S.analog
IO = click.Choice(("controller", "tool"))

target_option = click.option(
    "--target", default=None,
    help="sim, sim://NAME or tcp://HOST:PORT of a running `lite6 sim serve` (default: the command's target).")
after_option = click.option(
    "--after", type=number(0, S.MAX_AFTER), default=None, metavar="SECONDS",
    help="Do it SECONDS later on the simulator's own clock (simulated seconds; needs a running simulator).")


def _send(env: Environment, target: str | None, request: dict[str, Any], verb: str, what: str,
          after: float | None = None) -> None:
    reply = admin_call(env, target, S.timed(request, after), verb)
    data: dict[str, Any] = {"done": what, "after": after, "sim_time": reply.get("now")}
    if "at" in reply:
        data["at"] = reply["at"]

    def human(e: Environment, d: dict[str, Any]) -> None:
        when = f" in {d['after']:g} s (simulated)" if d["after"] is not None else ""
        e.stdout.write(f"{d['done']}{when}\n")

    emit(env, data, human)


@click.group("input", epilog="\b\nExamples:\n  lite6 sim input controller 2 1\n  lite6 sim input tool 1 0\n"
             "  lite6 sim input analog controller 0 4.5\n"
             "  lite6 sim input controller 2 1 --after 3 --target tcp://127.0.0.1:10502")
def input_group() -> None:
    """Set a simulated input: a controller or tool digital input, or an analog input in volts."""


def _digital_input(io: str, example: str, help_text: str, names_pin) -> click.Command:
    """`sim input controller|tool PIN LEVEL`: one shape, two IO groups."""

    @input_group.command(io, help=help_text, epilog=f"\b\nExample:\n  {example}")
    @click.argument("pin", type=PIN)
    @click.argument("level", type=LEVEL)
    @after_option
    @target_option
    @json_option
    @click.pass_obj
    def set_input(env: Environment, pin: int, level: int, after: float | None, target: str | None) -> None:
        _send(env, target, S.digital(io, pin, level), "sim input", f"{names_pin(pin)} = {level}", after)

    return set_input


input_controller = _digital_input(
    "controller", "lite6 sim input controller 2 1   # CI2 reads 1",
    "Set controller digital input PIN (0-7 CI0-CI7, 8-15 DI0-DI7) to LEVEL.", lambda pin: f"controller input {pin}")
input_tool = _digital_input(
    "tool", "lite6 sim input tool 1 1   # TI1 reads 1",
    "Set tool digital input TI<PIN> (0-2) to LEVEL (TI0 also reads the vacuum sensor).",
    lambda pin: f"tool input TI{pin}")


@input_group.command("analog", epilog="\b\nExamples:\n  lite6 sim input analog controller 0 4.5   # AI0, 0-10 V\n"
                     "  lite6 sim input analog tool 1 1.2   # tool AI1, 0-3.3 V")
@click.argument("io", type=IO)
@click.argument("pin", type=click.IntRange(0, 1))
@click.argument("volts", type=number(-1000, 1000))
@after_option
@target_option
@json_option
@click.pass_obj
def input_analog(env: Environment, io: str, pin: int, volts: float, after: float | None,
                 target: str | None) -> None:
    """Set analog input PIN of the controller (0-10 V) or the tool (0-3.3 V) to VOLTS."""
    _send(env, target, S.analog(io, pin, volts), "sim input", f"{io} analog input {pin} = {volts:g} V", after)


@click.command("object", epilog="\b\nExamples:\n  lite6 sim object on    # vacuum on: TI0 reads 1\n"
               "  lite6 sim object off --after 5 --target tcp://127.0.0.1:10502")
@click.argument("state", type=click.Choice(("on", "off")))
@after_option
@target_option
@json_option
@click.pass_obj
def object_command(env: Environment, state: str, after: float | None, target: str | None) -> None:
    """Put an object under the vacuum cup / between the gripper fingers (on), or take it away (off)."""
    _send(env, target, S.obj(state == "on"), "sim object", f"object {state}", after)


@click.group("guide", epilog="\b\nExamples:\n  lite6 mode set teach\n  lite6 sim guide joint 10 0 20 0 20 0\n"
             "  lite6 sim guide pose 250 0 200 180 0 0")
def guide_group() -> None:
    """Hand-guide the arm in teach mode: move it as a hand would (refused in other modes)."""


def _guide(kind: str, metavar: str, example: str, help_text: str, request) -> click.Command:
    """`sim guide joint|pose SIX NUMBERS`: one shape, two ways to say where the hand takes the arm."""

    @guide_group.command(kind, context_settings=NUMBERS, help=help_text,
                         epilog=f"\b\nExample:\n  lite6 sim guide {kind} {example}")
    @click.argument("values", nargs=6, type=NUMBER, metavar=metavar)
    @after_option
    @target_option
    @json_option
    @click.pass_obj
    def guide(env: Environment, values, after: float | None, target: str | None) -> None:
        _send(env, target, request(env.units, list(values)), "sim guide", "guided", after)

    return guide


guide_joint = _guide("joint", "J1 J2 J3 J4 J5 J6", "10 0 20 0 20 0",
                     "Take the arm to these joint angles by hand (deg unless --radians).", S.guide_joints)
guide_pose = _guide("pose", "X Y Z ROLL PITCH YAW", "250 0 200 180 0 0",
                    "Take the TCP to this pose by hand (mm; deg unless --radians; the frame the arm reports).",
                    S.guide_pose)


@click.command("script", epilog="\b\nExample:\n  lite6 sim script recipes/rehearsal/wait_for_part.inputs.yaml --target tcp://127.0.0.1:10502")
@click.argument("file", type=click.Path(dir_okay=False, path_type=Path))
@target_option
@json_option
@click.pass_obj
def script(env: Environment, file: Path, target: str | None) -> None:
    """Schedule timed inputs from a YAML file; the simulator plays them on its own clock."""
    items = S.read_script(str(file), env.units)
    reply = admin_call(env, target, {"script": items}, "sim script")
    data = {"scheduled": reply["scheduled"], "at": reply["at"], "sim_time": reply["now"]}
    emit(env, data, lambda e, d: e.stdout.write(
        f"{d['scheduled']} input{'s' if d['scheduled'] != 1 else ''} scheduled, the last in "
        f"{max(d['at']) - d['sim_time']:g} s (simulated)\n"))


COMMANDS = (input_group, object_command, guide_group, script)
