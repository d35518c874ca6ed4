"""`lite6 shell`: the interactive shell (prompt-toolkit loads only here, when it runs)."""

from __future__ import annotations

import click

from ...app.env import Environment


@click.command(epilog="\b\nExamples:\n  lite6 shell\n  lite6 -r tcp://192.168.1.50 shell\n"
               "  lite6 shell < job.txt            # a script: stops at the first failure\n"
               "  lite6 shell --keep-going < job.txt\n\n"
               "Lines are lite6 commands without `lite6`; :help lists the meta-commands\n"
               "(:pose, :record, :watch, :teach, :json, :units). History is kept in\n"
               "$XDG_STATE_HOME/lite6/history (LITE6_HISTFILE overrides it).")
@click.option("--keep-going", is_flag=True,
              help="Script mode: run every line even after a failure (exit with the first failure's code).")
@click.option("--stop-key", metavar="KEY", envvar="LITE6_STOP_KEY", default="f2", show_default=True,
              help="The key that stops the arm at any time: f1..f12 or c-LETTER (also LITE6_STOP_KEY).")
@click.option("--no-status", is_flag=True, help="No status bar (and no report polling).")
@click.pass_obj
def command(env: Environment, keep_going: bool, stop_key: str, no_status: bool) -> int:
    """The same commands with completion, history, a live status bar and a stop key.

    One connection is held for the whole session (with keep-alive) and
    re-established when it drops. When stdin is not a terminal, lines are read
    as a script: no prompt, no colour, and the first failing line ends it with
    its exit code.
    """
    from ...errors import BadInput
    from ...repl.lineenv import LineEnvironment

    if isinstance(env, LineEnvironment):  # a line of a shell (however it is spelt: `--json shell`, ...)
        raise BadInput("this is the shell already", "type a command, or :help")
    from ...repl.app import start

    return start(env, keep_going=keep_going, stop_key=stop_key, status=not no_status)
