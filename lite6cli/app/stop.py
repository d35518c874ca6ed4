"""Stopping the arm when a command ends early, over a fresh connection when the old one is gone."""

from __future__ import annotations

from collections.abc import Callable

from ..errors import Lite6Error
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
