"""Out-of-band control of a simulator: faults, inputs, the object sensor, hands, timed scripts.

Requests are JSON objects, one action each; each reply is {"ok": true, ...} or
{"ok": false, "error": "..."}:

- {"fault": "estop"}, {"fault": "servo", "joint": 2, "value": 23}  (sim/faults.py)
- {"fault": "lose-reply", "register": "move_line", "how": "silence" | "garbage" | "tid" | "length"}:
  the next request to that register is carried out and its reply lost
- {"input": {"io": "controller" | "tool", "pin": 3, "value": 1}}  a digital input level
- {"analog": {"io": "controller" | "tool", "pin": 0, "volts": 4.5}}  an analog input
- {"object": 1}  an object under the vacuum cup / between the gripper fingers (or 0: none)
- {"guide": [j1..j6 rad]}, {"guide_pose": [x, y, z mm, roll, pitch, yaw rad]}  hand-guiding,
  in teach mode only (the pose is in the user's frame, as the arm reports it)
- {"set": {"tool_inputs": 1, ...}}  raw IOState fields (tests)
- {"modbus": {"unit": 2, "baud": 115200, "input": {"0": 42}, ...}}  the tool's Modbus-RTU device
  (sim/modbus_device.py; {} changes nothing): the reply shows the device
- {"scene": {"margin": 10, "objects": {...}}}  keep-out volumes (docs/KINEMATICS.md §8): a move that
  reaches one stops with error 31, as on a collision ({"scene": null} removes them)
- {"status": true}
- any action with "after": S runs S simulated seconds later, on the simulator's own clock;
  {"script": [{"after": S, "input": ...}, ...]} schedules several at once, each S from now.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from typing import Any

from ..protocol import toolio
from . import modbus_device
from .faults import inject
from .model import Controller

# inputs a test may set raw: name -> type check
SETTABLE = {
    "tool_inputs": int, "controller_inputs": int, "object_present": int,
    "tool_analog": list, "analog_in": list,
}
# io -> (number of digital inputs, IOState word, analog inputs, full scale V, IOState analog field)
_IO = {
    "controller": (toolio.CONTROLLER_INPUTS, "controller_inputs", 2, toolio.CONTROLLER_ANALOG_FULL_SCALE, "analog_in"),
    "tool": (toolio.TOOL_INPUTS, "tool_inputs", 2, toolio.TOOL_ANALOG_FULL_SCALE, "tool_analog"),
}
ACTIONS = ("fault", "input", "analog", "object", "guide", "guide_pose", "modbus", "scene", "set")
MAX_AFTER = 7 * 24 * 3600.0  # s: a week of simulated time is the furthest an input is scheduled
MAX_SCRIPT = 1000  # actions in one script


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


def _guided(ctl: Controller, values: list[float], needed: str) -> None:
    """Hand-guiding needs teach mode (2) and six finite numbers (`needed` says which)."""
    if ctl.s.mode != 2:
        raise ValueError("hand-guiding needs teach mode (2): `lite6 mode set teach`")
    if len(values) != 6 or not all(math.isfinite(v) for v in values):
        raise ValueError(needed)


def guide(ctl: Controller, joints_rad: list[float]) -> None:
    """Hand-guiding in teach mode (2): the arm goes where the hand takes it, within its limits."""
    _guided(ctl, joints_rad, "six joint angles (rad) are needed")
    for i, (q, (lo, hi)) in enumerate(zip(joints_rad, ctl.joint_limits())):
        if not lo <= q <= hi:
            raise ValueError(f"J{i + 1} would leave its limits")
    ctl.set_joints(joints_rad)
    ctl.changed()


def guide_pose(ctl: Controller, pose_user: list[float]) -> None:
    """Hand-guiding the TCP to a pose (user frame): the joints nearest the present ones that reach it."""
    _guided(ctl, pose_user, "a pose is six numbers (mm, rad)")
    q = ctl.ik_base(ctl.to_base(pose_user))
    if q is None:
        raise ValueError("the arm cannot reach that pose within its joint limits")
    guide(ctl, [float(v) for v in q])


def load_scene(data: Any) -> Any:
    """A keep-out scene from its parsed document; ValueError (kinematics.keepout.SceneError) names
    the key that is wrong."""
    from ..kinematics import keepout

    return keepout.parse(data)


def set_scene(ctl: Controller, scene: Any) -> dict[str, Any]:
    ctl.scene = scene if scene.objects else None
    ctl.scene_checked_at = None  # test the arm against them at the next tick
    return {"scene": scene.names(), "margin": scene.margin}


def _integer(value: Any, what: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise ValueError(f"{what} must be an integer")
    return value


def _io(spec: Any) -> tuple[str, int]:
    if not isinstance(spec, dict) or spec.get("io") not in _IO:
        raise ValueError("io must be 'controller' or 'tool'")
    return spec["io"], _integer(spec.get("pin"), "pin")


def set_digital_input(ctl: Controller, io: str, pin: int, value: int) -> None:
    word = _IO[io][1]
    bits = getattr(ctl.s.io, word)
    setattr(ctl.s.io, word, (bits | (1 << pin)) if value else (bits & ~(1 << pin)))
    ctl.changed()


def set_analog_input(ctl: Controller, io: str, pin: int, raw: int) -> None:
    field = _IO[io][4]
    levels = list(getattr(ctl.s.io, field))
    levels[pin] = raw
    setattr(ctl.s.io, field, tuple(levels))
    ctl.changed()


def set_object(ctl: Controller, present: int) -> None:
    ctl.s.io.object_present = present
    ctl.changed()


def _floats(value: Any, n: int, what: str) -> list[float]:
    if (not isinstance(value, list) or len(value) != n
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)):
        raise ValueError(f"{what} takes {n} numbers")
    return [float(v) for v in value]


def action(ctl: Controller, req: dict[str, Any]) -> Callable[[], Any]:
    """Check one action request now; the returned callable applies it (now, or when scheduled)."""
    kinds = [k for k in ACTIONS if k in req]
    if len(kinds) != 1:
        raise ValueError(f"one action is needed: one of {', '.join(ACTIONS)}")
    kind, arg = kinds[0], req[kinds[0]]
    if kind == "fault":
        return lambda: {"message": inject(ctl, str(arg), req.get("value"), req.get("joint"),
                                          req.get("register"), req.get("how"))}
    if kind == "input":
        io, pin = _io(arg)
        count = _IO[io][0]
        if not 0 <= pin < count:
            raise ValueError(f"{io} input pin must be 0-{count - 1}")
        value = _integer(arg.get("value"), "value")
        if value not in (0, 1):
            raise ValueError("a digital input is 0 or 1")
        return lambda: set_digital_input(ctl, io, pin, value)
    if kind == "analog":
        io, pin = _io(arg)
        _, _, count, full, _ = _IO[io]
        if not 0 <= pin < count:
            raise ValueError(f"{io} analog input pin must be 0-{count - 1}")
        volts = arg.get("volts")
        if isinstance(volts, bool) or not isinstance(volts, (int, float)) or not 0 <= volts <= full:
            raise ValueError(f"{io} analog inputs take 0-{full:g} V")
        raw = toolio.analog_to_raw(float(volts), full)
        return lambda: set_analog_input(ctl, io, pin, raw)
    if kind == "object":
        present = _integer(arg, "object")
        if present not in (0, 1):
            raise ValueError("object is 0 (none) or 1 (present)")
        return lambda: set_object(ctl, present)
    if kind == "guide":
        joints = _floats(arg, 6, "guide")
        return lambda: guide(ctl, joints)
    if kind == "modbus":
        modbus_device.changes(ctl, arg)  # checked now; worked out again when applied (tables move on)
        return lambda: {"modbus": modbus_device.apply(ctl, modbus_device.changes(ctl, arg))}
    if kind == "guide_pose":
        pose = _floats(arg, 6, "guide_pose")
        return lambda: guide_pose(ctl, pose)
    if kind == "scene":
        scene = load_scene(arg)
        return lambda: set_scene(ctl, scene)
    values = dict(arg)
    return lambda: set_inputs(ctl, values)


def _after(req: dict[str, Any]) -> float | None:
    after = req.get("after")
    if after is None:
        return None
    if isinstance(after, bool) or not isinstance(after, (int, float)) or not 0 <= after <= MAX_AFTER:
        raise ValueError(f"after is 0-{MAX_AFTER:g} simulated seconds")
    return float(after)


def schedule(ctl: Controller, items: list[Any]) -> list[float]:
    """Check every item first (all or nothing), then schedule each; their simulated times."""
    if not isinstance(items, list) or not 1 <= len(items) <= MAX_SCRIPT:
        raise ValueError(f"a script is a list of 1-{MAX_SCRIPT} actions")
    checked = []
    for i, item in enumerate(items):
        if not isinstance(item, dict):
            raise ValueError(f"script item {i + 1}: an object is expected")
        try:
            checked.append((_after(item) or 0.0, action(ctl, item)))
        except ValueError as exc:
            raise ValueError(f"script item {i + 1}: {exc}") from None
    times = []
    for after, act in checked:
        ctl.schedule(ctl.now + after, act)
        times.append(ctl.now + after)
    return times


def handle(ctl: Controller, req: dict[str, Any]) -> dict[str, Any]:
    ctl.advance()
    if "status" in req:
        return {"ok": True, "status": {**ctl.describe(), "scheduled": len(ctl.scheduled),
                                       "schedule_errors": list(ctl.schedule_errors),
                                       "object_present": ctl.s.io.object_present,
                                       "estop_pressed": ctl.s.estop_pressed}}
    if "loaded_trajectory" in req:  # the samples a playback would follow (lite6's keep-out check reads them)
        return {"ok": True, "samples": ctl.loaded_trajectory}
    if "script" in req:
        times = schedule(ctl, req["script"])
        return {"ok": True, "scheduled": len(times), "at": times, "now": ctl.now}
    after = _after(req)
    act = action(ctl, req)
    if after is not None:
        ctl.schedule(ctl.now + after, act)
        return {"ok": True, "scheduled": 1, "at": [ctl.now + after], "now": ctl.now}
    result = act() or {}
    return {"ok": True, **result, "joints": list(ctl.s.joints), "now": ctl.now}


def authenticate(line: bytes, token: str | None) -> bytes | None:
    """None when the request carries the simulator's token (or none is asked: in process);
    else the refusal to send back (docs/DESIGN.md §3: the channel is its owner's alone)."""
    import hmac

    from .guard import loads

    if token is None:
        return None
    try:
        req = loads(line)
    except ValueError:
        req = None
    given = req.get("token") if isinstance(req, dict) else None
    if isinstance(given, str) and hmac.compare_digest(given.encode(), token.encode()):
        return None
    return json.dumps({"ok": False, "error": "refused: the admin channel needs this simulator's token, "
                       "which only its owner can read (sim/admin_token.py)"}).encode()


def handle_line(ctl: Controller, line: bytes) -> bytes:
    from .guard import loads

    try:
        req = loads(line)
        if not isinstance(req, dict):
            raise ValueError("a JSON object is expected")
        reply = handle(ctl, req)
    except (ValueError, TypeError, OverflowError) as exc:
        reply = {"ok": False, "error": str(exc)}
    return json.dumps(reply).encode()
