"""`lite6 completion bash|zsh|fish`: the shell completion script.

The scripts are Click's: the shell asks `lite6` itself for completions, so
they come from the live command tree (commands, options, choice values,
register names) and cannot drift from it. `python -m lite6cli.cli.commands.completion
DIR` writes completions/bash/lite6, completions/zsh/_lite6 and
completions/fish/lite6.fish.
"""

from __future__ import annotations

import sys
from pathlib import Path

import click

SHELLS = {"bash": Path("bash") / "lite6", "zsh": Path("zsh") / "_lite6", "fish": Path("fish") / "lite6.fish"}


def script(shell: str) -> str:
    from click.shell_completion import get_completion_class

    from ..main import cli

    cls = get_completion_class(shell)
    return cls(cli, {}, "lite6", "_LITE6_COMPLETE").source()


@click.command(epilog="\b\nExamples:\n  lite6 completion bash > ~/.local/share/bash-completion/completions/lite6\n"
               "  lite6 completion zsh > ~/.zfunc/_lite6\n  lite6 completion fish > ~/.config/fish/completions/lite6.fish")
@click.argument("shell", type=click.Choice(tuple(SHELLS)))
def command(shell: str) -> None:
    """Print the completion script for SHELL."""
    click.echo(script(shell), nl=False)


def write_all(directory: Path) -> list[Path]:
    written = []
    for shell, rel in SHELLS.items():
        path = directory / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(script(shell))
        written.append(path)
    return written


if __name__ == "__main__":
    for p in write_all(Path(sys.argv[1] if len(sys.argv) > 1 else "completions")):
        print(p)
