"""Velocity commands (modes 4 and 5), checked: what `lite6 velocity` and a recipe's `velocity:` send.

Speeds are as typed (deg/s, or rad/s with radians; mm/s for the TCP) and become one motion
register call; a duration makes the controller stop by itself after it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from . import values as A
from .values import Units

JOINT_MODE, CARTESIAN_MODE = 4, 5
MAX_DURATION = 3600.0  # s, as `lite6 velocity --duration` takes


def joint(units: Units, speeds: Sequence[float], duration: float | None,
          sync: bool = True) -> tuple[str, dict[str, Any]]:
    """Six joint speeds, each within the joint speed limit: in sync (every joint accelerates and
    decelerates together), or each on its own (the SDK's is_sync=False)."""
    for i, v in enumerate(speeds):
        A.joint_speed(units, abs(v) or 1e-6, f"V{i + 1}")
    w = [A.angle_to_wire(units, v) for v in speeds]
    return "vc_set_jointv", {"joint_speeds": (*w, 0.0), "sync": int(sync), "duration": duration}


def cartesian(units: Units, speeds: Sequence[float], tool: bool, duration: float | None) -> tuple[str, dict[str, Any]]:
    """TCP velocity: mm/s within the TCP speed limit, angular rates within the joint speed limit."""
    A.tcp_speed(math.sqrt(sum(v * v for v in speeds[:3])) or 1e-6, "VX VY VZ")
    for i, v in enumerate(speeds[3:]):
        A.joint_speed(units, abs(v) or 1e-6, ("WX", "WY", "WZ")[i])
    w = [*speeds[:3], *(A.angle_to_wire(units, v) for v in speeds[3:])]
    return "vc_set_cartv", {"speeds": tuple(w), "coord": 1 if tool else 0, "duration": duration}


def zero(mode: int) -> tuple[str, dict[str, Any]]:
    """The command that stops the velocity of `mode` (the mode stays)."""
    if mode == CARTESIAN_MODE:
        return "vc_set_cartv", {"speeds": (0.0,) * 6, "coord": 0}
    return "vc_set_jointv", {"joint_speeds": (0.0,) * 7, "sync": 1}
