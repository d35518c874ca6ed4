"""`lite6 arms`: the inventory's arms with what each one answers, asked in parallel."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.output import emit, print_table
from ...errors import ConnectionFailed
from ..options import json_option


@click.command(epilog="\b\nExamples:\n  lite6 arms\n  lite6 -i lab.yaml arms @cell\n  lite6 --json arms")
@click.argument("patterns", nargs=-1, metavar="[@GROUP|NAME]...")
@json_option
@click.pass_obj
def command(env: Environment, patterns: tuple[str, ...]) -> None:
    """List the inventory's arms (all, or those of the groups and names given): target, whether it
    answers, its serial number (and whether it is the one the inventory expects), state, mode,
    error and warning. Exit 3 when an arm does not answer or is not the expected one."""
    from ...app.fanout import survey

    rows = survey(env, patterns)

    def human(e: Environment, data: list[dict]) -> None:
        print_table(e, ["name", "target", "reachable", "serial", "state", "mode", "error", "problem"],
                    [[r["name"], r["target"], "yes" if r["reachable"] else "no", r["serial"] or "-",
                      "-" if r["state"] is None else r["state"], "-" if r["mode"] is None else r["mode"],
                      "-" if r["error"] is None else r["error"], r["problem"] or ""] for r in data])

    emit(env, {"arms": rows} if env.json else rows, human if not env.json else lambda e, d: None)
    bad = [r["name"] for r in rows if r["problem"]]
    if bad and env.json:  # the document above says why: one document, then the exit code
        click.get_current_context().exit(ConnectionFailed.exit_code)
    if bad:
        raise ConnectionFailed(f"{len(bad)} of {len(rows)} arms did not answer as expected: {', '.join(bad)}",
                               hint="the table above says why")
