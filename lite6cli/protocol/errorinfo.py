"""Error details: which joint or limit caused errors 23, 24, 31, 37, 38, 54 and 60.

The controller keeps them for the error it is in and answers them through
GET_COMMON_INFO (234, fw >= 2.3.0) with an info type per error, in the layouts the
vendor SDK reads (docs/PROTOCOL.md §6.12). Declared once for both sides of the wire:
the client decodes with these and the simulator encodes its own errors' details.
Values stay in wire units (rad, rad/s, N*m, mm/s); the front ends convert.
"""

from __future__ import annotations

import struct

# controller error code -> the info type that explains it
INFO_TYPES = {31: 101, 37: 102, 23: 103, 24: 104, 60: 105, 38: 106, 54: 107}
ANGLE_SLOTS = 7  # 103 and 106 carry one angle per joint of the largest arm, a bit mask naming the joints

# info type -> little-endian layout (u8 joint id or bit mask, then fp32 values)
LAYOUTS = {101: "<Bff", 102: "<Bf", 103: "<B7f", 104: "<Bf", 105: "<ff", 106: "<B7f", 107: "<Bff"}
KINDS = {101: "collision", 102: "payload", 103: "joint-limit", 104: "joint-speed", 105: "tcp-speed",
         106: "joint-hard-limit", 107: "force-torque-collision"}

TYPE_CHECKING = False
if TYPE_CHECKING:
    from typing import Any


def size(info_type: int) -> int:
    """Bytes of the answer to `info_type` (4 for the types not listed here)."""
    fmt = LAYOUTS.get(info_type)
    return struct.calcsize(fmt) if fmt else 4


def encode(info_type: int, *values: float) -> bytes:
    """The answer's bytes: for 103/106 the mask and seven angles (joint_angles builds them)."""
    return struct.pack(LAYOUTS[info_type], *values)


def joint_angles(angles: dict[int, float]) -> tuple[float, ...]:
    """(mask, a1..a7) for 103/106 from {joint number: angle in rad}."""
    mask = sum(1 << (j - 1) for j in angles)
    return (mask, *(angles.get(j, 0.0) for j in range(1, ANGLE_SLOTS + 1)))


def decode(info_type: int, data: bytes) -> dict[str, Any] | None:
    """The details in `data` (wire units), or None when the answer is too short to hold them."""
    fmt = LAYOUTS.get(info_type)
    if fmt is None or len(data) < struct.calcsize(fmt):
        return None
    v = struct.unpack_from(fmt, data)
    if not any(v):  # all zeros: the controller has no details for it
        return None
    out: dict[str, Any] = {"info_type": info_type, "kind": KINDS[info_type]}
    if info_type in (103, 106):
        out["joints"] = [{"joint": i + 1, "angle": v[1 + i]} for i in range(ANGLE_SLOTS) if v[0] >> i & 1]
    elif info_type == 101:
        out.update(joint=v[0], expected_torque=v[1], actual_torque=v[2])
    elif info_type == 102:
        out.update(joint=v[0], angle=v[1])
    elif info_type == 104:
        out.update(joint=v[0], speed=v[1])
    elif info_type == 105:
        out.update(max_speed=v[0], speed=v[1])
    else:  # 107
        out.update(direction=v[0], threshold=v[1], actual=v[2])
    return out
