"""`lite6 facts`: one document of everything a playbook branches on (docs/AUTOMATION.md §4).

Versions, serial numbers, state, mode, error and warning, the settings lite6 reads back (the
same values, order and units `lite6 set` and `lite6 apply` take, read by app/converge.py), the
motion limits, reduced mode and the IO. It reads only: nothing is written, no lease is taken.
"""

from __future__ import annotations

from typing import Any

from ..protocol import codes
from . import converge
from . import values as A
from .values import Units

TYPE_CHECKING = False
if TYPE_CHECKING:
    from ..client.arm import Arm

LIMIT_FIELDS = ("jerk", "min_acc", "max_acc", "min_speed", "max_speed")


def gather(arm: Arm, units: Units) -> dict[str, Any]:
    """Read the arm once over: a plain JSON-ready mapping (lengths mm, angles in `units`)."""
    from .. import __version__

    info = arm.info()
    st = arm.status()
    reading = converge.Reading(lambda: arm, units)
    rep = reading.report()
    from .settings import SETTINGS

    settings: dict[str, list[Any]] = {}
    for what in converge.READABLE:
        value = converge.current(reading, what)
        if value is not None:  # a switch as true/false, which `set` and `apply` take as on/off
            settings[what] = [bool(v) for v in value] if SETTINGS[what].metavar == "on|off" else value
    reduced = reading.reduced()
    limits = {"tcp": dict(zip(LIMIT_FIELDS, [round(v, 4) for v in rep.tcp_limits])),
              "joint": dict(zip(LIMIT_FIELDS, [round(A.angle_from_wire(units, v), 4) for v in rep.joint_limits]))}
    return {
        "lite6_version": __version__,
        "target": str(arm.target) if arm.target else None,
        "serial": info.get("arm_sn"), "box_serial": info.get("box_sn"), "model": info.get("model"),
        "version": info.get("text"), "firmware": ".".join(map(str, info["firmware"])) if info.get("firmware") else None,
        "state": st["state"], "state_name": codes.STATES.get(st["state"], codes.STATES[4]).name,
        "mode": st["mode"], "mode_name": codes.MODES[st["mode"]].name if st["mode"] in codes.MODES else "?",
        "error_code": st["error_code"], "error": codes.error(st["error_code"]).meaning if st["error_code"] else None,
        "warn_code": st["warn_code"], "warning": codes.warning(st["warn_code"]).meaning if st["warn_code"] else None,
        "ready": st["state"] in (0, 1, 2) and not st["error_code"],
        "cmdnum": st["cmdnum"],
        "joints": [round(v, 6) for v in A.joints_from_wire(units, st["joints"])],
        "pose": [round(v, 6) for v in A.pose_from_wire(units, st["pose"])],
        "tcp_offset": settings.get("tcp-offset"),
        "payload": {"mass": settings["tcp-load"][0], "center": settings["tcp-load"][1:]}
        if "tcp-load" in settings else None,
        "reduced_mode": bool(reduced.get("reduced_on")),
        "fence": bool(reduced["fence_on"]) if "fence_on" in reduced else None,
        "limits": limits,
        "io": {"controller": arm.controller_io(), "tool": arm.tool_io()},
        "settings": settings,
        "units": {"angles": A.angle_unit(units), "lengths": "mm"},
    }


def rows(doc: dict[str, Any], prefix: str = "") -> list[tuple[str, str]]:
    """The document as (field, value) rows for a terminal: nested mappings flattened with dots."""
    from .output import format_value

    out: list[tuple[str, str]] = []
    for key, value in doc.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out += rows(value, f"{name}.")
        elif isinstance(value, list):
            out.append((name, format_value(tuple(round(v, 4) if isinstance(v, float) else v for v in value))))
        else:
            out.append((name, "-" if value is None else format_value(value)))
    return out
