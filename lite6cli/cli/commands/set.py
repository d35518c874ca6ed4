"""`lite6 set WHAT VALUE...`: change a setting, validated before sending (the table: app/settings.py)."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.output import emit
from ...app.settings import SETTINGS
from ..options import NUMBERS, json_option

# one line per setting, kept as written: "\b" must open its paragraph for Click not to reflow it
HELP = "\b\nSettings:\n" + "\n".join(f"  {k} {s.metavar}\n      {s.help}" for k, s in SETTINGS.items())


@click.command(context_settings=NUMBERS,
               epilog="\b\nExamples:\n  lite6 set tcp-offset 0 0 60 0 0 0\n  lite6 set tcp-load 0.3 0 0 30\n"
                      "  lite6 set collision-sensitivity 3\n  lite6 set fence on\n\n" + HELP)
@click.argument("what", type=click.Choice(tuple(SETTINGS)), metavar="WHAT")
@click.argument("values", nargs=-1, metavar="VALUE...")
@json_option
@click.pass_obj
def command(env: Environment, what: str, values: tuple[str, ...]) -> None:
    """Change a setting (see the list below); values are checked before anything is sent."""
    setting = SETTINGS[what]
    register, params = setting.build(env.units, values)
    arm = env.arm()
    arm.call(register, params)
    if setting.resets:
        arm.call("set_state", {"state": 0})
    emit(env, {"set": what, "values": list(values), "register": register},
         lambda e, d: e.stdout.write(f"{what} set to {' '.join(values)}\n"))
