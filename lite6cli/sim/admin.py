"""Out-of-band control of a simulator: fault injection, input levels, status.

Requests are JSON objects, e.g. {"fault": "estop"}, {"fault": "servo", "joint": 2},
{"set": {"tool_inputs": 1, "object_present": 1}}, {"guide": [j1..j6 rad]} (hand-guiding in
teach mode), {"status": true}; each reply is
{"ok": true, ...} or {"ok": false, "error": "..."}.
"""

from __future__ import annotations

import json
from typing import Any

from .faults import inject
from .model import Controller

# inputs a test (or a user rehearsing) may set: name -> (attribute of IOState, type check)
SETTABLE = {
    "tool_inputs": int, "controller_inputs": int, "object_present": int,
    "tool_analog": list, "analog_in": list,
}


def set_inputs(ctl: Controller, values: dict[str, Any]) -> None:
    for name, value in values.items():
        kind = SETTABLE.get(name)
        if kind is None:
            raise ValueError(f"cannot set {name!r}; settable: {', '.join(SETTABLE)}")
        if kind is list:
            if not (isinstance(value, list) and len(value) == 2 and all(isinstance(v, int) for v in value)):
                raise ValueError(f"{name} takes two raw integers")
            value = tuple(value)
        elif not isinstance(value, int):
            raise ValueError(f"{name} takes an integer")
        setattr(ctl.s.io, name, value)
    ctl.changed()


def guide(ctl: Controller, joints_rad: list[float]) -> None:
    """Hand-guiding in teach mode (2): the arm goes where the hand takes it, within its limits."""
    if ctl.s.mode != 2:
        raise ValueError("hand-guiding needs teach mode (2)")
    if len(joints_rad) != 6:
        raise ValueError("six joint angles (rad) are needed")
    for i, (q, (lo, hi)) in enumerate(zip(joints_rad, ctl.joint_limits())):
        if not lo <= q <= hi:
            raise ValueError(f"J{i + 1} would leave its limits")
    ctl.set_joints(joints_rad)
    ctl.changed()


def handle(ctl: Controller, req: dict[str, Any]) -> dict[str, Any]:
    ctl.advance()
    if "fault" in req:
        return {"ok": True, "message": inject(ctl, str(req["fault"]), req.get("value"), req.get("joint"))}
    if "set" in req:
        set_inputs(ctl, dict(req["set"]))
        return {"ok": True}
    if "guide" in req:
        guide(ctl, [float(v) for v in req["guide"]])
        return {"ok": True, "joints": list(ctl.s.joints)}
    if "status" in req:
        return {"ok": True, "status": ctl.describe()}
    raise ValueError("request needs one of: fault, set, status")


def handle_line(ctl: Controller, line: bytes) -> bytes:
    try:
        req = json.loads(line)
        if not isinstance(req, dict):
            raise ValueError("a JSON object is expected")
        reply = handle(ctl, req)
    except (ValueError, TypeError) as exc:
        reply = {"ok": False, "error": str(exc)}
    return json.dumps(reply).encode()
