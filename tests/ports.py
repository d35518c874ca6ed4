"""Free loopback ports for a simulator: a control port whose shifted report/admin ports are free too."""

from __future__ import annotations

import random
import socket

from lite6cli.protocol.ports import shifted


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
        port = rng.randrange(10000, 30000)
        wanted = [port, *shifted(port).values()]
        if all(_free(p) for p in wanted):
            return port
    raise RuntimeError("no free port set found")
