"""Completing the words of a tree command line (`move line --sp`, a file name, a trajectory name):
what the shell's completer and the meta-commands' completions (`:watch`, `:record`) share.

Completion asks Click (`ShellComplete.get_completions`), so the lists cannot drift from the commands.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import TYPE_CHECKING

import click
from click.shell_completion import ShellComplete

from ..app.env import Environment
from ..cli.main import cli

if TYPE_CHECKING:
    from .session import ShellSession

SHELL_WORDS = (("exit", "leave the shell (also quit, Ctrl-D)"), ("quit", "leave the shell"),
               ("help", "commands, meta-commands and keys"))
MAX_PATHS = 200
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
