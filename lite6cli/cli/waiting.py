"""Waiting for motion: a progress line on stderr for people, and Ctrl-C that really stops."""

from __future__ import annotations

import math
import time
from collections.abc import Callable

from ..app.env import Environment
from ..client.arm import Arm
from ..errors import Interrupted


def wait_for_motion(env: Environment, arm: Arm, *, target_pose: list[float] | None = None,
                    target_joints: list[float] | None = None, timeout: float | None = None) -> None:
    """Block until the queued motion is done; Ctrl-C sends a stop, confirms it, exits 130."""
    show = _progress(env, target_pose, target_joints)
    try:
        arm.wait_motion(timeout=timeout, on_poll=show)
    except KeyboardInterrupt:
        stop_after_interrupt(env, arm)
    finally:
        if show is not None:
            show.finish()


def stop_after_interrupt(env: Environment, arm: Arm) -> None:
    env.info("interrupted: stopping the arm...")
    stopped = arm.stop()
    if stopped:
        raise Interrupted("interrupted; the arm is stopped (state 4)",
                          hint="`lite6 enable` makes it ready again")
    raise Interrupted("interrupted, but the arm did not confirm the stop: check it now!")


class _Progress:
    """One line on stderr, rewritten in place, only when stderr is a terminal."""

    def __init__(self, env: Environment, measure: Callable[[Arm], tuple[float, str]]):
        self.env, self.measure = env, measure
        self.start = time.monotonic()
        self.first: float | None = None
        self.last = 0.0
        self.shown = False

    def __call__(self, arm: Arm, state: int) -> None:
        now = time.monotonic()
        if now - self.last < 0.2:
            return
        self.last = now
        left, unit = self.measure(arm)
        if self.first is None or left > self.first:
            self.first = left
        done = 1.0 - (left / self.first if self.first else 0.0)
        bar = "#" * int(done * 20)
        paused = "  (paused)" if state == 3 else ""
        self.env.stderr.write(f"\r  moving [{bar:<20}] {left:8.1f} {unit} to go  "
                              f"{now - self.start:5.1f} s{paused}   ")
        self.env.stderr.flush()
        self.shown = True

    def finish(self) -> None:
        if self.shown:
            self.env.stderr.write("\r" + " " * 70 + "\r")
            self.env.stderr.flush()


def _progress(env: Environment, target_pose, target_joints) -> _Progress | None:
    if not env.stderr_isatty or env.json or (target_pose is None and target_joints is None):
        return None
    if target_pose is not None:
        return _Progress(env, lambda arm: (math.dist(arm.pose()[:3], target_pose[:3]), "mm"))

    def joints_left(arm: Arm) -> tuple[float, str]:
        gap = max(abs(a - b) for a, b in zip(arm.joints(), target_joints))
        return (math.degrees(gap), "deg") if not env.radians else (gap, "rad")

    return _Progress(env, joints_left)
