"""The Modbus-RTU device on the simulated tool's RS-485 (docs/PROTOCOL.md §6.15).

One slave (unit 1 by default) with eight of each table: holding registers, input registers,
coils and discrete inputs, addresses 0-7; anything past them is an illegal data address, a
function it lacks an illegal function. It answers functions 1-6, 15 (write coils), 16, 22 (mask
write) and 23 (write then read holding registers). Its state lives in IOState (sim/store.py), so it is
saved with the arm. The bus matters as on a real tool: when the tool's baud rate differs from
the device's (2 Mbit/s unless changed), the device hears noise and stays silent; when the reply
would take longer than the tool's timeout (registers 123 / 240), the controller gives up. Either
way the controller answers with an empty reply and error 19 (tool communication), which is what
the vendor SDK looks for.
"""

from __future__ import annotations

from typing import Any

from ..protocol import modbus_rtu as M

TURNAROUND = 0.001  # s: the device's think time between the request's end and its reply
TOOL_COMM_ERROR = 19  # end-effector communication error (docs/PROTOCOL.md §9.1)
TABLES = {M.READ_COILS: "modbus_coils", M.READ_DISCRETE: "modbus_discrete",
          M.READ_HOLDING: "modbus_holding", M.READ_INPUT: "modbus_input"}
# what `sim modbus` (the admin channel) may set: name -> (IOState field, low, high)
SETTABLE = {"holding": ("modbus_holding", 0, 0xFFFF), "input": ("modbus_input", 0, 0xFFFF),
            "coils": ("modbus_coils", 0, 1), "discrete": ("modbus_discrete", 0, 1)}


def exchange(ctl: Any, frame: bytes, transparent: bool) -> bytes:
    """What the controller hands back for `frame` sent on the tool's bus: the device's reply
    (CRC included when transparent), or b"" with error 19 when nothing answered in time."""
    reply = _answer(ctl, frame, transparent)
    return silence(ctl, TOOL_COMM_ERROR) if reply is None else reply


def silence(ctl: Any, code: int) -> bytes:
    """What the controller does when nothing answered on a bus: error `code` (unless the arm is
    in error already), the arm stopped, an empty reply."""
    if not ctl.s.error_code:
        ctl.s.error_code = code
    ctl.stop(4)
    ctl.changed()
    return b""


def _answer(ctl: Any, frame: bytes, transparent: bool) -> bytes | None:
    io = ctl.s.io
    if transparent:
        if not M.crc_ok(frame):
            return None  # a device drops a frame with a bad CRC
        frame = frame[:-2]
    if io.tool_baud_index != io.modbus_baud_index or not 0 <= io.tool_baud_index < len(M.BAUD_RATES):
        return None  # at another rate the device hears noise
    if len(frame) < 2 or frame[0] != io.modbus_unit:
        return None  # addressed to someone else (or broadcast): no reply
    reply = respond(ctl, frame)
    rate = M.BAUD_RATES[io.tool_baud_index]
    took = M.bus_seconds(len(frame) + 2, rate) + TURNAROUND + M.bus_seconds(len(reply) + 2, rate)
    if took * 1000 > (io.tool_tt_timeout if transparent else io.tool_rtu_timeout):
        return None  # the controller stopped waiting before the reply was complete
    return M.with_crc(reply) if transparent else reply


def respond(ctl: Any, frame: bytes) -> bytes:
    """The device's reply (without CRC) to a request addressed to it; writes change its tables."""
    io = ctl.s.io
    unit, fc = frame[0], frame[1]
    address = int.from_bytes(frame[2:4], "big")
    if fc in TABLES:
        count = int.from_bytes(frame[4:6], "big")
        limit = M.MAX_READ_BITS if fc in M.BIT_READS else M.MAX_READ_REGISTERS
        if len(frame) != 6 or not 1 <= count <= limit:
            return M.exception_reply(unit, fc, M.ILLEGAL_VALUE)
        table = getattr(io, TABLES[fc])
        if address + count > len(table):
            return M.exception_reply(unit, fc, M.ILLEGAL_ADDRESS)
        values = list(table[address:address + count])
        return M.bits_reply(unit, fc, values) if fc in M.BIT_READS else M.registers_reply(unit, fc, values)
    if fc in (M.WRITE_COIL, M.WRITE_SINGLE):
        value = int.from_bytes(frame[4:6], "big")
        if len(frame) != 6 or (fc == M.WRITE_COIL and value not in (M.COIL_ON, M.COIL_OFF)):
            return M.exception_reply(unit, fc, M.ILLEGAL_VALUE)
        name = "modbus_coils" if fc == M.WRITE_COIL else "modbus_holding"
        if address >= len(getattr(io, name)):
            return M.exception_reply(unit, fc, M.ILLEGAL_ADDRESS)
        _store(ctl, name, address, [1 if value == M.COIL_ON else 0] if fc == M.WRITE_COIL else [value])
        return bytes(frame)
    if fc == M.WRITE_MULTIPLE:
        count = int.from_bytes(frame[4:6], "big")
        if (len(frame) < 7 or not 1 <= count <= M.MAX_WRITE_REGISTERS or frame[6] != 2 * count
                or len(frame) != 7 + 2 * count):
            return M.exception_reply(unit, fc, M.ILLEGAL_VALUE)
        if address + count > len(io.modbus_holding):
            return M.exception_reply(unit, fc, M.ILLEGAL_ADDRESS)
        _store(ctl, "modbus_holding", address, _words(frame[7:]))
        return bytes(frame[:6])
    if fc == M.WRITE_COILS:
        count = int.from_bytes(frame[4:6], "big")
        if (len(frame) < 7 or not 1 <= count <= M.MAX_WRITE_BITS or frame[6] != (count + 7) // 8
                or len(frame) != 7 + frame[6]):
            return M.exception_reply(unit, fc, M.ILLEGAL_VALUE)
        if address + count > len(io.modbus_coils):
            return M.exception_reply(unit, fc, M.ILLEGAL_ADDRESS)
        _store(ctl, "modbus_coils", address, M.unpack_bits(frame[7:], count))
        return bytes(frame[:6])
    if fc == M.MASK_WRITE:
        if len(frame) != 8:
            return M.exception_reply(unit, fc, M.ILLEGAL_VALUE)
        if address >= len(io.modbus_holding):
            return M.exception_reply(unit, fc, M.ILLEGAL_ADDRESS)
        and_mask, or_mask = int.from_bytes(frame[4:6], "big"), int.from_bytes(frame[6:8], "big")
        _store(ctl, "modbus_holding", address, [M.masked(io.modbus_holding[address], and_mask, or_mask)])
        return bytes(frame)
    if fc == M.READ_WRITE:
        return _read_write(ctl, frame)
    return M.exception_reply(unit, fc, M.ILLEGAL_FUNCTION)


def _words(data: bytes) -> list[int]:
    return [int.from_bytes(data[i:i + 2], "big") for i in range(0, len(data) - 1, 2)]


def _read_write(ctl: Any, frame: bytes) -> bytes:
    """Function 23: the write goes first, the read sees it (the Modbus application protocol)."""
    io = ctl.s.io
    unit, fc = frame[0], frame[1]
    read_at, read_count = int.from_bytes(frame[2:4], "big"), int.from_bytes(frame[4:6], "big")
    write_at, write_count = int.from_bytes(frame[6:8], "big"), int.from_bytes(frame[8:10], "big")
    if (len(frame) < 11 or not 1 <= read_count <= M.MAX_READ_REGISTERS
            or not 1 <= write_count <= M.MAX_READ_WRITE_WRITES or frame[10] != 2 * write_count
            or len(frame) != 11 + 2 * write_count):
        return M.exception_reply(unit, fc, M.ILLEGAL_VALUE)
    size = len(io.modbus_holding)
    if read_at + read_count > size or write_at + write_count > size:
        return M.exception_reply(unit, fc, M.ILLEGAL_ADDRESS)
    _store(ctl, "modbus_holding", write_at, _words(frame[11:]))
    return M.registers_reply(unit, fc, list(ctl.s.io.modbus_holding[read_at:read_at + read_count]))


def _store(ctl: Any, name: str, address: int, values: list[int]) -> None:
    table = list(getattr(ctl.s.io, name))
    table[address:address + len(values)] = values
    setattr(ctl.s.io, name, tuple(table))
    ctl.changed()


def describe(ctl: Any) -> dict[str, Any]:
    """The device as `sim modbus` shows it."""
    io = ctl.s.io
    return {"unit": io.modbus_unit, "baud": M.BAUD_RATES[io.modbus_baud_index],
            "tool_baud": M.BAUD_RATES[io.tool_baud_index] if 0 <= io.tool_baud_index < len(M.BAUD_RATES) else None,
            "rtu_timeout_ms": io.tool_rtu_timeout, "transparent_timeout_ms": io.tool_tt_timeout,
            **{name: list(getattr(io, field)) for name, (field, _, _) in SETTABLE.items()}}


def changes(ctl: Any, spec: Any) -> list[tuple[str, Any]]:
    """The IOState changes an admin request {"unit": U, "baud": RATE, "holding": {"ADDR": V, ...},
    ...} asks for, every item checked (ValueError names the first bad one); {} asks for none."""
    if not isinstance(spec, dict):
        raise ValueError("modbus takes an object: unit, baud, holding, input, coils, discrete")
    io = ctl.s.io
    out: list[tuple[str, Any]] = []
    for key, value in spec.items():
        if key == "unit":
            if isinstance(value, bool) or not isinstance(value, int) or not M.UNITS[0] <= value <= M.UNITS[1]:
                raise ValueError(f"unit is {M.UNITS[0]}-{M.UNITS[1]}")
            out.append(("modbus_unit", value))
        elif key == "baud":
            if isinstance(value, bool) or value not in M.BAUD_RATES:
                raise ValueError("baud is one of " + ", ".join(str(r) for r in M.BAUD_RATES))
            out.append(("modbus_baud_index", M.BAUD_RATES.index(value)))
        elif key in SETTABLE:
            field, low, high = SETTABLE[key]
            table = list(getattr(io, field))
            if not isinstance(value, dict):
                raise ValueError(f"{key} takes an object of address: value")
            for addr, v in value.items():
                a = int(addr) if str(addr).isdigit() else -1
                if not 0 <= a < len(table):
                    raise ValueError(f"{key} address {addr} is not 0-{len(table) - 1}")
                if isinstance(v, bool) or not isinstance(v, int) or not low <= v <= high:
                    raise ValueError(f"{key}[{a}] takes {low}-{high}")
                table[a] = v
            out.append((field, tuple(table)))
        else:
            raise ValueError(f"cannot set {key!r}; one of unit, baud, {', '.join(SETTABLE)}")
    return out


def apply(ctl: Any, checked: list[tuple[str, Any]]) -> dict[str, Any]:
    """Make the checked changes; the device as it is then (describe())."""
    for field, value in checked:
        setattr(ctl.s.io, field, value)
    if checked:
        ctl.changed()
    return describe(ctl)
