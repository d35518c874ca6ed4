"""Simulated time: real time scaled by a factor, or stepped by hand in tests."""

from __future__ import annotations

import time


class SimClock:
    """Simulated seconds = start + elapsed real seconds x speed."""

    def __init__(self, speed: float = 1.0, start: float = 0.0):
        if not speed > 0:
            raise ValueError("speed factor must be positive")
        self.speed = speed
        self._real0 = time.monotonic()
        self._sim0 = start

    def now(self) -> float:
        return self._sim0 + (time.monotonic() - self._real0) * self.speed

    def real_delay(self, sim_seconds: float) -> float:
        """Real seconds until `sim_seconds` of simulated time have passed."""
        return max(0.0, sim_seconds) / self.speed


class ManualClock:
    """A clock that moves only when told: tests get exact, repeatable time."""

    speed = 1.0

    def __init__(self, start: float = 0.0):
        self.t = start

    def now(self) -> float:
        return self.t

    def advance(self, seconds: float) -> None:
        self.t += seconds

    def real_delay(self, sim_seconds: float) -> float:
        return 0.0
