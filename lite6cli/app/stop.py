"""Stopping the arm when a command ends early, over a fresh connection when the old one is gone."""

from __future__ import annotations

from collections.abc import Callable

from ..errors import ConnectionFailed, Lite6Error, SimulatorGone
from . import signals

TYPE_CHECKING = False
if TYPE_CHECKING:
    from ..client.arm import Arm


def stop_arm(arm: Arm | None, reconnect: Callable[[], Arm] | None) -> tuple[bool, Arm | None]:
    """Stop and confirm; (confirmed, the arm to use from now on). Further signals wait meanwhile."""
    with signals.stopping():
        if arm is not None:
            try:
                return arm.stop(), arm
            except Lite6Error:
                pass
        if reconnect is None:
            return False, arm
        try:
            fresh = reconnect()
            return fresh.stop(), fresh
        except Lite6Error:
            return False, arm


# The words for a link lost while the arm may be moving, the same for every front end
# (docs/DESIGN.md §3): after a wait that lost its link and after a motion request that got no
# readable reply alike.
STOPPED = "the arm is stopped (state 4)"
UNREACHED = "the arm could not be reached to stop it and may still be moving: check it now!"
STOPPED_HINT = "`lite6 enable` makes it ready again"


def after_lost_link(arm: Arm | None, reconnect: Callable[[], Arm] | None,
                    exc: Lite6Error) -> tuple[ConnectionFailed, Arm | None]:
    """Stop the arm over the old connection if it is still open, else a fresh one; the error to
    end with (exit 3) and the arm to use from now on."""
    stopped = None
    with signals.stopping():
        if arm is not None and not arm.conn.closed:  # a lost reply closed it: not to be trusted
            try:
                stopped = arm.stop()
            except Lite6Error:
                pass
        if stopped is None and reconnect is not None:
            try:
                arm = reconnect()
                stopped = arm.stop()
            except SimulatorGone as gone:  # stopped meanwhile: its arm with it, none is started
                return _moving(ConnectionFailed(f"{exc}; {gone}"), False), None
            except Lite6Error:
                pass
    if stopped:
        return _moving(ConnectionFailed(f"{exc}; {STOPPED}", hint=STOPPED_HINT), False), arm
    return _moving(ConnectionFailed(f"{exc}; {UNREACHED}", hint=exc.hint), True), arm


def _moving(error: ConnectionFailed, may_be: bool) -> ConnectionFailed:
    """The error, saying whether the arm may still be moving (the Python API's ConnectionLost)."""
    error.may_be_moving = may_be  # type: ignore[attr-defined]
    return error
