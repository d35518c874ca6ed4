"""The controller's TCP ports, and how they move with the control port (docs/PROTOCOL.md §1, §14).

An arm listens on 502, pushes reports on 30001-30003, takes G-code on 504
(docs/PROTOCOL.md §16) and serves Studio's HTTP API on 18333 (docs/PROTOCOL.md §17).
A simulator served on another control port P moves every other port by P - 502, so
several can run at once without privileges; its admin port moves the same way.
"""

from __future__ import annotations

CONTROL_PORT = 502
# the report streams of a controller on CONTROL_PORT (docs/PROTOCOL.md §7)
REPORT_PORTS = {"normal": 30001, "rich": 30002, "develop": 30003}
GCODE_PORT = 504  # UFACTORY G-code, one line in, five bytes back (docs/PROTOCOL.md §16)
ADMIN_PORT = 30010  # a served simulator's loopback admin port (JSON lines); a real arm has none
STUDIO_PORT = 18333  # UFACTORY Studio's HTTP service: trajectory list and delete (docs/PROTOCOL.md §17)


def shifted(control_port: int) -> dict[str, int]:
    """The ports that go with `control_port`: "normal", "rich" and "develop" reports, "gcode", "studio"
    and "admin"."""
    shift = control_port - CONTROL_PORT
    ports = {stream: port + shift for stream, port in REPORT_PORTS.items()}
    ports["gcode"] = GCODE_PORT + shift
    ports["studio"] = STUDIO_PORT + shift
    ports["admin"] = ADMIN_PORT + shift
    return ports


# how far above the control port its highest shifted port lies (the admin port)
SPAN = max(ADMIN_PORT, GCODE_PORT, STUDIO_PORT, *REPORT_PORTS.values()) - CONTROL_PORT


def port_in_range(control_port: int, low: int, high: int) -> tuple[str, int] | None:
    """The first of `control_port`'s ports ("control", a report stream, "gcode", "studio",
    "admin") inside low..high (the kernel's ephemeral range), or None when all are outside."""
    for what, port in {"control": control_port, **shifted(control_port)}.items():
        if low <= port <= high:
            return what, port
    return None


def highest_safe_port(low: int) -> int:
    """The highest control port whose shifted ports all stay below `low` (the ephemeral range)."""
    return low - 1 - SPAN
