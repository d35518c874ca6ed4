"""One progress line on stderr, rewritten in place (motion waits, G-code runs): a terminal only.

Redrawn at most every 0.2 s; cleared when done; a terminal that has gone (EIO after a hang-up)
is ignored, so a progress line can never stand between a command and stopping the arm.
"""

from __future__ import annotations

import time

TYPE_CHECKING = False
if TYPE_CHECKING:
    from .env import Environment

REDRAW_EVERY = 0.2  # s


class ProgressLine:
    def __init__(self, env: Environment, width: int = 72):
        self.env, self.width = env, width
        self.start = time.monotonic()
        self.last = 0.0
        self.shown = False

    def due(self) -> bool:
        """Time to redraw? (Callers skip measuring when it is not.)"""
        now = time.monotonic()
        if now - self.last < REDRAW_EVERY:
            return False
        self.last = now
        return True

    def elapsed(self) -> float:
        return time.monotonic() - self.start

    def show(self, text: str) -> None:
        self._write(f"\r  {text}   ")
        self.shown = True

    def finish(self) -> None:
        if self.shown:
            self._write("\r" + " " * self.width + "\r")

    def _write(self, text: str) -> None:
        try:
            self.env.stderr.write(text)
            self.env.stderr.flush()
        except OSError:
            pass


def bar(done: float, width: int = 20) -> str:
    """`[#####     ]` for a fraction done."""
    return "[" + ("#" * int(max(0.0, min(1.0, done)) * width)).ljust(width) + "]"
