"""The shell's one connection: opened on first use, held for the session, marked lost when a
line or the status bar sees it fail, reopened (saying so) on next use; and the stop that rides it.

Kept apart from the line dispatch (repl/session.py): what a line runs and how the connection is
kept are two jobs (docs/ARCHITECTURE.md §1).
"""

from __future__ import annotations

import contextlib
import threading
from collections.abc import Callable
from typing import TYPE_CHECKING

from ..app.env import Environment
from ..errors import ConnectionFailed, Lite6Error

if TYPE_CHECKING:
    from ..client.arm import Arm
    from ..client.targets import Target


class Link:
    """The held connection to the session's target. `notify` says what happened to it (the shell
    replaces its notifier while a prompt is shown, so it is looked up on every message)."""

    def __init__(self, env: Environment, notify: Callable[[str], None]):
        self.base = env
        self.dry_run = env.dry_run
        self.notify = notify
        self._arm: Arm | None = None
        self._lost: str | None = None
        self._lock = threading.RLock()
        self._target: Target | None = None

    @property
    def target(self) -> Target:
        if self._target is None:
            from ..client.targets import resolve_target

            self._target = resolve_target(self.base.robot, self.base.environ, self.base.config)
        return self._target

    def describe_target(self) -> str:
        try:
            return str(self.target) if not self.dry_run else "dry run"
        except Lite6Error:
            return str(self.base.robot)

    def arm(self) -> Arm:
        """The held connection; opened on first use and again (with a message) after it dropped."""
        with self._lock:
            if self._arm is not None and self._lost is None:
                return self._arm
            reason = self._lost
            if self._arm is not None:
                old, self._arm = self._arm, None
                with contextlib.suppress(Exception):
                    old.conn.close()
            if reason is not None:
                self.notify(f"lite6: connection to {self.describe_target()} lost ({reason}); reconnecting...")
            from ..app.connect import open_arm

            arm = open_arm(self.base)
            if not arm.dry_run:
                arm.conn.start_keepalive()
            self._arm, self._lost = arm, None
            if reason is not None:
                self.notify(f"lite6: reconnected to {self.describe_target()}")
            return arm

    def current_arm(self) -> Arm | None:
        """The held arm if it is up; never connects."""
        return self._arm if self._lost is None else None

    def mark_lost(self, reason: str) -> None:
        if self._arm is not None and self._lost is None:
            self._lost = reason

    @property
    def lost(self) -> str | None:
        return self._lost

    def check(self) -> None:
        """After a connection error: is the link gone? Then reconnect now, saying so."""
        arm = self._arm
        if arm is None or arm.dry_run:
            return
        if self._lost is None:
            try:
                arm.conn.request("get_state", timeout=min(1.0, arm.conn.timeout))
                return
            except ConnectionFailed as exc:
                self.mark_lost(str(exc))
        try:
            self.arm()
        except Lite6Error as exc:
            self.notify(f"lite6: cannot reconnect yet: {exc}; the next command tries again")

    def can_share(self, env: Environment) -> bool:
        """May this line use the held connection? Not for a dry run of its own (the target is pinned)."""
        return bool(env.dry_run) == bool(self.dry_run)

    def is_own_target(self, robot: str) -> bool:
        """Does `robot` (typed as `-r` on a line) name the session's own target?"""
        if robot == self.base.robot:
            return True
        from ..client.targets import resolve_target

        try:
            return resolve_target(robot, self.base.environ, self.base.config) == self.target
        except Lite6Error:
            return False

    def emergency_stop(self, why: str = "stop key") -> bool:
        """SET_STATE 4 now and confirm it (any thread: requests are serialised by the connection)."""
        arm = self.current_arm()
        if arm is None:
            self.notify(f"lite6: {why}: not connected, nothing to stop")
            return False
        try:
            stopped = arm.stop()
        except Lite6Error as exc:
            self.notify(f"lite6: {why}: the stop was not confirmed: {exc}. CHECK THE ARM!")
            return False
        self.notify(f"lite6: {why}: the arm is stopped (state 4)" if stopped
                    else f"lite6: {why}: the arm did not confirm the stop. CHECK THE ARM!")
        return stopped

    def stop_if_moving(self) -> None:
        """Ctrl-C outside a motion wait (which stops by itself): stop anything still moving."""
        arm = self.current_arm()
        if arm is None or arm.dry_run:
            return
        try:
            state = arm.state()
            moving = state == 1 or (state in (0, 2) and arm.request("get_cmdnum").params["cmdnum"] > 0)
        except Lite6Error:
            return
        if moving:
            self.emergency_stop("interrupted")

    def close(self, error: Callable[[str, str | None, str], None]) -> None:
        """Close the held connection; what goes wrong is told to `error(message, hint, kind)`."""
        with self._lock:
            arm, self._arm = self._arm, None
        if arm is None:
            return
        try:
            arm.conn.close()
        except Lite6Error as exc:  # e.g. the simulator's state file could not be written
            error(str(exc), exc.hint, exc.kind)
        except OSError as exc:
            error(f"closing the connection: {exc}", None, "error")
