"""Outcomes that end a command, each with its documented exit code (docs/DESIGN.md §3)."""

from __future__ import annotations

EXIT_OK = 0
EXIT_OTHER = 1
EXIT_USAGE = 2  # bad usage or input; nothing was sent
EXIT_CONNECTION = 3  # connection failed or timed out
EXIT_CONTROLLER = 4  # the controller reported an error/warning or rejected the command
EXIT_INTERRUPTED = 130  # interrupted by Ctrl-C, after the arm was stopped; 128+N for signal N


class Lite6Error(Exception):
    exit_code = EXIT_OTHER
    kind = "error"

    def __init__(self, message: str, hint: str | None = None, code: int | None = None,
                 details: list | None = None, exit_code: int | None = None):
        super().__init__(message)
        self.hint = hint
        self.code = code  # the controller's error or warning code, when there is one
        self.details = details  # structured particulars for --json (e.g. every recipe problem)
        if exit_code is not None:  # e.g. an interruption by signal N: 128+N
            self.exit_code = exit_code


class BadInput(Lite6Error):
    exit_code = EXIT_USAGE
    kind = "bad-input"


class ConnectionFailed(Lite6Error):
    exit_code = EXIT_CONNECTION
    kind = "connection"


class ReplyLost(ConnectionFailed):
    """A request that may have started motion got no readable reply: the arm may be moving
    (app/stop.py:after_lost_reply stops it over a fresh connection, docs/DESIGN.md §3)."""


class SimulatorGone(ConnectionFailed):
    """The default target's simulator stopped while a command used it: a reconnection to stop
    the arm does not start another (its arm stopped with its process, docs/DESIGN.md §3)."""


class ControllerError(Lite6Error):
    exit_code = EXIT_CONTROLLER
    kind = "controller"


class Interrupted(Lite6Error):
    """Ctrl-C (130) or another signal N (128+N) ended the command; raised after the arm was stopped."""

    exit_code = EXIT_INTERRUPTED
    kind = "interrupted"
