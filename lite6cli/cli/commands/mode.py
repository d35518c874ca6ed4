"""`lite6 mode` / `lite6 mode set NAME`."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.output import emit, emit_code
from ...protocol import codes
from ..options import check_option, json_option, showing_group

SETTABLE = ("position", "servo", "teach", "joint-velocity", "cartesian-velocity", "joint-online",
            "cartesian-online")


@showing_group("  lite6 mode\n  lite6 mode set servo\n  lite6 mode set position")
def command(env: Environment) -> None:
    """Show the control mode; `mode set NAME` changes it (and sets state ready)."""
    mode = env.arm().mode()
    c = codes.MODES.get(mode)
    emit_code(env, "mode", mode, c.name if c else "?", c.meaning if c else "")


# SET_MODE's second byte, the SDK's detection_param: in teach mode, whether the controller keeps
# detecting motion (0, the default) or not (1); the SDK documents it for mode 2 only
DETECTION = {"on": 0, "off": 1}


@command.command("set", epilog="\b\nExamples:\n  lite6 mode set servo\n  lite6 mode set teach --detection-param off\n"
                 "  lite6 mode set position")
@click.argument("name", type=click.Choice(SETTABLE))
@click.option("--no-ready", is_flag=True, help="Leave the arm in state 5 (do not set state 0).")
@click.option("--detection-param", type=click.Choice(list(DETECTION)), default=None,
              help="Teach mode only: motion detection on (the default, the SDK's detection_param 0) or off (1).")
@check_option
@json_option
@click.pass_obj
def set_mode(env: Environment, name: str, no_ready: bool, detection_param: str | None, check: bool) -> None:
    """Change the control mode. It stops motion and clears the queue, like the controller does."""
    if detection_param is not None and name != "teach":
        raise click.UsageError("--detection-param applies to teach mode only (the SDK's set_mode(2, ...))")
    detection = DETECTION[detection_param or "on"]
    if check:
        from ...app.converge import emit_check

        now = codes.MODES.get(env.arm().mode()) if not env.dry_run else None
        return emit_check(env, "mode", now.name if now else "?", codes.MODES[codes.MODE_BY_NAME[name]].name)
    arm = env.arm()
    arm.set_mode(codes.MODE_BY_NAME[name], ready=not no_ready, detection=detection)
    emit(env, {"mode": codes.MODE_BY_NAME[name], "name": name, "detection_param": detection, "state": arm.state()},
         lambda e, d: e.stdout.write(f"mode {d['mode']} {d['name']}; state {d['state']}\n"))
