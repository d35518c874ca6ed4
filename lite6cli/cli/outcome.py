"""How a command's outcome becomes its exit code (docs/DESIGN.md §3): one place for both entry paths."""

from __future__ import annotations

from collections.abc import Callable

from ..errors import EXIT_INTERRUPTED, Lite6Error
from .env import Environment


def guarded(env: Environment, body: Callable[[], int]) -> int:
    """Run `body`; a Lite6Error or Ctrl-C is reported and becomes its exit code; the arm is closed."""
    from .output import print_error

    try:
        code = body()
    except Lite6Error as exc:
        print_error(env, exc.kind, str(exc), exc.hint, exc.details)
        code = exc.exit_code
    except KeyboardInterrupt:
        env.stderr.write("\n")  # past the ^C the terminal echoed, as Click does
        print_error(env, "interrupted", "interrupted")
        code = EXIT_INTERRUPTED
    finally:
        try:
            env.close()
        except Lite6Error as exc:  # e.g. the state file could not be written
            print_error(env, exc.kind, str(exc), exc.hint)
    return code
