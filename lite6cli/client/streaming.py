"""Sending servo targets at a steady rate (servo mode), and the pacing that keeps it steady."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable, Sequence
from typing import Any


class Pacer:
    """Wakes on a fixed period: sleeps most of the way, then spins (sub-millisecond timing).

    When the OS did not run us for more than a period, the schedule shifts instead of
    firing the missed slots in a burst (which would jerk a real arm); `shifts` counts that.
    """

    def __init__(self, period: float):
        self.period = period
        self.start = time.perf_counter()
        self.ticks: list[float] = []
        self.shifts = 0

    def wait(self) -> float:
        deadline = self.start + len(self.ticks) * self.period
        while True:
            left = deadline - time.perf_counter()
            if left <= 0:
                break
            if left > 0.002:
                time.sleep(left - 0.0015)
        now = time.perf_counter()
        if now - deadline > self.period:
            self.shifts += 1
            self.start += now - deadline
        self.ticks.append(now)
        return now

    def stats(self) -> dict[str, Any]:
        """Achieved rate, mean period and p99 period jitter (ms) of the ticks so far."""
        periods = [b - a for a, b in zip(self.ticks, self.ticks[1:])]
        jitter = sorted(abs(p - self.period) for p in periods)
        span = self.ticks[-1] - self.ticks[0] if len(self.ticks) > 1 else 0.0
        return {
            "rate_achieved": round((len(self.ticks) - 1) / span, 3) if span else 0.0,
            "period_mean_ms": round(statistics.fmean(periods) * 1000, 4) if periods else None,
            "jitter_p99_ms": round(jitter[int(0.99 * (len(jitter) - 1))] * 1000, 4) if jitter else 0.0,
            "late_restarts": self.shifts,
        }


def stream_targets(arm, kind: str, targets: Sequence[Sequence[float]], rate: float,
                   progress: Callable[[int, Pacer], None] | None = None, pacer: Pacer | None = None) -> Pacer:
    """Send joint (rad) or pose (mm, rad) targets in servo mode at `rate` per second (on `pacer`'s
    clock: a rehearsal passes one that runs a simulator on instead of sleeping)."""
    # every target known before the first is sent: the whole stream is checked first (a refusal
    # sends nothing); each target is then checked again only if it is not the one checked
    arm.check_motion("servo_stream", {"kind": kind, "targets": targets})
    pacer = pacer or Pacer(1.0 / rate)
    for i, target in enumerate(targets):
        pacer.wait()
        send_servo(arm, kind, target)
        if progress is not None:
            progress(i, pacer)
    return pacer


def send_servo(arm, kind: str, target: Sequence[float]) -> None:
    """One servo-mode target: joints (rad) or a pose (mm, rad); the CLI's stream and the API's share it."""
    if kind == "joints":
        arm.move("move_servoj", {"joints": (*target[:6], 0.0), "speed": 0.0, "acc": 0.0, "mvtime": 0.0})
    else:
        arm.move("move_servo_cart", {"pose": tuple(target), "speed": 0.0, "acc": 0.0, "coord": 0.0})
