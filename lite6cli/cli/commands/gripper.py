"""`lite6 gripper open|close|stop|status` and `lite6 vacuum on|off|status` (tool outputs TO0/TO1;
the vacuum gripper also on TO3/TO4 with --hardware-version 2)."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.output import emit
from ...errors import BadInput, ControllerError
from ...protocol.toolio import GRIPPER_OUTPUTS, VACUUM_OUTPUTS, VACUUM_SENSOR, VACUUM_VERSIONS
from ..options import check_option, json_option, number


def _state(env: Environment) -> dict:
    io = env.arm().tool_io()
    return {"outputs": io["outputs"], "inputs": io["inputs"], "state": io["gripper"]}


@click.group(epilog="\b\nExamples:\n  lite6 gripper open\n  lite6 gripper close\n  lite6 gripper status")
def command() -> None:
    """The Lite 6 gripper, driven by the tool outputs TO0/TO1."""


@command.command("status", epilog="\b\nExample:\n  lite6 gripper status")
@json_option
@click.pass_obj
def gripper_status(env: Environment) -> None:
    """Open, closed or stopped (from the tool output levels)."""
    emit(env, _state(env), lambda e, d: e.stdout.write(f"gripper {d['state']} (TO0={d['outputs'][0]}, "
                                                       f"TO1={d['outputs'][1]})\n"))


def _check(env: Environment, what: str, action: str, pins: tuple[int, int] = (0, 1)) -> None:
    """--check: the two tool outputs now (TO0/TO1, or the vacuum's) against the ones this would
    set; nothing written."""
    from ...app.converge import emit_check

    def levels(values) -> dict:
        return {f"TO{p}": v for p, v in zip(pins, values)}

    now = None if env.dry_run else levels([env.arm().tool_outputs()[p] for p in pins])
    emit_check(env, what, now, levels(GRIPPER_OUTPUTS[action]))


def _action(name: str, doc: str):
    @command.command(name, help=doc, epilog=f"\b\nExamples:\n  lite6 gripper {name}\n  lite6 gripper {name} --now\n"
                     f"  lite6 gripper {name} --check   # would it change? nothing sent")
    @click.option("--now", is_flag=True, help="Switch at once, even mid-move (the SDK's sync=False, fw >= 2.4.101).")
    @check_option
    @json_option
    @click.pass_obj
    def run(env: Environment, now: bool, check: bool) -> None:
        if check:
            return _check(env, f"gripper {name}", name)
        env.arm().gripper(name, now=now)
        emit(env, {"gripper": name, "now": now, **_state(env)},
             lambda e, d: e.stdout.write(f"gripper {name}: {d['state']}\n"))

    return run


_action("open", "Open the gripper (TO0 on, TO1 off; queued after motion).")
_action("close", "Close the gripper (TO0 off, TO1 on; queued after motion).")
_action("stop", "Stop the gripper (both outputs off).")


def _hardware_version(fn):
    return click.option("--hardware-version", "hardware_version", type=click.IntRange(min(VACUUM_VERSIONS),
                        max(VACUUM_VERSIONS)), default=1, show_default=True, metavar="1|2",
                        help="The vacuum gripper's wiring (the SDK's hardware_version): 1 plugged in "
                        "(TO0/TO1, sensor TI0), 2 on the contact pins (TO3/TO4, sensor TI3).")(fn)


@click.group(epilog="\b\nExamples:\n  lite6 vacuum on --wait\n  lite6 vacuum off\n  lite6 vacuum status\n"
             "  lite6 vacuum off --delay 0.5   # release half a second from now\n  lite6 vacuum on --now\n"
             "  lite6 vacuum on --hardware-version 2   # the contact-pin vacuum gripper: TO3/TO4, TI3")
def vacuum() -> None:
    """The Lite 6 vacuum gripper, driven by TO0/TO1 (the object sensor TI0), or TO3/TO4 (TI3) with
    --hardware-version 2."""


@vacuum.command("status", epilog="\b\nExamples:\n  lite6 vacuum status\n"
                "  lite6 vacuum status --hardware-version 2   # TO3/TO4 and TI3")
@_hardware_version
@json_option
@click.pass_obj
def vacuum_status(env: Environment, hardware_version: int) -> None:
    """Suction on or off, and whether an object is held (TI0; TI3 with --hardware-version 2).

    Reads as the SDK's get_vacuum_gripper: the tool outputs first, then the inputs; `outputs` in
    --json are the version's two (TO0/TO1, or TO3/TO4)."""
    data = {**env.arm().vacuum_state(hardware_version), "hardware_version": hardware_version}
    emit(env, data, lambda e, d: e.stdout.write(
        f"suction {'on' if d['suction'] else 'off'}, object {'held' if d['object_held'] else 'not held'}\n"))


def _vacuum(name: str, on: bool, examples: str):
    @vacuum.command(name, help=f"Suction {name}, after the queued motion unless --now or --delay; "
                    "--wait waits for the object sensor (TI0, or TI3 with --hardware-version 2).",
                    epilog="\b\nExamples:\n" + examples)
    @click.option("--wait", is_flag=True, help="Wait until the object sensor says the object is held (on) or "
                  "released (off): the SDK's wait=True.")
    @click.option("--wait-timeout", type=number(min=0.1), default=3.0, show_default=True,
                  help="Seconds to wait (after the delay): the SDK's timeout.")
    @click.option("--now", is_flag=True, help="Switch at once, even mid-move.")
    @click.option("--delay", type=number(min=0, max=3600), default=0.0, metavar="SECONDS",
                  help="Switch SECONDS from now, whatever the motion does (the delayed-IO register).")
    @_hardware_version
    @check_option
    @json_option
    @click.pass_obj
    def run(env: Environment, wait: bool, wait_timeout: float, now: bool, delay: float, hardware_version: int,
            check: bool) -> None:
        if now and delay:
            raise BadInput("--now and --delay contradict each other: choose one")
        if check:
            return _check(env, f"vacuum {name}", name, VACUUM_OUTPUTS[hardware_version])
        arm = env.arm()
        arm.vacuum(on, now=now, delay=delay, hardware_version=hardware_version)
        sensor = VACUUM_SENSOR[hardware_version]
        # as the SDK: a delayed switch gets its delay on top of the wait
        if wait and not arm.dry_run and not arm.wait_tool_input(sensor, 1 if on else 0, wait_timeout + delay):
            raise ControllerError(f"the object sensor (TI{sensor}) did not read {'held' if on else 'released'} "
                                  f"within {wait_timeout + delay:g} s", hint="check the suction cup and the object")
        emit(env, {"vacuum": name, "now": now, "delay": delay, "hardware_version": hardware_version},
             lambda e, d: e.stdout.write(f"vacuum {name}" + (f" in {delay:g} s" if delay else " now" if now else "")
                                         + "\n"))

    return run


_vacuum("on", True, "  lite6 vacuum on --wait   # until TI0 says the object is held\n  lite6 vacuum on --now\n"
        "  lite6 vacuum on --hardware-version 2 --check   # TO3/TO4 now and as it would set them; nothing sent")
_vacuum("off", False, "  lite6 vacuum off\n  lite6 vacuum off --delay 0.5   # release half a second from now\n"
        "  lite6 vacuum off --check   # would it change? nothing sent\n"
        "  lite6 vacuum off --hardware-version 2 --delay 0.5   # TO3 off, TO4 on, half a second from now")
