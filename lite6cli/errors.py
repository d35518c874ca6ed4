"""Outcomes that end a command, each with its documented exit code (docs/DESIGN.md §3)."""

from __future__ import annotations

EXIT_OK = 0
EXIT_OTHER = 1
EXIT_USAGE = 2  # bad usage or input; nothing was sent
EXIT_CONNECTION = 3  # connection failed or timed out
EXIT_CONTROLLER = 4  # the controller reported an error/warning or rejected the command
EXIT_INTERRUPTED = 130  # interrupted, after the arm was stopped


class Lite6Error(Exception):
    exit_code = EXIT_OTHER
    kind = "error"

    def __init__(self, message: str, hint: str | None = None, code: int | None = None,
                 details: list | None = None):
        super().__init__(message)
        self.hint = hint
        self.code = code  # the controller's error or warning code, when there is one
        self.details = details  # structured particulars for --json (e.g. every recipe problem)


class BadInput(Lite6Error):
    exit_code = EXIT_USAGE
    kind = "bad-input"


class ConnectionFailed(Lite6Error):
    exit_code = EXIT_CONNECTION
    kind = "connection"


class ControllerError(Lite6Error):
    exit_code = EXIT_CONTROLLER
    kind = "controller"


class Interrupted(Lite6Error):
    exit_code = EXIT_INTERRUPTED
    kind = "interrupted"
