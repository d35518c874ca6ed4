"""The `lite6` entry point.

`lite6 --version` is answered before Click is imported: it is the one call
scripts make in a loop to check the tool is there, and it should cost little
more than starting Python. One-off reads (`get WHAT`, `status`) take the quick
path (quick.py), also without Click; everything else goes to the Click tree.

Bare `lite6` on a terminal is `lite6 shell`. That is decided here, from the
process's own arguments, and nowhere below: `main.run` also runs every shell
line, and a line must never start a second shell.
"""

from __future__ import annotations

import sys


def main(argv: list[str] | None = None) -> None:
    args = sys.argv[1:] if argv is None else argv
    if args in (["--version"], ["-V"]):
        from .. import __version__

        sys.stdout.write(f"lite6 {__version__}\n")
        sys.exit(0)
    from ..app.env import Environment
    from .quick import run as run_quick

    env = Environment.from_os(argv)
    if not args and env.stdout_isatty and sys.stdin is not None and sys.stdin.isatty():
        args = argv = ["shell"]
    code = run_quick(args, env)  # one-off reads, without Click
    if code is None:
        from .main import run

        code = run(argv, env)
    if code > 128:  # ended by a signal: a second one must not cut the exit short
        from ..app.signals import ignore_during_exit

        ignore_during_exit(code)
    sys.exit(code)
