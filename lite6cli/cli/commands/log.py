"""`lite6 log FILE`: record the report stream to CSV or JSON lines (app/reportlog.py)."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.reportlog import FIELDS, Recording, parse_fields
from ...protocol.reports import STREAMS
from ..options import number

FIELD_LIST = ", ".join(FIELDS)


@click.command(epilog="\b\nExamples:\n  lite6 log arm.csv --duration 1\n"
               "  lite6 log arm.csv --fields joints,pose,tcp_speed,io --rate 5 --duration 2\n"
               "  lite6 log - --format jsonl --duration 0.1 | head -3\n"
               "  lite6 plot arm.csv -o arm.png")
@click.argument("file", type=click.Path(dir_okay=False, allow_dash=True), metavar="FILE")
@click.option("--fields", "fields_text", metavar="LIST",
              help=f"Comma-separated fields (default state,joints,pose; `all`): {FIELD_LIST}.")
@click.option("--stream", type=click.Choice(STREAMS), default=None,
              help="The report stream (default: the fastest that carries the fields; develop is 100 Hz).")
@click.option("--rate", type=number(0, 1000, min_open=True), default=None, metavar="HZ",
              help="Down-sample to about HZ rows per second (default: every report).")
@click.option("--duration", type=number(0, 30 * 86400, min_open=True), default=None, metavar="SECONDS",
              help="Stop after SECONDS (default: until Ctrl-C or SIGTERM).")
@click.option("--format", "fmt", type=click.Choice(("csv", "jsonl")), default=None,
              help="File format (default: from the name, .jsonl/.ndjson is JSON lines, else CSV).")
@click.pass_obj
def command(env: Environment, file: str, fields_text: str | None, stream: str | None, rate: float | None,
            duration: float | None, fmt: str | None) -> None:
    """Record the report stream to FILE (`-`: stdout), a row per report.

    CSV has a header naming each column's unit (`j1 [deg]`), then a row per
    report with `t` (monotonic seconds since the log began) and `wall` (the
    wall-clock time, ISO 8601); JSON lines start with a line of units. Ctrl-C
    or SIGTERM end the log on a complete row. It moves nothing, so it can run
    beside `lite6 run` or the shell in another terminal (or `lite6 run --log`).
    On stderr: the rows written and the rate achieved.
    """
    recording = Recording(file, parse_fields(fields_text), env.units, fmt, stream, rate)
    arm = env.arm()
    out = recording.open(env.stdout)
    try:
        writer = recording.run(arm.reports(recording.stream), out, duration)
    finally:
        if out is not env.stdout:
            out.close()
    env.stderr.write(writer.summary("stdout" if file == "-" else file) + "\n")
