"""`lite6 decode HEX...`: decode captured frames offline, no arm needed."""

from __future__ import annotations

import math
from typing import Any

import click

from ...app.env import Environment
from ...app.output import emit, format_value, print_table
from ...errors import BadInput
from ...protocol.describe import KINDS, DecodedFrame, describe_bytes, parse_hex
from ...protocol.errors import CodecError
from ..options import json_option

EPILOG = """\b
Examples:
  lite6 decode 00 01 00 02 00 03 0B 08 01          # MOTION_EN request
  lite6 decode 0001000200040F000000 --as response  # GET_ERROR reply
  lite6 decode --json "$(cat capture.hex)"         # several frames in a row
"""


@click.command(epilog=EPILOG)
@click.argument("hex_bytes", metavar="HEX...", nargs=-1, required=True)
@click.option("--as", "as_", type=click.Choice(KINDS), help="Decode as this kind instead of guessing.")
@json_option
@click.pass_obj
def command(env: Environment, hex_bytes: tuple[str, ...], as_: str | None) -> None:
    """Decode captured frames (a request, a response or a report) into named fields with units.

    HEX may be split over several arguments and may hold several frames in a
    row; spaces, colons and 0x prefixes are ignored. Control frames are told
    apart from reports by their header; a frame that fits both a request and
    a response is shown as a request (use --as response).
    """
    try:
        frames = describe_bytes(parse_hex(" ".join(hex_bytes)), as_)
    except CodecError as exc:
        raise BadInput(f"cannot decode: {exc}") from None
    data: Any = [f.as_dict() for f in frames]
    emit(env, data[0] if len(data) == 1 else data, lambda e, _: _render(e, frames))


def _title(f: DecodedFrame) -> str:
    parts = [f.kind]
    if f.register is not None:
        parts.append(f"register {f.register} (0x{f.register:02X}) {f.name or '?'}")
    parts += [f"{k} {format_value(v) if not isinstance(v, list) else ','.join(v) or '-'}"
              for k, v in f.header.items()]
    if f.layout:
        parts.append(f"[layout: {f.layout}]")
    return "  ".join(parts)


def _degrees(value: Any, unit: str | None) -> str:
    """Degrees beside radian values, since people think in degrees."""
    if not unit or "rad" not in unit or isinstance(value, str):
        return ""
    values = value if isinstance(value, tuple) else (value,)
    units = unit.split(",")
    out = []
    for i, v in enumerate(values):
        u = units[i] if i < len(units) else units[-1]
        if u.startswith("rad") and isinstance(v, float) and math.isfinite(v):
            out.append(f"{math.degrees(v):.4g}°{u[3:]}")
    return ", ".join(out)


def _render(env: Environment, frames: list[DecodedFrame]) -> None:
    for i, f in enumerate(frames):
        if i:
            env.stdout.write("\n")
        rows = [(fd.name, fd.value, fd.unit or "", _degrees(fd.value, fd.unit)) for fd in f.fields]
        columns: tuple[str, ...] = ("field", "value", "unit", "degrees")
        if not any(r[3] for r in rows):
            columns, rows = columns[:3], [r[:3] for r in rows]
        if rows:
            print_table(env, columns, rows, title=_title(f))
        else:
            env.stdout.write(_title(f) + "\n  (no parameters)\n")
        for note in f.notes:
            env.stdout.write(f"note: {note}\n")
