"""What keeps a served simulator answering whatever arrives (docs/DESIGN.md §4): JSON read with
a nesting limit, writes to a peer that left skipped, and log lines about bad requests bounded
in rate, so no request raises out of a server and no client can fill the log."""

from __future__ import annotations

import json
import logging
import sys
import time
from typing import Any

MAX_DEPTH = 64  # nesting of a JSON request: the admin and Studio APIs need 4
LOG_BURST = 20  # lines about bad requests logged at once ...
LOG_WINDOW = 60.0  # ... then at most that many per this many seconds


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a JSON number")


def loads(data: bytes | str) -> Any:
    """json.loads refusing (ValueError) what would make a handler raise: nesting deeper than
    MAX_DEPTH (RecursionError), NaN and Infinity, text that is not UTF-8."""
    text = data.decode("utf-8") if isinstance(data, (bytes, bytearray)) else data
    if text.count("[") + text.count("{") > MAX_DEPTH and _depth(text) > MAX_DEPTH:
        raise ValueError(f"JSON nested deeper than {MAX_DEPTH} levels")
    try:
        return json.loads(text, parse_constant=_no_constant)
    except RecursionError:  # not reached after _depth; kept so no decoder path can raise it
        raise ValueError(f"JSON nested deeper than {MAX_DEPTH} levels") from None


def _depth(text: str) -> int:
    """The deepest nesting of brackets outside strings (stops counting past MAX_DEPTH)."""
    depth = most = 0
    in_string = escaped = False
    for ch in text:
        if in_string:
            if escaped:
                escaped = False
            elif ch == "\\":
                escaped = True
            elif ch == '"':
                in_string = False
        elif ch == '"':
            in_string = True
        elif ch in "[{":
            depth += 1
            if depth > most:
                most = depth
                if most > MAX_DEPTH:
                    return most
        elif ch in "]}":
            depth -= 1
    return most


def write(transport: Any, data: bytes) -> bool:
    """Send `data` unless the peer has gone (asyncio logs a warning per write after that)."""
    if transport is None or transport.is_closing():
        return False
    transport.write(data)
    return True


class Bounded:
    """At most LOG_BURST lines per LOG_WINDOW seconds, then one line saying how many were left out."""

    def __init__(self, burst: int = LOG_BURST, window: float = LOG_WINDOW):
        self.burst, self.window = burst, window
        self.start = -window
        self.count = self.dropped = 0

    def allow(self, now: float | None = None) -> tuple[bool, int]:
        """(log this line?, lines left out before it)."""
        now = time.monotonic() if now is None else now
        if now - self.start >= self.window:
            dropped, self.start, self.count, self.dropped = self.dropped, now, 0, 0
        else:
            dropped = 0
        if self.count < self.burst:
            self.count += 1
            return True, dropped
        self.dropped += 1
        return False, 0


_said = Bounded()


def say(text: str) -> None:
    """One line on stderr (the background simulator's log), bounded in rate."""
    ok, dropped = _said.allow()
    if not ok:
        return
    more = f" ({dropped} similar lines left out)" if dropped else ""
    print(f"lite6 sim: {text}{more}", file=sys.stderr, flush=True)


def request_failed(where: str, exc: BaseException) -> None:
    """A handler raised on a request: one bounded line, no traceback (the request is refused)."""
    say(f"a request on the {where} raised {type(exc).__name__}: {str(exc)[:200]}; refused")


class _Throttle(logging.Filter):
    """asyncio's own warnings (a peer that reset, a write after it left) at a bounded rate."""

    def __init__(self) -> None:
        super().__init__()
        self.bound = Bounded()

    def filter(self, record: logging.LogRecord) -> bool:
        return self.bound.allow()[0]


def throttle_asyncio_log() -> None:
    """Once per process: the asyncio logger passes a bounded number of lines."""
    log = logging.getLogger("asyncio")
    if not any(isinstance(f, _Throttle) for f in log.filters):
        log.addFilter(_Throttle())


def loop_exception(loop: Any, context: dict) -> None:
    """The event loop's handler for an exception nothing caught: one bounded line, no traceback."""
    exc = context.get("exception")
    what = f"{type(exc).__name__}: {str(exc)[:200]}" if exc is not None else context.get("message", "?")
    say(f"unexpected error in the server loop: {what}")
