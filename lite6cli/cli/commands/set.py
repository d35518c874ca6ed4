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
@click.option("--check", is_flag=True, help="Read the arm and say whether this would change it; write nothing.")
@click.option("--diff", is_flag=True, help="Show the value before and after.")
@json_option
@click.pass_obj
def command(env: Environment, what: str, values: tuple[str, ...], tilt: float | None,
            rotation: float | None, yes: bool, check: bool, diff: bool) -> None:
    """Change a setting (see the list below); values are checked before anything is sent."""
    if tilt is not None or rotation is not None:
        if what != "mount" or values:
            raise BadInput("--tilt and --rotation are `set mount`'s, instead of its two values")
        values = (repr(float(tilt or 0.0)), repr(float(rotation or 0.0)))
    from ...app import converge

    setting = SETTINGS[what]
    # read first, write only what differs (app/converge.py, shared with `apply` and the API)
    reading = None if env.dry_run else converge.Reading(env.arm, env.units)
    change = converge.compare(reading, env.units, what, values, check)
    changed, before = change.changed, change.before
    if setting.confirm and changed and not check:
        confirm(env, yes, setting.confirm, "Send them?")
    if not check:
        converge.write(env.arm(), change)
    data = change.document(check, diff)

    def human(e: Environment, d: dict) -> None:
        verb = ("would change" if changed else "already") if check else ("set to" if changed else "already")
        e.stdout.write(f"{what} {verb} {' '.join(values)}" + ("" if changed or check else " (nothing sent)") + "\n")
        if diff and before is not None:
            e.stdout.write(f"- {converge.words(before)}\n+ {' '.join(values)}\n")

    emit(env, data, human)

