"""Timing helpers the benchmarks share."""

from __future__ import annotations

import time
from collections.abc import Callable


def best(fn: Callable[[], object], rounds: int = 3, clock: Callable[[], float] = time.perf_counter) -> float:
    """The fastest of `rounds` calls, in seconds: the figure least disturbed by a busy machine.
    `clock=time.process_time` counts this process's CPU only (preemption on a shared machine not)."""
    times = []
    for _ in range(rounds):
        t0 = clock()
        fn()
        times.append(clock() - t0)
    return min(times)
