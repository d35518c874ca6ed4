"""Read a file descriptor until an answer is complete, the other end closes, or time runs out.

For a short answer awaited on a pipe or a terminal: a new background simulator's "ready PORT"
(app/simhost.py) and a terminal's cursor-position reply (repl/keys.py). Each wait is bounded by
select(), so a peer that never answers costs at most `timeout`. Plain modules only: simhost is
reached from a quick read (docs/ARCHITECTURE.md §2).
"""

from __future__ import annotations

import os
import select
import time

TYPE_CHECKING = False
if TYPE_CHECKING:
    from collections.abc import Callable


def read_until(fd: int, done: Callable[[bytes], bool], timeout: float, size: int = 4096) -> bytes:
    """What `fd` gives until `done(data)` holds, it reaches its end, or `timeout` seconds pass."""
    data = b""
    deadline = time.monotonic() + timeout
    while not done(data):
        left = deadline - time.monotonic()
        if left <= 0 or not select.select([fd], [], [], left)[0]:
            break
        chunk = os.read(fd, size)
        if not chunk:
            break
        data += chunk
    return data
