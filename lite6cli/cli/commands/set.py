"""`lite6 set WHAT VALUE...`: change a setting, validated before sending (the table: app/settings.py)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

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
    setting = SETTINGS[what]
    register, params = setting.build(env.units, values)
    before = None if env.dry_run else _current(env, what)  # read first: write only what differs
    changed = before is None or not _same(before, values)
    if check and before is None and not env.dry_run:
        raise BadInput(f"set {what} --check: lite6 cannot read {what} back to compare (nothing was sent)")
    if setting.confirm and changed and not check:
        confirm(env, yes, setting.confirm, "Send them?")
    arm = env.arm()
    if changed and not check:
        arm.call(register, params)
        if setting.resets:
            arm.call("set_state", {"state": 0})
    data = {"set": what, "values": list(values), "register": register, "changed": changed,
            **({"check": True} if check else {}), **({"before": before} if diff or check else {})}

    def human(e: Environment, d: dict) -> None:
        verb = ("would change" if changed else "already") if check else ("set to" if changed else "already")
        e.stdout.write(f"{what} {verb} {' '.join(values)}" + ("" if changed or check else " (nothing sent)") + "\n")
        if diff and before is not None:
            e.stdout.write(f"- {before}\n+ {' '.join(values)}\n")

    emit(env, data, human)


# the settings `lite6 get` reads back, as numbers in the order `set` takes them (docs/AUTOMATION.md §4)
READBACK: dict[str, Callable[[Any], list]] = {
    "tcp-offset": list, "world-offset": list, "gravity": list,
    "tcp-load": lambda v: [v["mass"], *v["center"]],
    "mount": lambda v: [v["tilt"], v["rotation"]],
    "self-collision": lambda v: [v["on"]],
    **{k: lambda v: [v] for k in ("collision-sensitivity", "teach-sensitivity", "cmd-mat-history",
                                  "fdb-mat-history", "approx-motion", "reduced-mode", "simulation")},
}


def _current(env: Environment, what: str) -> list[float] | None:
    """The setting's value on the arm now, or None when lite6 cannot read it back."""
    if what not in READBACK:
        return None
    from ...errors import Lite6Error
    from ..reads import READERS

    try:
        return [float(x) for x in READBACK[what](READERS[what][1](env))]
    except Lite6Error:  # e.g. a controller without the report stream it is read from: write it
        return None


def _same(before: list[float], values: tuple[str, ...]) -> bool:
    """Whether the typed values are what the arm has (float32 on the wire: a small tolerance)."""
    from ...app.settings import ON_OFF, same_values

    try:
        typed = [float(ON_OFF[v.lower()]) if v.lower() in ON_OFF else float(v) for v in values]
    except ValueError:
        return False
    return same_values(before, typed)
