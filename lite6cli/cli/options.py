"""Options shared by several commands."""

from __future__ import annotations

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
# a positional number of sane size; the arm's own ranges are checked in args.py
NUMBER = click.FloatRange(min=-1e6, max=1e6)


def complete_register_names(ctx: click.Context, param: click.Parameter, incomplete: str):
    """Shell completion of register names (and numbers) from the table."""
    from click.shell_completion import CompletionItem

    from ..protocol.registers import REGISTERS

    return [CompletionItem(r.name, help=r.description) for r in REGISTERS
            if r.name.startswith(incomplete) or str(r.number).startswith(incomplete)]
