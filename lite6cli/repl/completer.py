"""Tab completion from the Click tree itself: commands, subcommands, options, choice values, file
names, register names (the tree's own completers), plus what only the shell knows: meta-commands,
saved pose names and trajectory names. Help text goes beside each completion.

The words of a tree command line are completed in repl/words.py (the meta-commands' own
completions use it too); this module adds the line, the meta-commands and prompt-toolkit.
Completion asks Click (`ShellComplete.get_completions`, the same call `lite6 completion bash`
scripts end up in), so the lists cannot drift from the commands.
"""

from __future__ import annotations

import re
import shlex
from collections.abc import Iterable
from typing import TYPE_CHECKING

import click
from click.shell_completion import split_arg_string
from prompt_toolkit.completion import CompleteEvent, Completer, Completion
from prompt_toolkit.document import Document

from ..cli.main import cli
from .meta import META
from .words import complete_words

if TYPE_CHECKING:
    from .session import ShellSession

Item = tuple[str, str, int]  # (text to insert, help beside it, start position: -len(replaced))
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
    if not words:
        return [(name, m.help) for name, m in META.items() if name.startswith(incomplete)]
    meta = META.get(words[0])
    if meta is None or meta.complete is None:
        return []
    return meta.complete(session, words[1:], incomplete)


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
