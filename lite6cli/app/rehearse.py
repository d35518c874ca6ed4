"""A move rehearsed on a throwaway simulated arm: does its whole path run, not only its end?

The controller's check-only answer (docs/PROTOCOL.md §6.3) judges where a move ends; a
straight line whose end is reachable can still cross a joint limit on the way. `path_fails`
copies the target's joints and settings to a throwaway in-process simulator (the one `recipe
check` rehearses on, sim/embedded.py, started as app/startpoint.py reads and seeds it), sends
the same request there, runs it in simulated time and says where, and why, it stops. Every front
end that answers "can it?" calls this (the CLI's --check-only, and so the shell).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from ..client.arm import Arm
from ..client.connection import Connection
from ..client.transport import EmbeddedTransport
from ..errors import Lite6Error
from ..protocol import codes
from ..sim.embedded import EmbeddedSim
from .startpoint import read, seed

MOST_SECONDS = 3600.0  # of simulated motion: a check-only move longer than this is not rehearsed further


def path_fails(arm: Arm, send: Callable[[Arm], Any]) -> dict[str, Any] | None:
    """None when `send` (the same request, made on the throwaway) runs to its end; else where it
    stopped: the error's code, name and message, the TCP pose there (mm, rad; user frame) and the
    distance travelled from the start (mm)."""
    start = read(arm)
    sim = EmbeddedSim.throwaway(start.joints, name="check-only")
    rehearsal = Arm(Connection(EmbeddedTransport(sim), 3.0)).connect()
    seed(rehearsal, start)
    rehearsal.set_mode(start.mode if start.mode in (0, 1, 2) else 0, ready=False)  # ready, as the target is
    rehearsal.enable()
    rehearsal.set_state(0)
    first = sim.tcp_pose()
    try:
        send(rehearsal)
    except Lite6Error as exc:  # refused at once: the controller's own answer already says so
        return {"error": getattr(exc, "code", None) or 0, "name": "refused", "message": str(exc),
                "pose": first, "travelled": 0.0}
    sim.run_until_idle(limit=MOST_SECONDS)
    err = sim.error_code
    if not err:
        return None
    message, _hint = rehearsal.describe_codes(err, 0)
    at = sim.tcp_pose()
    return {"error": err, "name": codes.error(err).name, "message": message, "pose": at,
            "travelled": math.dist(first[:3], at[:3])}
