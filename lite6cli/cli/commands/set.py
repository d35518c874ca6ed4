"""`lite6 set WHAT VALUE...`: change a setting, validated before sending (the table: app/settings.py)."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.output import emit
from ...app.settings import SETTINGS
from ...errors import BadInput
from ..options import NUMBER, NUMBERS, confirm, json_option

# one line per setting, kept as written: "\b" must open its paragraph for Click not to reflow it
HELP = "\b\nSettings:\n" + "\n".join(f"  {k} {s.metavar}\n      {s.help}" for k, s in SETTINGS.items())


@click.command(context_settings=NUMBERS,
               epilog="\b\nExamples:\n  lite6 set tcp-offset 0 0 60 0 0 0\n  lite6 set tcp-load 0.3 0 0 30\n"
                      "  lite6 set collision-sensitivity 3\n  lite6 set fence on\n"
                      "  lite6 set mount --tilt 90 --rotation 0   # on a wall\n  lite6 set mount 0 0\n"
                      "  lite6 set cmd-mat-history 5\n  lite6 set tgpio-monitor on 50\n"
                      "  lite6 set dh default --yes   # the arm's own DH parameters again\n\n" + HELP)
@click.argument("what", type=click.Choice(tuple(SETTINGS)), metavar="WHAT")
@click.argument("values", nargs=-1, metavar="VALUE...")
@click.option("--tilt", type=NUMBER, metavar="DEG", help="mount: the base's tilt from the floor.")
@click.option("--rotation", type=NUMBER, metavar="DEG", help="mount: the base's turn about the vertical.")
@click.option("--yes", "-y", is_flag=True, help="dh: do not ask (required without a terminal).")
@json_option
@click.pass_obj
def command(env: Environment, what: str, values: tuple[str, ...], tilt: float | None,
            rotation: float | None, yes: bool) -> None:
    """Change a setting (see the list below); values are checked before anything is sent."""
    if tilt is not None or rotation is not None:
        if what != "mount" or values:
            raise BadInput("--tilt and --rotation are `set mount`'s, instead of its two values")
        values = (repr(float(tilt or 0.0)), repr(float(rotation or 0.0)))
    setting = SETTINGS[what]
    register, params = setting.build(env.units, values)
    if setting.confirm:
        confirm(env, yes, setting.confirm, "Send them?")
    arm = env.arm()
    arm.call(register, params)
    if setting.resets:
        arm.call("set_state", {"state": 0})
    emit(env, {"set": what, "values": list(values), "register": register},
         lambda e, d: e.stdout.write(f"{what} set to {' '.join(values)}\n"))
