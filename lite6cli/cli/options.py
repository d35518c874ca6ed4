"""Options shared by several commands."""

from __future__ import annotations

import math
import sys
from collections.abc import Callable
from typing import Any

import click

from ..errors import BadInput


def _set_json(ctx: click.Context, _param: click.Parameter, value: bool) -> None:
    if value and ctx.obj is not None:
        ctx.obj.json = True


def json_option(fn: Callable[..., Any]) -> Callable[..., Any]:
    """`--json` on a subcommand, same as the global flag: one JSON document on stdout."""
    return click.option(
        "--json", "json_", is_flag=True, expose_value=False, is_eager=True, callback=_set_json,
        help="Print one JSON document on stdout (same as the global --json).",
    )(fn)


def check_option(fn: Callable[..., Any]) -> Callable[..., Any]:
    """`--check`: read the arm, say whether the command would change it, write nothing; distinct
    from --dry-run, which connects to nothing (docs/AUTOMATION.md §4)."""
    return click.option("--check", is_flag=True,
                        help="Read the arm and say whether this would change it; write nothing.")(fn)


def motion_options(fn: Callable[..., Any]) -> Callable[..., Any]:
    """`--wait/--no-wait`, `--wait-timeout` and `--json`: every command that queues motion."""
    fn = click.option("--wait-timeout", type=number(min=0.1), default=None, metavar="SECONDS",
                      help="Give up waiting after this long (exit 3).")(fn)
    fn = click.option("--wait/--no-wait", default=True, show_default=True,
                      help="Wait until the motion is done.")(fn)
    return json_option(fn)


VIEW_OPTIONS = ("port", "bind", "open_browser", "fps", "seconds")


def view_options(fn: Callable[..., Any]) -> Callable[..., Any]:
    """The page's options: `lite6 view` and `recipe check --view` serve the same page."""
    for option in (
        click.option("--seconds", type=number(0, min_open=True), default=None, metavar="S",
                     help="Stop serving the page after S seconds (default: until Ctrl-C)."),
        click.option("--fps", type=number(1, 100), default=50.0, show_default=True,
                     help="At most this many arm poses sent to the page per second."),
        click.option("--open", "open_browser", is_flag=True, help="Open the page in the default browser."),
        click.option("--bind", default="127.0.0.1", show_default=True, metavar="ADDRESS",
                     help="The address to serve the page on; anything but loopback shows the arm to the network."),
        click.option("--port", type=click.IntRange(1, 65535), default=8080, show_default=True,
                     help="The page's port (the next free one if taken; the URL printed says which)."),
    ):
        fn = option(fn)
    return fn


def showing_group(examples: str) -> Callable[[Callable[[Any], None]], click.Group]:
    """A group whose bare form shows a value (`lite6 mode`) and whose subcommands change it.

    The decorated function takes the Environment and shows the value; its docstring is the
    group's help, `examples` (indented lines) its epilog.
    """
    def make(show: Callable[[Any], None]) -> click.Group:
        def group(ctx: click.Context) -> None:
            if ctx.invoked_subcommand is None:
                show(ctx.obj)
        group.__doc__ = show.__doc__
        return click.group(name=show.__name__, invoke_without_command=True,
                           epilog="\b\nExamples:\n" + examples)(json_option(click.pass_context(group)))
    return make


class SuggestingGroup(click.Group):
    """A group whose subcommands load when used: "did you mean" looks at every name it lists,
    not only those already loaded (Click's own suggestion sees only `self.commands`)."""

    def resolve_command(self, ctx: click.Context, args: list[str]):
        try:
            return super().resolve_command(ctx, args)
        except click.exceptions.NoSuchCommand:
            raise click.exceptions.NoSuchCommand(str(args[0]), possibilities=self.list_commands(ctx),
                                                 ctx=ctx) from None


# commands whose positional arguments are numbers: "-30" is a value, not an option
NUMBERS = {"ignore_unknown_options": True}
# no number typed on a command line is larger than this (the arm's own ranges are checked in app/)
SANE = 1e6


class Finite(click.FloatRange):
    """A finite number in a range: Click's FloatRange lets nan through (every comparison with it is
    false) and, without a bound, inf and 1e309. Every float a command takes is one of these
    (tests/cli/test_numbers.py walks the tree), so nothing non-finite or absurd reaches the wire."""

    name = "number"

    def __init__(self, *args: Any, shown: str | None = None, **kw: Any):
        super().__init__(*args, **kw)
        self.shown = shown

    def _describe_range(self) -> str:
        """What --help shows: the real range where it is known (`shown`, the arm's ranges that
        app/values checks); never the ±SANE guard, which is no limit of the command's."""
        if self.shown is not None:
            return self.shown
        low = None if self.min is None or self.min <= -SANE else self.min
        high = None if self.max is None or self.max >= SANE else self.max
        if low is None and high is None:
            return ""
        if low is None:
            return f"x{'<' if self.max_open else '<='}{high:g}"
        if high is None:
            return f"x{'>' if self.min_open else '>='}{low:g}"
        return super()._describe_range()  # Click's own, both bounds real

    def convert(self, value, param, ctx):
        number = click.FLOAT.convert(value, param, ctx)
        if not math.isfinite(number):
            self.fail(f"{value!r} is not a finite number.", param, ctx)
        return super().convert(number, param, ctx)


def number(min: float | None = -SANE, max: float | None = SANE, **kw: Any) -> Finite:
    """A finite number within [min, max] (each bound at most SANE away: None means SANE)."""
    return Finite(-SANE if min is None else min, SANE if max is None else max, **kw)


def within(rng: Any) -> Finite:
    """A number whose real range is the arm's `rng` (protocol/units.py): --help shows it; the one
    check that refuses a value outside it stays app/values' (every front end shares it)."""
    return Finite(-SANE, SANE, shown=rng.describe())


def refuse_unknown_options(command: click.Command) -> None:
    """A command that takes negative numbers (NUMBERS: Click passes unknown options on as values)
    still refuses an option it does not have, by name and with "did you mean", instead of
    "unexpected extra arguments" or a miscount of its values."""
    if not command.context_settings.get("ignore_unknown_options") or getattr(command, "_lite6_strict", False):
        return
    command._lite6_strict = True  # type: ignore[attr-defined]
    parse = command.parse_args

    def parse_args(ctx: click.Context, args: list[str]) -> list[str]:
        known = {o for p in command.get_params(ctx) for o in (*getattr(p, "opts", ()), *getattr(p, "secondary_opts", ()))}
        for arg in args:
            if arg == "--":
                break
            name = arg.split("=", 1)[0]
            if not name.startswith("-") or len(name) < 2 or name in known or _is_number(name):
                continue
            if not name.startswith("--") and all(f"-{c}" in known for c in name[1:]):
                continue  # short flags together (-vv)
            raise click.NoSuchOption(name, possibilities=sorted(o for o in known if o.startswith("--")), ctx=ctx)
        return parse(ctx, args)

    command.parse_args = parse_args  # type: ignore[method-assign]


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


# a positional number of sane size
NUMBER = number()
# the global --timeout, before or after the verb
TIMEOUT = number(min=0.05, max=3600)


GLOBALS_KEY = "lite6.global_options"  # ctx.meta: the group's own values of the global options


def _apply_global(ctx: click.Context, param: click.Parameter, value: Any) -> None:
    """A global option given after the verb: as if it had come before it (app/env.py applies it)."""
    if value is None or value is False or value == 0 or ctx.obj is None:
        return
    given = ctx.meta.setdefault(GLOBALS_KEY, {})
    given[param.name] = value
    ctx.obj.apply_options(**given)


_GLOBAL_OPTIONS = (
    (("-r", "--robot"), {"metavar": "TARGET", "default": None}),
    (("--radians",), {"is_flag": True, "default": False}),
    (("--timeout",), {"type": TIMEOUT, "default": None}),
    (("--trace",), {"is_flag": True, "default": False}),
    (("--dry-run",), {"is_flag": True, "default": False}),
    (("-v", "--verbose"), {"count": True, "default": 0}),
    (("--scene",), {"metavar": "FILE", "default": None}),
)


def accept_global_options(command: click.Command) -> click.Command:
    """Let the global options follow the verb too (`lite6 move line ... --radians`), like --json.

    Hidden (`lite6 --help` documents them); an option a command has of its own (a `proto` field
    named `timeout`) keeps its meaning there. Groups pass it on to their subcommands.
    """
    if getattr(command, "_lite6_globals", False):
        return command
    command._lite6_globals = True  # type: ignore[attr-defined]
    refuse_unknown_options(command)
    taken = {opt for p in command.params for opt in getattr(p, "opts", ())}
    for opts, kw in _GLOBAL_OPTIONS:
        if not taken.intersection(opts):
            command.params.append(click.Option(opts, hidden=True, expose_value=False,
                                               callback=_apply_global, **kw))
    if isinstance(command, click.Group):
        for sub in command.commands.values():
            accept_global_options(sub)
    return command



def complete_register_names(ctx: click.Context, param: click.Parameter, incomplete: str):
    """Shell completion of register names (and numbers) from the table."""
    from click.shell_completion import CompletionItem

    from ..protocol.registers import REGISTERS

    return [CompletionItem(r.name, help=r.description) for r in REGISTERS
            if r.name.startswith(incomplete) or str(r.number).startswith(incomplete)]


def confirm(env: Any, yes: bool, risk: str, question: str) -> None:
    """Ask before something risky (`risk`: what it does, lower case): on a terminal ask
    `question`, without one refuse unless --yes; a dry run sends nothing, so it does not ask."""
    if yes or env.dry_run:
        return
    stdin = sys.stdin
    if stdin is None or not stdin.isatty():
        raise BadInput(f"{risk}: confirm with --yes (nothing was sent)")
    env.stderr.write(f"{risk[:1].upper()}{risk[1:]}: {question} [y/N] ")
    env.stderr.flush()
    if stdin.readline().strip().lower() not in ("y", "yes"):
        raise BadInput("not confirmed: nothing was sent")
