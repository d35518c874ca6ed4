"""The RS-485 ports through the controller: the tool's (host 9) and the control box's (host 11).
Their baud rates and timeouts, Modbus-RTU requests and raw frames, sent over the registers the
vendor SDK uses (docs/PROTOCOL.md §6.15); `port` is "tool" (the SDK's target='robot') or "box"
(target='control_box').

Functions of an `Arm` rather than methods on it: only `lite6 tool` needs them.
"""

from __future__ import annotations

import time

from ..errors import ControllerError
from ..protocol import common as C
from ..protocol import modbus_rtu as M
from ..protocol import toolio

TYPE_CHECKING = False
if TYPE_CHECKING:
    from .arm import Arm

BAUD_SETTLE = 0.3  # s the SDK leaves the end board between the new rate and its soft reboot
BAUD_READBACK = 2.0  # s the new rate may take to read back after the reboot
TOOL_COMM_ERRORS = (19, 28)  # what the controller raises when the tool's bus did not answer
PORTS = ("tool", "box")
HOSTS = {"tool": toolio.TOOL_HOST, "box": toolio.BOX_HOST}
COMM_ERRORS = {"tool": TOOL_COMM_ERRORS, "box": (toolio.BOX_COMM_ERROR,)}
SHOWN = {"tool": "tool", "box": "control box"}  # how output names the port
NAMES = {port: f"the {shown}'s" for port, shown in SHOWN.items()}
FLAGS = {"tool": "", "box": " --control-box"}  # how `lite6 tool rs485 ...` names the port


def baud(arm: Arm, port: str = "tool") -> int | None:
    """The port's baud rate (bit/s), None in a dry run or when the index is outside the table."""
    index = _baud_index(arm, port)
    return M.BAUD_RATES[index] if 0 <= index < len(M.BAUD_RATES) else None


def _baud_index(arm: Arm, port: str = "tool") -> int:
    return arm.call("tgpio_r16b", {"host_id": HOSTS[port], "addr": toolio.TOOL_BAUD_READ_ADDR})["value"]


def set_baud(arm: Arm, rate: int, port: str = "tool") -> bool:
    """Set the port's rate as the SDK does: the index to 0x1A0B on the port's host, then (the
    tool's only) the end board's soft reboot, then read it back. False when it already was that
    rate (nothing written)."""
    index = M.baud_index(rate)
    if not arm.dry_run and _baud_index(arm, port) == index:
        return False
    host = HOSTS[port]
    arm.call("tgpio_w16b", {"host_id": host, "addr": toolio.TOOL_BAUD_WRITE_ADDR, "value": float(index)})
    if port == "tool":
        if not arm.dry_run:
            time.sleep(BAUD_SETTLE)
        arm.call("tgpio_w16b", {"host_id": host, "addr": toolio.TOOL_REBOOT_ADDR, "value": 1.0})
    if arm.dry_run:
        return True
    deadline = time.monotonic() + BAUD_READBACK
    while _baud_index(arm, port) != index:
        if time.monotonic() > deadline:
            hint = "power-cycle the tool, then try again" if port == "tool" else "check the control box, then try again"
            raise ControllerError(f"{NAMES[port]} RS-485 still reads another rate than {rate} bit/s", hint=hint)
        time.sleep(0.1)
    return True


def timeout(arm: Arm, channel: str = "rtu", port: str = "tool") -> int:
    """The port's RS-485 timeout (ms) for Modbus-RTU ("rtu") or transparent transmission: common
    parameter 4 / 5 (the tool's) or 24 / 25 (the control box's)."""
    param = (M.TIMEOUT_PARAM if port == "tool" else M.BOX_TIMEOUT_PARAM)[channel]
    raw = bytes(arm.call("get_common_param", {"param_type": param})["value"])
    return int.from_bytes(raw[:4], "big")  # integers come back big-endian (docs/PROTOCOL.md §6.12)


def set_timeout(arm: Arm, ms: int, channel: str = "rtu", port: str = "tool") -> None:
    """The tool's through its own register (123 / 240); the control box's as common parameter
    24 / 25 (an i32, little-endian), as the SDK's set_rs485_timeout(target='control_box')."""
    if port == "tool":
        arm.call(M.TIMEOUT_REGISTER[channel], {"timeout": ms})
    else:
        arm.call("set_common_param", {"param_type": M.BOX_TIMEOUT_PARAM[channel], "value": C.encode_ints([ms])})


def params(arm: Arm) -> dict:
    """The controller's Modbus-RTU settings (common parameter 26, as the SDK's get_modbusrtu_params
    reads them): slave id, baud rate (None when the index is outside the table), stop bits, parity."""
    raw = bytes(arm.call("get_common_param", {"param_type": C.MODBUS_RTU})["value"]).ljust(4, b"\0")
    slave, index, stop, parity = raw[:4]
    return {"slave_id": slave, "baud": M.BAUD_RATES[index] if index < len(M.BAUD_RATES) else None,
            "baud_index": index, "stop_bits": stop, "parity": parity}


def set_params(arm: Arm, slave_id: int, rate: int, stop_bits: int = 1, parity: int = 0) -> None:
    """Common parameter 26 as the SDK's set_modbusrtu_params writes it: four single bytes."""
    value = bytes((slave_id, M.baud_index(rate), stop_bits, parity))
    arm.call("set_common_param", {"param_type": C.MODBUS_RTU, "value": value})


def exchange(arm: Arm, frame: bytes, transparent: bool = False, port: str = "tool", min_reply: int = 0) -> bytes:
    """Send a frame on the port's bus and return what came back: through register 124 without
    CRC (the controller adds and checks it), or through 241 as typed (transparent). A reply
    shorter than `min_reply` bytes is an error (the SDK's min_res_len)."""
    host = HOSTS[port]
    try:
        if transparent:
            rsp = arm.call("rs485_agent", {"host_id": host, "data": frame})
            reply = rsp.get("data", b"")
        else:
            rsp = arm.call("rs485_rtu", {"host_id": host, "rtu_frame": frame})
            reply = rsp.get("rtu_reply", b"")
    except ControllerError as exc:
        if exc.code in COMM_ERRORS[port] and not arm.at_start("error"):
            raise no_reply(arm, exc, port) from None
        raise
    if arm.dry_run:
        return bytes(reply)
    if rsp.get("host_id") != host:
        raise ControllerError(f"the reply names RS-485 host {rsp.get('host_id')}, not {NAMES[port]} ({host})")
    if len(reply) < min_reply:
        raise ControllerError(f"{NAMES[port]} RS-485 device replied {len(reply)} byte(s), fewer than the "
                              f"{min_reply} expected", hint="check the request and the device's manual")
    return bytes(reply)


def no_reply(arm: Arm, exc: ControllerError, port: str = "tool") -> ControllerError:
    rate = None
    try:
        rate = baud(arm, port)
    except ControllerError:
        pass
    at = f" at {rate} bit/s" if rate else ""
    what = "tool communication" if port == "tool" else "control-box RS-485 device communication"
    flag = FLAGS[port]
    return ControllerError(f"no reply from {NAMES[port]} RS-485 device{at}: controller error {exc.code} "
                           f"({what})", code=exc.code,
                           hint=f"check the device's address, baud rate (`lite6 tool rs485 baud{flag}`) and timeout "
                                f"(`lite6 tool rs485 timeout{flag}`); then `lite6 recover`")


def modbus(arm: Arm, request: bytes, transparent: bool = False) -> M.Reply | None:
    """Send a Modbus-RTU request (without CRC) and decode the reply; None in a dry run.
    Transparent: the CRC goes on here and is checked on the reply."""
    if transparent:
        reply = exchange(arm, M.with_crc(request), transparent=True)
        if arm.dry_run:
            return None
        reply = M.strip_crc(reply) if reply else reply
    else:
        reply = exchange(arm, request)
        if arm.dry_run:
            return None
    return M.decode_reply(request, reply)
