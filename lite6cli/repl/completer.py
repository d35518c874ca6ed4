"""Tab completion from the Click tree itself: commands, subcommands, options, choice values, file
names, register names (the tree's own completers), plus what only the shell knows: meta-commands,
saved pose names and trajectory names. Help text goes beside each completion.

Completion asks Click (`ShellComplete.get_completions`, the same call `lite6 completion bash`
scripts end up in), so the lists cannot drift from the commands.
"""

from __future__ import annotations

import os
import re
import shlex
from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING

import click
from click.shell_completion import ShellComplete, split_arg_string
from prompt_toolkit.completion import CompleteEvent, Completer, Completion
from prompt_toolkit.document import Document

from ..app.env import Environment
from ..cli.main import cli

if TYPE_CHECKING:
    from .session import ShellSession

Item = tuple[str, str, int]  # (text to insert, help beside it, start position: -len(replaced))
SHELL_WORDS = (("exit", "leave the shell (also quit, Ctrl-D)"), ("quit", "leave the shell"),
               ("help", "commands, meta-commands and keys"))
MAX_PATHS = 200
_LAST_WORD = re.compile(r"\S*$")


def complete_line(session: ShellSession, text: str) -> list[Item]:
    """Completions for the partial line `text` (the cursor at its end)."""
    words = split_arg_string(text)
    incomplete = words.pop() if words and text and not text[-1].isspace() else ""
    raw = _LAST_WORD.search(text).group(0) if incomplete else ""
    start = -len(raw)
    if incomplete.startswith("-") and "=" in incomplete:  # --option=value: complete the value
        start = -len(raw.partition("=")[2])
    if (words[:1] or [incomplete])[0].startswith(":"):
        pairs = _complete_meta(session, words, incomplete)
    else:
        pairs = complete_words(session, words, incomplete)
    return [(_quoted(value), help_text, start) for value, help_text in pairs]


def _complete_meta(session: ShellSession, words: list[str], incomplete: str) -> list[tuple[str, str]]:
    from .meta import META

    if not words:
        return [(name, m.help) for name, m in META.items() if name.startswith(incomplete)]
    meta = META.get(words[0])
    if meta is None or meta.complete is None:
        return []
    return meta.complete(session, words[1:], incomplete)


_ENV = Environment()  # a throwaway: completion parses resiliently and never runs a command


def complete_words(session: ShellSession, words: list[str], incomplete: str) -> list[tuple[str, str]]:
    """Completions of a tree command line (without `lite6`) from Click."""
    if words[:1] in (["lite6"], ["help"]):
        words = words[1:]
    try:
        items = ShellComplete(cli, {"obj": _ENV}, "lite6", "_LITE6_COMPLETE").get_completions(
            list(words), incomplete)
    except Exception:  # a half-typed line must never break the prompt
        items = []
    out: list[tuple[str, str]] = []
    for item in items:
        if item.type == "plain":
            if not (not words and item.value == "shell"):
                out.append((str(item.value), item.help or ""))
        elif item.type in ("file", "dir"):
            out += path_items(incomplete, dirs_only=item.type == "dir")
    if not out and not incomplete.startswith("-"):
        path, positionals = command_path(words)
        hook = NAME_HOOKS.get(path)
        if hook is not None and positionals == 0:
            out = [(n, h) for n, h in hook(session) if n.startswith(incomplete)]
    if not incomplete.startswith("-"):
        out = _longer_help(words, out)
    if not words:
        out += [w for w in SHELL_WORDS if w[0].startswith(incomplete)]
    return out


def _longer_help(words: list[str], items: list[tuple[str, str]]) -> list[tuple[str, str]]:
    """Click cuts subcommand help at 45 characters; the menu has room for more."""
    from ..cli.main import COMMANDS

    path, positionals = command_path(words)
    if positionals:
        return items
    if not path:
        return [(v, COMMANDS[v][1] if v in COMMANDS else h) for v, h in items]
    group: click.Command | None = cli
    for name in path:
        group = group.get_command(click.Context(group), name) if isinstance(group, click.Group) else None
    if not isinstance(group, click.Group):
        return items
    ctx = click.Context(group)
    out = []
    for value, help_text in items:
        sub = group.get_command(ctx, value)
        out.append((value, sub.get_short_help_str(limit=72) if sub is not None else help_text))
    return out


def command_path(words: list[str]) -> tuple[tuple[str, ...], int]:
    """The subcommand path the words name, and how many positional arguments follow it."""
    cmd: click.Command = cli
    path: list[str] = []
    positionals, i = 0, 0
    while i < len(words):
        word = words[i]
        if word.startswith("-") and len(word) > 1:
            opt = _option(cmd, word.partition("=")[0])
            if opt is not None and not opt.is_flag and not opt.count and "=" not in word:
                i += opt.nargs
        elif isinstance(cmd, click.Group):
            sub = cmd.get_command(click.Context(cmd), word)
            if sub is None:
                return tuple(path), -1
            cmd = sub
            path.append(word)
        else:
            positionals += 1
        i += 1
    return tuple(path), positionals


def _option(cmd: click.Command, name: str) -> click.Option | None:
    for p in cmd.params:
        if isinstance(p, click.Option) and name in (*p.opts, *p.secondary_opts):
            return p
    return None


def _trajectories(session: ShellSession) -> list[tuple[str, str]]:
    return [(n, "trajectory") for n in session.trajectory_names()]


NAME_HOOKS: dict[tuple[str, ...], Callable[[ShellSession], list[tuple[str, str]]]] = {
    ("traj", "load"): _trajectories,
    ("traj", "save"): _trajectories,
}


def path_items(incomplete: str, dirs_only: bool = False) -> list[tuple[str, str]]:
    """File names for a path being typed (`~` expanded; hidden files only when asked for)."""
    head, prefix = os.path.split(incomplete)
    folder = os.path.expanduser(head) or "."
    try:
        entries = sorted(os.scandir(folder), key=lambda e: e.name)
    except OSError:
        return []
    out = []
    for e in entries:
        if not e.name.startswith(prefix) or (e.name.startswith(".") and not prefix.startswith(".")):
            continue
        is_dir = e.is_dir()
        if dirs_only and not is_dir:
            continue
        out.append((os.path.join(head, e.name) + ("/" if is_dir else ""), "directory" if is_dir else "file"))
        if len(out) >= MAX_PATHS:
            break
    return out


def _quoted(value: str) -> str:
    return shlex.quote(value) if any(c.isspace() for c in value) else value


class ShellCompleter(Completer):
    """prompt-toolkit's view of `complete_line`."""

    def __init__(self, session: ShellSession):
        self.session = session

    def get_completions(self, document: Document, complete_event: CompleteEvent) -> Iterable[Completion]:
        for value, help_text, start in complete_line(self.session, document.text_before_cursor):
            yield Completion(value, start_position=start, display_meta=help_text)


def prewarm() -> None:
    """Import every command module now (the first Tab would otherwise pay for it)."""
    ctx = click.Context(cli)
    for name in cli.list_commands(ctx):
        try:
            cli.get_command(ctx, name)
        except Exception:
            pass
