"""The client side of a served simulator's admin port (sim/admin.py answers it).

Kept apart from the simulator itself so that `lite6 sim fault --target tcp://...`
loads neither the controller model nor numpy just to send one line.
"""

from __future__ import annotations

import json
import socket
from typing import Any

from ..protocol.ports import shifted


def admin_request(host: str, control_port: int, request: dict[str, Any], timeout: float = 3.0,
                  token: str | None = None) -> dict[str, Any]:
    """Send one JSON request to the admin port of the simulator serving `control_port`; its reply.

    The request carries the simulator's token (`token`, else the one its owner's runtime folder
    holds for that port: sim/admin_token.py). Raises OSError when nothing listens there.
    """
    from . import admin_token

    token = token or admin_token.read(control_port)
    if token is not None:
        request = {**request, "token": token}
    with socket.create_connection((host, shifted(control_port)["admin"]), timeout=timeout) as sock:
        sock.sendall(json.dumps(request).encode() + b"\n")
        data = b""
        while not data.endswith(b"\n"):
            chunk = sock.recv(65536)
            if not chunk:
                break
            data += chunk
    return json.loads(data or b"{}")
