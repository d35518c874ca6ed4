"""How register handlers are declared: one function per register, found by name.

A handler receives the controller model, the decoded request parameters and the
`Call` (session, tid, protocol of the request), and
returns the response parameters (or None when the response has none; missing
required fields are filled with zeros by sim/wire.py). It raises `Warn` to
answer with a warning code, or `Fault` to put the arm into an error.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ..protocol.registers import lookup

if TYPE_CHECKING:
    from .model import Controller
    from .wire import Call

ALL_JOINTS = 0x3F  # one bit per joint in the enabled and brakes masks: all six

Handler = Callable[["Controller", dict[str, Any], "Call"], dict[str, Any] | None]
HANDLERS: dict[int, Handler] = {}


def handles(*names: str) -> Callable[[Handler], Handler]:
    def register(fn: Handler) -> Handler:
        for name in names:
            number = lookup(name).number
            if number in HANDLERS:
                raise RuntimeError(f"register {name} has two handlers")
            HANDLERS[number] = fn
        return fn

    return register


class Warn(Exception):
    """Answer with a warning code set (the arm keeps going)."""

    def __init__(self, code: int, message: str = "", response: dict[str, Any] | None = None):
        super().__init__(message or f"warning {code}")
        self.code = code
        self.response = response


class Fault(Exception):
    """Put the arm into an error: motion stops, the queue clears, recovery is needed."""

    def __init__(self, code: int, message: str = "", info: tuple[int, bytes] | None = None):
        super().__init__(message or f"error {code}")
        self.code = code
        self.info = info  # (info type, bytes): the error's details, as GET_COMMON_INFO answers them


class Refused(Exception):
    """A motion command the arm cannot take now: discarded, the reply carries not-ready (0x10)."""

    def __init__(self, message: str = "", response: dict[str, Any] | None = None):
        super().__init__(message or "not ready to move")
        self.response = response
