"""The API's exceptions: the CLI's outcomes as classes, each with the CLI's exit code.

Each public class is a subclass of the internal one the CLI raises (lite6cli/errors.py), so
its `exit_code` is the documented one (docs/DESIGN.md §3) and `EXIT_CODES` below is the one
table docs/API.md shows. Internal errors are turned into these at the API's edge (`translated`).
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

from .. import errors as _e


class UsageError(_e.BadInput):
    """A bad argument (not finite, out of range, outside the workspace): nothing was sent."""


class ConnectionLost(_e.ConnectionFailed):
    """The link failed, or did not come up, or a wait ran out of time. `may_be_moving` says
    whether the arm may still be moving (False: it was stopped and confirmed it, or nothing
    of this connection was moving)."""

    def __init__(self, message: str, hint: str | None = None, *, may_be_moving: bool = False) -> None:
        super().__init__(message, hint=hint)
        self.may_be_moving = may_be_moving


class MotionTimeout(ConnectionLost):
    """Motion.wait() ran out of time; the arm was stopped (unless `may_be_moving`)."""

    kind = "timeout"


class ControllerError(_e.ControllerError):
    """The controller reported an error or warning, or refused the command. `.code` is its
    error (or warning) code, `.name` the code's name, `.hint` what to do."""

    def __init__(self, message: str, hint: str | None = None, code: int | None = None,
                 warning: bool = False) -> None:
        super().__init__(message, hint=hint, code=code)
        self.warning = warning

    @property
    def name(self) -> str:
        """The code's name ("" when the controller gave no code, e.g. a refused command)."""
        if not self.code:
            return ""
        from ..protocol import codes

        return str((codes.warning(self.code) if self.warning else codes.error(self.code)).name)


class Interrupted(_e.Interrupted):
    """Ctrl-C or a signal (exit_code 128+N) ended a wait or a recipe run; the arm was stopped
    first (unless `may_be_moving`)."""

    may_be_moving = False


# The one table: the class a script catches -> the exit code `lite6` gives for the same outcome.
EXIT_CODES: dict[type[_e.Lite6Error], int] = {
    UsageError: UsageError.exit_code,
    ConnectionLost: ConnectionLost.exit_code,
    MotionTimeout: MotionTimeout.exit_code,
    ControllerError: ControllerError.exit_code,
    Interrupted: Interrupted.exit_code,
}


def public(exc: _e.Lite6Error) -> _e.Lite6Error:
    """The public exception for an internal one (the same message, hint and code)."""
    if isinstance(exc, tuple(EXIT_CODES)):
        return exc
    message = str(exc)
    if isinstance(exc, _e.BadInput):
        return UsageError(message, hint=exc.hint)
    if isinstance(exc, _e.ControllerError):
        return ControllerError(message, hint=exc.hint, code=exc.code, warning=bool(getattr(exc, "warning", False)))
    moving = bool(getattr(exc, "may_be_moving", False))  # app/waiting.py says, after its stop
    if isinstance(exc, _e.ConnectionFailed):
        if exc.kind == "timeout" or getattr(exc, "timed_out", False):
            return MotionTimeout(message, hint=exc.hint, may_be_moving=moving)
        return ConnectionLost(message, hint=exc.hint, may_be_moving=moving)
    if isinstance(exc, _e.Interrupted):
        new = Interrupted(message, hint=exc.hint, exit_code=exc.exit_code)
        new.may_be_moving = moving
        return new
    return exc


@contextmanager
def translated() -> Iterator[None]:
    """Internal errors leave the API as the public classes."""
    try:
        yield
    except _e.Lite6Error as exc:
        new = public(exc)
        if new is exc:
            raise
        raise new from exc
