"""`lite6 report [--stream develop|normal|rich] [--count N]`: decoded reports (JSON lines with --json)."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.output import format_value, to_json
from ...app.reportlog import Stamper, wall_text
from ...app.values import blank_non_finite, joints_from_wire, pose_from_wire
from ...protocol.reports import STREAMS, decode_report
from ..options import json_option

WIRE_UNITS = "wire (mm, rad)"  # --all-fields: the report as the controller sends it


@click.command(epilog="\b\nExamples:\n  lite6 report --count 3\n  lite6 --json report --stream develop --count 100 > log.jsonl")
@click.option("--stream", type=click.Choice(STREAMS), default="rich", show_default=True)
@click.option("--count", type=click.IntRange(min=1), default=1, show_default=True,
              help="How many reports (0 is not allowed; Ctrl-C ends a long run).")
@click.option("--all-fields", is_flag=True,
              help="Every field of the report, in wire units (mm, rad) as sent, each with the time it arrived.")
@json_option
@click.pass_obj
def command(env: Environment, stream: str, count: int, all_fields: bool) -> None:
    """Read decoded reports from a report stream.

    Each report carries `t`, monotonic seconds since the first report
    arrived, and `wall`, the wall-clock time it arrived (ISO 8601).
    `lite6 log` writes the same to a CSV or JSON-lines file. The summary is in
    the command's units (degrees unless --radians); --all-fields shows every
    field in wire units (mm, rad), as the controller sends them.
    """
    arm = env.arm()
    stamp = Stamper()
    if all_fields and not env.json:
        env.info("every field in wire units (mm, rad, as the controller sends them); t, wall: when it arrived")
    warned: set[str] = set()
    try:
        for frame in arm.reports(stream, count):
            t, wall = stamp()
            rep = decode_report(frame)
            data = {"t": round(t, 6), "wall": wall_text(wall), **({"units": WIRE_UNITS} if all_fields else {})}
            data.update(rep.as_dict() if all_fields else {
                "stream": rep.stream, "state": rep.state, "mode": rep.mode, "cmdnum": rep.cmdnum,
                "joints": [round(v, 6) for v in joints_from_wire(env.units, rep.joints[:6])],
                "pose": [round(v, 6) for v in pose_from_wire(env.units, rep.pose)],
                "error_code": rep.error_code, "warn_code": rep.warn_code})
            bad = [k for k in blank_non_finite(data) if k not in warned]
            if bad:  # once per field: a stream of them must not flood stderr
                warned.update(bad)
                env.warn(f"the report holds values that are not finite numbers in {', '.join(bad)}: "
                         "shown as missing (-, null in JSON)")
            if env.json:
                env.stdout.write(to_json(data) + "\n")  # one document per line for streams
            else:
                env.stdout.write("  ".join(f"{k}={_text(v)}" for k, v in data.items()) + "\n")
            env.stdout.flush()
    except KeyboardInterrupt:
        env.info("interrupted")  # reading reports moves nothing: there is no stop to send


def _text(value: object) -> str:
    """A field for people: numbers rounded, a missing value as `-`."""
    if value is None:
        return "-"
    if isinstance(value, list):
        return ", ".join("-" if x is None else format_value(round(x, 3)) for x in value)
    return format_value(value)
