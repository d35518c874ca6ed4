"""Every way a command can be ended stops the arm as Ctrl-C does (docs/DESIGN.md §3).

SIGTERM (`kill`, `timeout`, `systemctl stop`, `docker stop`), SIGHUP (a closed terminal, a dropped
ssh) and a closed stdout (`lite6 run ... | head`, SIGPIPE's case: Python ignores the signal and
the write fails instead) are raised as `Terminated`, a KeyboardInterrupt, at the point where the
command is. So every path that stops the arm on Ctrl-C (waiting for motion, streaming, recipes,
the shell) stops it on these too, and the exit code is 128 + the signal's number.

While the arm is being stopped (`stopping()`), and after SIGTERM/SIGHUP, a further signal is
remembered, not raised: a second Ctrl-C or `kill` does not abandon the stop or cut the exit short. Cheap to import (no `signal`, whose enums
cost a one-off read a few ms): `install()` imports it when a command that may move starts.

SIGUSR1 is a request, not an interruption: while a recipe runs (`listen_for_cycle_end`) it asks
for a stop at the end of the current cycle, and with `--until-cycle-end` the first Ctrl-C asks
the same (the second one stops at once), as does the shell's key (`request_cycle_end`).
"""

from __future__ import annotations

import os
import sys

SIGINT = 2  # POSIX numbers; the names come from `signal` when it is loaded
NAMES = {1: "SIGHUP", 2: "SIGINT", 13: "SIGPIPE", 15: "SIGTERM"}
TYPE_CHECKING = False  # annotations only: importing typing costs a one-off command ~3 ms
if TYPE_CHECKING:
    from typing import Any

_state: dict[str, Any] = {"stopping": 0, "pending": [], "ending": False, "cycle_end": False, "listening": False,
          "ctrl_c": False, "on_request": None, "recipe": False}


class Terminated(KeyboardInterrupt):
    """The command was ended by a signal (or its stdout closed): stop the arm, then exit 128+N."""

    def __init__(self, signum: int):
        super().__init__(NAMES.get(signum, f"signal {signum}"))
        self.signum = signum


def signum_of(exc: BaseException) -> int:
    """The signal behind an interruption: Ctrl-C's SIGINT unless it was a Terminated."""
    return getattr(exc, "signum", SIGINT)


def exit_code_of(exc: BaseException) -> int:
    return 128 + signum_of(exc)


def describe(exc: BaseException) -> str:
    """How the command was ended, in words for a message."""
    signum = signum_of(exc)
    if signum == SIGINT:
        return "interrupted"
    if signum == 13:
        return "stdout closed (SIGPIPE)"
    return f"ended by {NAMES.get(signum, f'signal {signum}')}"


def _handle(signum: int, frame: object) -> None:
    if signum == SIGINT and _state["ctrl_c"] and not _state["cycle_end"] and not _state["stopping"]:
        _request(signum, frame)  # --until-cycle-end: the first Ctrl-C asks for the end of the cycle
        return
    if _state["stopping"] or _state["ending"]:  # the first one is being acted on
        _state["pending"].append(signum)
        return
    if signum == SIGINT:
        raise KeyboardInterrupt
    _state["ending"] = True  # SIGTERM/SIGHUP end the process: later signals must not cut the exit short
    raise Terminated(signum)


def install() -> None:
    """Route SIGINT, SIGTERM and SIGHUP through one handler (main thread only)."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        return
    for name in ("SIGINT", "SIGTERM", "SIGHUP"):
        number = getattr(signal, name, None)
        if number is not None and signal.getsignal(number) in (signal.SIG_DFL, signal.default_int_handler,
                                                                _handle):
            signal.signal(number, _handle)


def _request(signum: int, frame: object) -> None:
    first = not _state["cycle_end"]
    _state["cycle_end"] = True
    callback = _state["on_request"]
    if first and callback is not None:
        callback()


def listen_for_cycle_end(ctrl_c: bool = False, on_request=None, off: bool = False) -> None:
    """SIGUSR1 (and with `ctrl_c` the first Ctrl-C) asks for a stop at the end of the cycle; `off`
    puts SIGUSR1 back."""
    import signal
    import threading

    _state.update(cycle_end=False, ctrl_c=ctrl_c and not off, on_request=None if off else on_request,
                  recipe=not off)
    number = getattr(signal, "SIGUSR1", None)
    if number is None or threading.current_thread() is not threading.main_thread():
        return
    if off:
        if _state["listening"]:
            signal.signal(number, signal.SIG_DFL)
        _state["listening"] = False
        return
    signal.signal(number, _request)
    _state["listening"] = True


def cycle_end_requested() -> bool:
    return bool(_state["cycle_end"])


def request_cycle_end() -> bool:
    """The shell's key (any thread): a stop at the end of the cycle, as SIGUSR1 asks; False when no
    recipe is running to hear it."""
    if not _state["recipe"]:
        return False
    _request(0, None)
    return True


class stopping:  # a class, not @contextmanager: contextlib costs a one-off read ~1 ms
    """Hold further signals while the arm is being stopped and confirmed."""

    def __enter__(self) -> None:
        _state["stopping"] += 1

    def __exit__(self, *exc_info: object) -> None:
        _state["stopping"] -= 1


def ignore_during_exit(code: int) -> None:
    """After a signal ended the command, let nothing cut the exit short.

    The interpreter puts its handlers back to the default as it finishes, so a second `kill`
    arriving then would end the process by the signal instead of with its exit code.
    """
    if code <= 128:
        return
    import signal

    for name in ("SIGINT", "SIGTERM", "SIGHUP"):
        number = getattr(signal, name, None)
        if number is not None:
            signal.signal(number, signal.SIG_IGN)


def take_pending() -> list[int]:
    """Signals that arrived during a stop (the caller exits anyway; they are only reported)."""
    pending, _state["pending"] = _state["pending"], []
    return pending


class PipeGuard:
    """stdout that turns a closed reader into SIGPIPE's interruption, once, then writes nowhere.

    `lite6 status | head -1` then ends quietly, as coreutils do, and `lite6 run ... | head` stops
    the arm like any other way of ending the command.
    """

    def __init__(self, stream):
        self._stream = stream
        self._broken = False

    def write(self, text: str) -> int:
        try:
            return self._stream.write(text)
        except BrokenPipeError:
            self._break()
            return len(text)

    def flush(self) -> None:
        try:
            self._stream.flush()
        except BrokenPipeError:
            self._break()

    def _break(self) -> None:
        if self._broken:
            return
        self._broken = True
        try:  # later writes, and the interpreter's own flush at exit, go nowhere
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, self._stream.fileno())
            os.close(devnull)
        except (OSError, ValueError, AttributeError):
            pass
        if _state["stopping"]:
            _state["pending"].append(13)
            return
        raise Terminated(13)

    @property
    def broken(self) -> bool:
        return self._broken

    def __getattr__(self, name: str):
        return getattr(self._stream, name)


def guard_stdout(stream=None) -> PipeGuard:
    return PipeGuard(sys.stdout if stream is None else stream)
