"""A CSV file of servo targets, read and checked whole before the first is sent (`lite6 servo
stream` and a recipe's `servo_stream:` step).

Six columns per row: joint angles (j1..j6, header optional) or a pose (x,y,z,roll,pitch,yaw,
header `x,...` required), in the units given. Every row is checked against the joint limits or
the workspace; a problem names the file and the row.
"""

from __future__ import annotations

import csv

from ..errors import BadInput
from . import values as A
from .values import Units


def parse_targets(text: str, source: str, units: Units) -> tuple[str, list[list[float]]]:
    """("joints" or "pose", the targets in wire units: rad, or mm and rad)."""
    rows = list(csv.reader(text.splitlines()))
    if not rows:
        raise BadInput(f"{source} is empty")
    header = [h.strip().lower() for h in rows[0]]
    kind = "pose" if header[:1] == ["x"] else "joints"
    if not header or header[0].replace(".", "").replace("-", "").isdigit():
        header, body = [], rows
    else:
        body = rows[1:]
    targets = []
    for n, row in enumerate(body, start=2 if header else 1):
        if not any(c.strip() for c in row):
            continue
        try:
            values = [float(c) for c in row[:6]]
        except ValueError:
            raise BadInput(f"{source}:{n}: not six numbers: {','.join(row)}") from None
        if len(values) != 6:
            raise BadInput(f"{source}:{n}: {len(values)} columns, 6 needed")
        try:
            targets.append(A.joints_to_wire(units, values) if kind == "joints" else A.pose_to_wire(units, values))
        except BadInput as exc:
            raise BadInput(f"{source}:{n}: {exc}") from None
    if not targets:
        raise BadInput(f"{source} has no targets")
    return kind, targets
