"""Free loopback ports for a simulator: a control port whose shifted report/admin ports are free too."""

from __future__ import annotations

import random
import socket

from lite6cli.protocol.ports import highest_safe_port, shifted
from lite6cli.sim.daemon import LOWEST_PORT, ephemeral_start


def _free(port: int) -> bool:
    with socket.socket() as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            s.bind(("127.0.0.1", port))
        except OSError:
            return False
    return True


def free_control_port(rng: random.Random | None = None) -> int:
    rng = rng or random.Random()
    for _ in range(200):
        # below the ephemeral range, as `lite6 sim serve --port` insists (docs/DESIGN.md §3)
        port = rng.randrange(LOWEST_PORT, highest_safe_port(ephemeral_start()) + 1)
        wanted = [port, *shifted(port).values()]
        if all(_free(p) for p in wanted):
            return port
    raise RuntimeError("no free port set found")
