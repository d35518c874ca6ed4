"""The one place that renders results and errors and maps outcomes to exit codes.

Commands hand over data; this module prints it as JSON (--json), as rich
tables on a terminal, or as plain aligned text when piped. Errors go to
stderr for people and to stdout as {"error": {...}} with --json.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

TYPE_CHECKING = False  # annotations only: importing typing costs a one-off command ~3 ms
if TYPE_CHECKING:
    from typing import Any

    from .env import Environment  # annotations only: env.py reaches this module through connect.py


def format_value(value: Any) -> str:
    """Compact text for a field value: fp32-precision floats, vectors comma-separated."""
    if isinstance(value, float):
        if math.isinf(value):
            return "+inf" if value > 0 else "-inf"
        if value != value:
            return "nan"
        text = f"{value:.7g}"
        return "0" if text == "-0" else text
    if isinstance(value, (tuple, list)):
        return ", ".join(format_value(v) for v in value)
    if isinstance(value, bytes):
        return value.hex(" ") or "(none)"
    if value is None:
        return "-"
    return str(value)


def to_json(data: Any) -> str:
    import json  # only for --json: it brings `re` (~5 ms)

    return json.dumps(jsonable(data), separators=(", ", ": "))


def jsonable(v: Any) -> Any:
    """Plain JSON data: tuples as lists, bytes as hex, non-finite floats as "inf"/"-inf"/"nan"."""
    if isinstance(v, float) and not math.isfinite(v):
        return "nan" if v != v else ("inf" if v > 0 else "-inf")
    if isinstance(v, dict):
        return {str(k): jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [jsonable(x) for x in v]
    if isinstance(v, bytes):
        return v.hex(" ")
    return v


def emit(env: Environment, data: Any, human: Callable[[Environment, Any], None]) -> None:
    """Print one result: exactly one JSON document with --json, else the human rendering."""
    if env.json:
        env.stdout.write(to_json(data) + "\n")
    elif env.dry_run and not (isinstance(data, dict) and data.get("dry_run")):
        # the human line would report a result no controller gave (docs/DESIGN.md §3)
        env.stdout.write("dry run: nothing was sent; the frames above are what the command sends\n")
    else:
        human(env, data)


def print_table(
    env: Environment, columns: Sequence[str], rows: Sequence[Sequence[Any]], title: str | None = None
) -> None:
    if env.color:
        from rich.console import Console
        from rich.table import Table

        table = Table(title=title, title_justify="left", header_style="bold")
        for c in columns:
            table.add_column(c)
        for r in rows:
            table.add_row(*(format_value(v) for v in r))
        Console(file=env.stdout).print(table)
        return
    out = env.stdout
    if title:
        out.write(title + "\n")
    cells = [[format_value(v) for v in r] for r in rows]
    widths = [max([len(c)] + [len(r[i]) for r in cells]) for i, c in enumerate(columns)]
    lines = [columns] + cells
    for line in lines:
        out.write("  ".join(v.ljust(w) for v, w in zip(line, widths)).rstrip() + "\n")


def print_error(env: Environment, kind: str, message: str, hint: str | None = None,
                details: list | None = None) -> None:
    if env.json and not getattr(env.stdout, "broken", False):  # with stdout gone, stderr still tells
        err: dict[str, Any] = {"kind": kind, "message": message}
        if hint:
            err["hint"] = hint
        if details:
            err["details"] = details
        env.stdout.write(to_json({"error": err}) + "\n")
        return
    env.stderr.write(f"lite6: error: {message}\n")
    if hint:
        env.stderr.write(f"hint: {hint}\n")


def emit_code(env: Environment, field: str, value: int, name: str, meaning: str) -> None:
    """A state or mode number with its name and meaning: `4 stopped: ...`, or one JSON object."""
    emit(env, {field: value, "name": name, "meaning": meaning},
         lambda e, d: e.stdout.write(f"{d[field]} {d['name']}: {d['meaning']}\n"))
