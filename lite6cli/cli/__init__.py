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
    code = _fan_out(args, env)  # -r @GROUP or several -r: every arm at once (app/fanout.py)
    if code is None:
        code = run_quick(args, env)  # one-off reads, without Click
    if code is None:
        from .main import run

        code = run(argv, env)
    if code > 128:  # ended by a signal: a second one must not cut the exit short
        from ..app.signals import ignore_during_exit

        ignore_during_exit(code)
    sys.exit(code)


def _run_line(args: list[str], env) -> int:
    """One arm's command line in the fan-out: the quick path, else the Click tree, as above."""
    from .quick import run as run_quick

    code = run_quick(args, env)
    if code is None:
        from .main import run

        code = run(args, env)
    return code


def _fan_out(args: list[str], env) -> int | None:
    """The fan-out's exit code, or None when the line names one arm. A cheap look first: a
    one-off read must not load the fan-out's modules."""
    robots = sum(a in ("-r", "--robot") or a.startswith("--robot=") for a in args)
    if robots < 2 and not any(a.startswith("@") or a.startswith("--robot=@") for a in args):
        return None
    from ..app import fanout
    from ..app.outcome import guarded

    plan: list = []

    def attempt() -> int:
        found = fanout.plan(args)
        plan.append(found)
        return 0 if found is None else fanout.run(found, env, _run_line)

    code = guarded(env, attempt)
    return None if plan and plan[0] is None else code
