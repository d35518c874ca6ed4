"""Registers 230-234 (docs/PROTOCOL.md §6.12): the trajectory speed check (230), the common
parameters (SET/GET_COMMON_PARAM, 232/233) and common information (GET_COMMON_INFO, 234) that
`lite6 get`, `lite6 set`, `lite6 traj speeding` and `lite6 tool rs485 params` use, in the shapes
the vendor SDK sends and reads them.

Declared once for both sides of the wire: the client encodes with these, the simulator keeps
what it was sent and answers in the same shapes. The tool's RS-485 timeouts (types 4 and 5) are
in modbus_rtu.py beside the rest of the tool's bus.
"""

from __future__ import annotations

import struct

# SET/GET_COMMON_PARAM types whose value is one or more integers: written i32 little-endian,
# read back u32 big-endian (the SDK's asymmetry, docs/PROTOCOL.md §6.12)
CMD_MAT_HISTORY, FDB_MAT_HISTORY = 2, 3
# type 1: the linear speed limit factor of servo mode (mode 1), one fp32 little-endian both ways
# (the SDK's set/get_linear_spd_limit_factor; the controller's default is 1.2)
LINEAR_SPD_LIMIT_FACTOR = 1
LINEAR_SPD_LIMIT_FACTOR_DEFAULT = 1.2
EXTERNAL_DEVICE_MONITOR, TGPIO_MONITOR = 15, 16
INTEGER_TYPES = (2, 3, 4, 5, 11, 13, 15, 16, 24, 25)
# type 26: four single bytes, the same both ways: slave id, baud-rate index, stop bits, parity
MODBUS_RTU = 26
SLAVE_IDS = (0, 247)  # what the SDK's set_modbusrtu_params accepts
STOP_BITS = (1, 2)
PARITIES = (0, 1, 2)  # the SDK's numbers; it names none of them

# the external devices the controller can monitor (reported through port 30000, §7.6)
MONITOR_DEVICES = {"off": 0, "xarm-gripper": 1, "xarm-gripper-g2": 2, "bio-gripper-g2": 3, "robotiq": 4}

# GET_COMMON_INFO types answered with one byte
POE_STATUS, IDEN_STATUS = 1, 2
# GET_COMMON_INFO type 50: the seconds recorded so far (fp32 little-endian, fw >= 2.4.0), valid
# during a recording and after it (the SDK's get_record_seconds)
RECORD_SECONDS = 50
INT32_MAX = 0x7FFFFFFF

# GET_TRAJ_SPEEDING (230): the playback speed factors it checks, and its result codes
TRAJ_SPEEDING_RATES = (1, 2, 4)
TRAJ_SPEEDING_RESULTS = {0: "no joint overspeeds", -1: "a joint overspeeds",
                         1: "no trajectory loaded (or the arm is not in a state to check it)",
                         2: "the controller refused the speed factor"}


def encode_ints(values: list[int] | tuple[int, ...]) -> bytes:
    """A SET_COMMON_PARAM integer value: each an i32, little-endian."""
    return b"".join(struct.pack("<i", v) for v in values)


def decode_ints(raw: bytes) -> list[int]:
    """A GET_COMMON_PARAM integer value: each a u32, big-endian (a short tail is ignored)."""
    return [int.from_bytes(raw[i:i + 4], "big") for i in range(0, len(raw) - len(raw) % 4, 4)]


def encode_fp32(value: float) -> bytes:
    return struct.pack("<f", value)


def decode_fp32(raw: bytes) -> float:
    return struct.unpack("<f", raw[:4])[0] if len(raw) >= 4 else 0.0


def encode_record_seconds(seconds: float) -> bytes:
    return struct.pack("<f", seconds)


def decode_record_seconds(raw: bytes) -> float:
    return struct.unpack("<f", raw[:4])[0]


def answer(param_type: int, stored: bytes) -> bytes:
    """What GET_COMMON_PARAM answers for a value SET_COMMON_PARAM stored: integer types come
    back big-endian word by word, the others as they were sent."""
    if param_type in INTEGER_TYPES:
        return b"".join(stored[i:i + 4][::-1] for i in range(0, len(stored), 4))
    return bytes(stored)
