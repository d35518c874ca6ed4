"""The `lite6` command: a Click group whose subcommands load only when used.

`lite6 --help` and `lite6 --version` import nothing but Click: the command
table below carries each verb's one-line help, so listing the tree does not
import the verbs (nor numpy, rich or prompt-toolkit behind them).
"""

from __future__ import annotations

import importlib
import sys

import click

from .. import __version__
from ..errors import EXIT_INTERRUPTED, Lite6Error
from .env import Environment
from .options import _set_json

# name -> (module under lite6cli.cli.commands, one-line help)
COMMANDS: dict[str, tuple[str, str]] = {
    "decode": ("decode", "Decode captured frames: requests, responses or reports."),
    "registers": ("registers", "List the protocol's registers, or show one in detail."),
    "sim": ("sim", "The controller simulator: serve it on TCP, reset it, inspect it, inject faults."),
}


class LazyGroup(click.Group):
    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(set(COMMANDS) | set(self.commands))

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        if name in self.commands:
            return self.commands[name]
        entry = COMMANDS.get(name)
        if entry is None:
            return None
        module = importlib.import_module(f"lite6cli.cli.commands.{entry[0]}")
        return module.command

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        rows = [(name, COMMANDS[name][1]) for name in sorted(COMMANDS)]
        with formatter.section("Commands"):
            formatter.write_dl(rows)


@click.group(
    cls=LazyGroup,
    context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100},
    epilog="Example: lite6 decode 00 01 00 02 00 03 0B 08 01",
)
@click.version_option(__version__, "-V", "--version", prog_name="lite6", message="%(prog)s %(version)s")
@click.option(
    "--json", "json_", is_flag=True, expose_value=False, is_eager=True, callback=_set_json,
    help="Print exactly one JSON document on stdout (also LITE6_JSON=1).",
)
def cli() -> None:
    """Command line, shell and simulator for the UFACTORY Lite 6 arm."""


def main(argv: list[str] | None = None) -> None:
    env = Environment.from_os(argv)
    from .output import print_error

    try:
        code = cli.main(args=argv, prog_name="lite6", standalone_mode=False, obj=env)
    except click.exceptions.NoArgsIsHelpError as exc:
        env.stdout.write(exc.ctx.get_help() + "\n")  # bare `lite6`: show the tree
        code = 0
    except click.ClickException as exc:
        hint = None
        if isinstance(exc, click.UsageError) and exc.ctx is not None:
            hint = f"see '{exc.ctx.command_path} --help'"
        print_error(env, "usage", exc.format_message(), hint)
        code = exc.exit_code
    except Lite6Error as exc:
        print_error(env, exc.kind, str(exc), getattr(exc, "hint", None))
        code = exc.exit_code
    except (KeyboardInterrupt, click.Abort):
        print_error(env, "interrupted", "interrupted")
        code = EXIT_INTERRUPTED
    sys.exit(code if isinstance(code, int) else 0)
