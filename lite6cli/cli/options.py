"""Options shared by several commands."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import click


def _set_json(ctx: click.Context, _param: click.Parameter, value: bool) -> None:
    if value and ctx.obj is not None:
        ctx.obj.json = True


def json_option(fn: Callable[..., Any]) -> Callable[..., Any]:
    """`--json` on a subcommand, same as the global flag: one JSON document on stdout."""
    return click.option(
        "--json", "json_", is_flag=True, expose_value=False, is_eager=True, callback=_set_json,
        help="Print one JSON document on stdout (same as the global --json).",
    )(fn)


# commands whose positional arguments are numbers: "-30" is a value, not an option
NUMBERS = {"ignore_unknown_options": True}
# no number typed on a command line is larger than this (the arm's own ranges are checked in app/)
SANE = 1e6


class Finite(click.FloatRange):
    """A finite number in a range: Click's FloatRange lets nan through (every comparison with it is
    false) and, without a bound, inf and 1e309. Every float a command takes is one of these
    (tests/cli/test_numbers.py walks the tree), so nothing non-finite or absurd reaches the wire."""

    name = "number"

    def convert(self, value, param, ctx):
        number = click.FLOAT.convert(value, param, ctx)
        if not math.isfinite(number):
            self.fail(f"{value!r} is not a finite number.", param, ctx)
        return super().convert(number, param, ctx)


def number(min: float | None = -SANE, max: float | None = SANE, **kw: Any) -> Finite:
    """A finite number within [min, max] (each bound at most SANE away: None means SANE)."""
    return Finite(-SANE if min is None else min, SANE if max is None else max, **kw)


# a positional number of sane size
NUMBER = number()


def complete_register_names(ctx: click.Context, param: click.Parameter, incomplete: str):
    """Shell completion of register names (and numbers) from the table."""
    from click.shell_completion import CompletionItem

    from ..protocol.registers import REGISTERS

    return [CompletionItem(r.name, help=r.description) for r in REGISTERS
            if r.name.startswith(incomplete) or str(r.number).startswith(incomplete)]
