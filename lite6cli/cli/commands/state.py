"""`lite6 state` / `lite6 state set ready|pause|stop`."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.output import emit, emit_code
from ...protocol import codes
from ..options import check_option, json_option, showing_group

SET_NAMES = {"ready": 0, "pause": 3, "stop": 4, "decelerate": 6}


@showing_group("  lite6 state\n  lite6 state set pause\n  lite6 state set ready")
def command(env: Environment) -> None:
    """Show the motion state; `state set NAME` changes it."""
    state = env.arm().state()
    c = codes.STATES.get(state, codes.STATES[4])
    emit_code(env, "state", state, c.name, c.meaning)


@command.command("set", epilog="\b\nExamples:\n  lite6 state set pause\n  lite6 state set ready")
@click.argument("name", type=click.Choice(tuple(SET_NAMES)))
@check_option
@json_option
@click.pass_obj
def set_state(env: Environment, name: str, check: bool) -> None:
    """Set the state: ready (start/resume), pause (keep the queue), stop (clear it), decelerate."""
    if check:  # decelerate ends in stopped, as stop does
        from ...app.converge import emit_check

        state = env.arm().state() if not env.dry_run else -1
        want = 4 if SET_NAMES[name] == 6 else SET_NAMES[name]
        if want == 0 and state in (1, 2):  # moving or standby: already ready for motion
            state = 0
        now = codes.STATES[state].name if state in codes.STATES else "?"
        want_name = codes.STATES[want].name
        return emit_check(env, "state", now, want_name)
    arm = env.arm()
    if SET_NAMES[name] == 4:
        confirmed = arm.stop()
        state = arm.state()
    else:
        arm.set_state(SET_NAMES[name])
        state, confirmed = arm.state(), True
    emit(env, {"requested": name, "state": state, "name": codes.STATES.get(state, codes.STATES[4]).name,
               "confirmed": confirmed},
         lambda e, d: e.stdout.write(f"state {d['state']} {d['name']}\n"))
