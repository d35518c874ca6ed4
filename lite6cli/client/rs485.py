"""The tool's RS-485 through the controller: its baud rate and timeouts, Modbus-RTU requests and
raw frames, sent over the registers the vendor SDK uses (docs/PROTOCOL.md §6.15).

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


def baud(arm: Arm) -> int | None:
    """The tool's baud rate (bit/s), None in a dry run or when the index is outside the table."""
    index = _baud_index(arm)
    return M.BAUD_RATES[index] if 0 <= index < len(M.BAUD_RATES) else None


def _baud_index(arm: Arm) -> int:
    return arm.call("tgpio_r16b", {"host_id": toolio.TOOL_HOST, "addr": toolio.TOOL_BAUD_READ_ADDR})["value"]


def set_baud(arm: Arm, rate: int) -> bool:
    """Set the tool's rate as the SDK does: the index to 0x1A0B, then the end board's soft reboot,
    then read it back. False when it already was that rate (nothing written)."""
    index = M.baud_index(rate)
    if not arm.dry_run and _baud_index(arm) == index:
        return False
    host = toolio.TOOL_HOST
    arm.call("tgpio_w16b", {"host_id": host, "addr": toolio.TOOL_BAUD_WRITE_ADDR, "value": float(index)})
    if not arm.dry_run:
        time.sleep(BAUD_SETTLE)
    arm.call("tgpio_w16b", {"host_id": host, "addr": toolio.TOOL_REBOOT_ADDR, "value": 1.0})
    if arm.dry_run:
        return True
    deadline = time.monotonic() + BAUD_READBACK
    while _baud_index(arm) != index:
        if time.monotonic() > deadline:
            raise ControllerError(f"the tool's RS-485 still reads another rate than {rate} bit/s",
                                  hint="power-cycle the tool, then try again")
        time.sleep(0.1)
    return True


def timeout(arm: Arm, channel: str = "rtu") -> int:
    """The tool's RS-485 timeout (ms) for Modbus-RTU ("rtu") or transparent transmission."""
    raw = bytes(arm.call("get_common_param", {"param_type": M.TIMEOUT_PARAM[channel]})["value"])
    return int.from_bytes(raw[:4], "big")  # integers come back big-endian (docs/PROTOCOL.md §6.12)


def set_timeout(arm: Arm, ms: int, channel: str = "rtu") -> None:
    arm.call(M.TIMEOUT_REGISTER[channel], {"timeout": ms})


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


def exchange(arm: Arm, frame: bytes, transparent: bool = False) -> bytes:
    """Send a frame on the tool's bus and return what came back: through register 124 without
    CRC (the controller adds and checks it), or through 241 as typed (transparent)."""
    host = toolio.TOOL_HOST
    try:
        if transparent:
            rsp = arm.call("rs485_agent", {"host_id": host, "data": frame})
            reply = rsp.get("data", b"")
        else:
            rsp = arm.call("rs485_rtu", {"host_id": host, "rtu_frame": frame})
            reply = rsp.get("rtu_reply", b"")
    except ControllerError as exc:
        if exc.code in TOOL_COMM_ERRORS and not arm.at_start("error"):
            raise no_reply(arm, exc) from None
        raise
    if not arm.dry_run and rsp.get("host_id") != host:
        raise ControllerError(f"the reply names RS-485 host {rsp.get('host_id')}, not the tool's ({host})")
    return bytes(reply)


def no_reply(arm: Arm, exc: ControllerError) -> ControllerError:
    rate = None
    try:
        rate = baud(arm)
    except ControllerError:
        pass
    at = f" at {rate} bit/s" if rate else ""
    return ControllerError(f"no reply from the tool's RS-485 device{at}: controller error {exc.code} "
                           "(tool communication)", code=exc.code,
                           hint="check the device's address, baud rate (`lite6 tool rs485 baud`) and timeout "
                                "(`lite6 tool rs485 timeout`); then `lite6 recover`")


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
