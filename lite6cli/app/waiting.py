"""Waiting for motion: a progress line on stderr for people, and Ctrl-C that really stops.

Every front end that waits for queued motion uses these (docs/ARCHITECTURE.md §3): no Click here."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from ..client.arm import Arm
from ..errors import EXIT_CONNECTION, ConnectionFailed, Interrupted, Lite6Error
from . import signals
from . import values as A
from .env import Environment
from .output import emit, format_value
from .progress import ProgressLine, bar
from .stop import stop_arm


def wait_for_motion(env: Environment, arm: Arm, *, target_pose: list[float] | None = None,
                    target_joints: list[float] | None = None, timeout: float | None = None) -> None:
    """Block until the queued motion is done.

    Ctrl-C or a signal sends a stop, confirms it and exits 128+N; a lost connection reconnects
    and stops the arm, or says plainly that it may still be moving.
    """
    show = _progress(env, target_pose, target_joints)
    try:
        arm.wait_motion(timeout=timeout, on_poll=show)
    except KeyboardInterrupt as exc:
        stop_after_interrupt(env, arm, exc)
    except Lite6Error as exc:
        if exc.exit_code != EXIT_CONNECTION:  # the controller's own error: it has stopped
            raise
        stop_after_lost_connection(env, arm, exc)
    finally:
        if show is not None:
            show.finish()


def stop_after_interrupt(env: Environment, arm: Arm, exc: BaseException | None = None) -> None:
    """Stop the arm after Ctrl-C (or a signal, `exc`), then end the command with 128+N."""
    how = signals.describe(exc) if exc is not None else "interrupted"
    code = signals.exit_code_of(exc) if exc is not None else None
    stopped, _ = stop_arm(arm, env.reconnect)  # before saying anything: the terminal may be gone
    env.info(f"{how}: stopping the arm...")
    if stopped:
        raise Interrupted(f"{how}; the arm is stopped (state 4)",
                          hint="`lite6 enable` makes it ready again", exit_code=code)
    raise Interrupted(f"{how}, but the arm did not confirm the stop: check it now!", exit_code=code)


def stop_after_lost_connection(env: Environment, arm: Arm, exc: Lite6Error) -> None:
    """The link failed (or the wait timed out) while the arm may be moving: stop it, or say so.

    The old connection is tried first, then a new one.
    """
    stopped, _ = stop_arm(arm, env.reconnect)
    env.info(f"{exc}: stopping the arm...")
    if stopped:
        raise ConnectionFailed(f"{exc}; the arm is stopped (state 4)",
                               hint="`lite6 enable` makes it ready again") from exc
    raise ConnectionFailed(f"{exc}; the arm could not be reached to stop it and may still be moving: "
                           "check it now!") from exc


class _Progress(ProgressLine):
    """How far the queued motion has to go, with a bar (a terminal only)."""

    def __init__(self, env: Environment, measure: Callable[[Arm], tuple[float, str]]):
        super().__init__(env, width=70)
        self.measure = measure
        self.first: float | None = None

    def __call__(self, arm: Arm, state: int) -> None:
        if not self.due():
            return
        left, unit = self.measure(arm)
        if self.first is None or left > self.first:
            self.first = left
        paused = "  (paused)" if state == 3 else ""
        self.show(f"moving {bar(1.0 - (left / self.first if self.first else 0.0))} {left:8.1f} {unit} to go  "
                  f"{self.elapsed():5.1f} s{paused}")


def _progress(env: Environment, target_pose, target_joints) -> _Progress | None:
    if not env.stderr_isatty or env.json or (target_pose is None and target_joints is None):
        return None
    if target_pose is not None:
        return _Progress(env, lambda arm: (math.dist(arm.pose()[:3], target_pose[:3]), "mm"))

    def joints_left(arm: Arm) -> tuple[float, str]:
        gap = max(abs(a - b) for a, b in zip(arm.joints(), target_joints))
        return (math.degrees(gap), "deg") if not env.radians else (gap, "rad")

    return _Progress(env, joints_left)


def finish(env: Environment, what: str, wait: bool, wait_timeout: float | None, *,
           target_pose=None, target_joints=None, extra: dict[str, Any] | None = None) -> None:
    """How a motion command ends: wait (unless --no-wait), then say where the arm is."""
    arm = env.arm()
    if wait:
        wait_for_motion(env, arm, target_pose=target_pose, target_joints=target_joints,
                        timeout=wait_timeout)
    data: dict[str, Any] = {"command": what, "waited": wait, **(extra or {})}
    if not arm.dry_run:
        data["joints"] = [round(v, 6) for v in A.joints_from_wire(env.units, arm.joints())]
        data["pose"] = [round(v, 6) for v in A.pose_from_wire(env.units, arm.pose())]
    unit = A.angle_unit(env.units)

    def human(e: Environment, d: dict[str, Any]) -> None:
        if "joints" not in d:
            e.stdout.write(f"{what}: frames shown above (dry run)\n")
            return
        verb = "done" if wait else "queued"
        e.stdout.write(f"{what} {verb}\n  joints ({unit})   {format_value(tuple(round(v, 3) for v in d['joints']))}\n"
                       f"  pose (mm, {unit}) {format_value(tuple(round(v, 3) for v in d['pose']))}\n")

    emit(env, data, human)
