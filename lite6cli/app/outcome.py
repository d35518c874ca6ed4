"""How a command's outcome becomes its exit code (docs/DESIGN.md §3): one place for both entry paths."""

from __future__ import annotations

from collections.abc import Callable

from ..errors import Lite6Error
from . import signals
from .env import Environment


def guarded(env: Environment, body: Callable[[], int]) -> int:
    """Run `body`; a Lite6Error or Ctrl-C is reported and becomes its exit code; the arm is closed."""
    from .output import print_error

    try:
        code = body()
    except Lite6Error as exc:
        print_error(env, exc.kind, str(exc), exc.hint, exc.details)
        code = exc.exit_code
    except KeyboardInterrupt as exc:  # Ctrl-C or a signal where no motion needed stopping
        code = signals.exit_code_of(exc)
        if signals.signum_of(exc) == signals.SIGINT:
            env.stderr.write("\n")  # past the ^C the terminal echoed, as Click does
        if signals.signum_of(exc) != 13:  # a closed stdout ends quietly, as coreutils do
            print_error(env, "interrupted", signals.describe(exc))
    finally:
        try:
            env.close()
        except Lite6Error as exc:  # e.g. the state file could not be written
            print_error(env, exc.kind, str(exc), exc.hint)
    try:
        env.stdout.flush()  # a reader that left early (`| head -1`) is seen here, not at exit
    except KeyboardInterrupt as exc:
        code = code or signals.exit_code_of(exc)
    return code
