"""The quick path: one-off reads (`lite6 get WHAT`, `lite6 status`) without importing Click.

Why: a script that polls the arm runs `lite6 get position` in a loop, and
importing Click (~30 ms) costs more than the read itself. This module
recognises a strict subset of the tree's grammar: the global options that
change nothing but the environment, then `get WHAT` or `status`, each with an
optional `--json`. Anything else (help, a typo, an option it does not know,
a value it would have to judge) returns None and the Click tree handles the
line, so usage errors and help come from one place. The verbs run the same
functions as their Click commands (reads.py), and tests/cli/test_quick.py
checks that every such line prints the same thing both ways.
"""

from __future__ import annotations

import math

from ..app.env import Environment
from ..app.outcome import guarded

TYPE_CHECKING = False  # annotations only: importing typing costs a one-off command ~3 ms
if TYPE_CHECKING:
    from collections.abc import Sequence

FLAGS = {"--json": "json", "--radians": "radians", "--trace": "trace", "--dry-run": "dry_run"}
VALUED = {"-r": "robot", "--robot": "robot", "--timeout": "timeout", "-i": "inventory", "--inventory": "inventory"}
MIN_TIMEOUT, MAX_TIMEOUT = 0.05, 3600.0  # as the group's --timeout


class QuickLine:
    """A parsed quick line: the global options and the verb to run."""

    __slots__ = ("options", "json", "verb", "what", "inventory")

    def __init__(self) -> None:
        self.options: dict[str, object] = {"robot": None, "radians": None, "timeout": None,
                                           "trace": False, "dry_run": False, "verbose": 0}
        self.json = False
        self.verb = ""
        self.what = ""
        self.inventory: str | None = None  # -i FILE (a fan-out's every arm's line has it)


def parse(args: Sequence[str]) -> QuickLine | None:
    """The line if the quick path can run it exactly as the Click tree would, else None."""
    line = QuickLine()
    i = 0
    while i < len(args):
        token = args[i]
        name, eq, inline = token.partition("=")
        if token in FLAGS:
            if FLAGS[token] == "json":
                line.json = True
            else:
                line.options[FLAGS[token]] = True
        elif token in ("-v", "--verbose"):
            line.options["verbose"] = int(line.options["verbose"]) + 1  # type: ignore[call-overload]
        elif (token in VALUED or eq and name.startswith("--") and name in VALUED):
            value = inline if eq else (args[i + 1] if i + 1 < len(args) else None)
            if value is None or not _accept(line, VALUED[name if eq else token], value):
                return None
            i += 0 if eq else 1
        else:
            break
        i += 1
    verb, rest = (args[i], list(args[i + 1:])) if i < len(args) else ("", [])
    if "--json" in rest:
        line.json = True
        rest = [a for a in rest if a != "--json"]
    if verb == "status" and not rest:
        line.verb = verb
        return line
    if verb == "get" and len(rest) == 1:
        from .reads import READERS

        if rest[0] in READERS:
            line.verb, line.what = verb, rest[0]
            return line
    return None


def _accept(line: QuickLine, option: str, value: str) -> bool:
    if option in ("robot", "inventory"):
        if value.startswith("-"):  # Click would take it as the value; leave such lines to Click
            return False
        if option == "robot":
            line.options["robot"] = value
        else:
            line.inventory = value
        return True
    try:
        seconds = float(value)
    except ValueError:
        return False
    if not math.isfinite(seconds) or not MIN_TIMEOUT <= seconds <= MAX_TIMEOUT:
        return False  # Click says why
    line.options["timeout"] = seconds
    return True


def run(args: Sequence[str], env: Environment) -> int | None:
    """Run the line on the quick path and return its exit code, or None if it is not a quick line."""
    line = parse(args)
    if line is None:
        return None
    return guarded(env, lambda: _execute(line, env))


def _never() -> bool:
    return False


def _execute(line: QuickLine, env: Environment) -> int:
    from . import reads

    if line.json:
        env.json = True
    env.apply_options(**line.options)  # type: ignore[arg-type]
    env.inventory_option = line.inventory or env.environ.get("LITE6_INVENTORY")  # as the group's -i
    env.checking = _never  # a command line (app/hostvars.py), and a read never only checks
    if line.verb == "get":
        reads.show_value(env, line.what)
    else:
        reads.emit(env, reads.status_data(env), reads.render_status)
    env.close()  # inside the guard, as Click closes its context: a failure here is an exit code
    return 0
