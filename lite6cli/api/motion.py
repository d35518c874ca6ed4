"""`Motion`: the handle a move returns (docs/API.md §2): wait for it, stop it, ask if it is done."""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

from ..app import moves as M
from ..app import values as A
from .errors import translated
from .pose import Joints, Pose

if TYPE_CHECKING:
    from .arm import Arm


class Motion:
    """A move that was sent. `wait()` blocks until it is done (finite default timeout);
    `stop()` stops the arm. `detach=True` motions are not stopped when the connection ends."""

    def __init__(self, arm: Arm, index: int, target: Pose | Joints | None, expected_end: float,
                 detach: bool) -> None:
        self._arm = arm
        self.index = index
        self.target = target  # where it ends (mm/deg), None when it is not known (a dry run)
        self.expected_end = expected_end  # time.monotonic() by which it should be done
        self.detach = detach

    @property
    def done(self) -> bool:
        """Whether it has finished (asked now: the count of queued commands)."""
        if self.index not in self._arm._shared.live and not self.detach:
            return True
        with translated():
            later = self._arm._sent - self.index
            c = self._arm._client
            left = c.request("get_cmdnum").params["cmdnum"]
            finished = bool(left <= later and (later or c.state() != 1))
        if finished:
            self._arm._finished(self.index)
        return finished

    def default_timeout(self) -> float:
        """The wait a move gets unless told: from its own length (app/moves.py default_timeout)."""
        return M.default_timeout(max(0.0, self.expected_end - time.monotonic()))

    def wait(self, timeout: float | None = None) -> None:
        """Block until it is done. Past `timeout` seconds (default: from the move's length) the arm
        is stopped and MotionTimeout raised; Ctrl-C or SIGTERM stops the arm and raises Interrupted;
        a lost link stops the arm over a new connection, or says it may still be moving (the CLI's
        wait: app/waiting.py)."""
        if timeout is not None:
            with translated():
                timeout = A.setting_number("timeout", timeout, 0.0, A.MAX_TIMEOUT, "s", low_open=True)
        self._arm._wait(self.index, self.default_timeout() if timeout is None else timeout)

    def stop(self) -> None:
        """Stop the arm (every queued motion: the controller has one queue)."""
        self._arm.stop()

    def __repr__(self) -> str:
        return f"Motion(#{self.index}, target={self.target!r})"
