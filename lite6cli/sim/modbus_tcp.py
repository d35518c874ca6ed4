"""The simulated controller's standard Modbus-TCP server (protocol id 0, docs/MODBUS_TCP.md).

sim/wire.py hands every protocol-0 frame of the control port here. The address map is
protocol/modbus_tcp.py's; every read comes from, and every write acts on, the same arm
the private protocol sees: a coil switches the output `gpio controller get` reads, the
mode and state registers take effect as SET_MODE / SET_STATE do.
"""

from __future__ import annotations

import math
import struct
from typing import TYPE_CHECKING

from ..protocol import modbus_tcp as mb
from ..protocol import toolio
from . import tool_io
from .dispatch import Warn

if TYPE_CHECKING:
    from .model import Controller

class _Exc(Exception):
    def __init__(self, code: int):
        self.code = code


# -- reads -------------------------------------------------------------------------------------
def _bit(word: int, i: int) -> int:
    return (word >> i) & 1


def _coil(ctl: Controller, a: int) -> int:
    s, io = ctl.s, ctl.s.io
    if a < 32:
        return _bit(io.controller_outputs, a) if a < toolio.CONTROLLER_OUTPUTS else 0
    if a < 40:
        return _bit(io.tool_outputs, a - 32) if a - 32 < toolio.TOOL_OUTPUTS else 0
    if 128 <= a < 135:
        return _bit(s.brakes_released, a - 128)
    if 135 <= a < 142:
        return _bit(s.enabled, a - 135)
    if a == 142:
        return s.settings.reduced_mode
    if a == 143:
        return s.settings.fence_on
    if a == 144:
        return int(s.state == 3)
    if a == 145:
        return int(s.state == 4)
    if 146 <= a < 160:
        return int(s.mode == a - 146)
    return io.plc_bits[a - 256]


def _discrete(ctl: Controller, a: int) -> int:
    if a < 32:
        return _bit(ctl.s.io.controller_inputs, a) if a < toolio.CONTROLLER_INPUTS else 0
    return _bit(tool_io.tool_inputs(ctl), a - 32) if a - 32 < toolio.TOOL_OUTPUTS else 0


def _volts_x1000(raw: int, full_scale: float) -> int:
    return round(toolio.raw_to_analog(raw, full_scale) * 1000)


def _holding(ctl: Controller, a: int) -> int:
    s, io = ctl.s, ctl.s.io
    if a == 0:
        return io.controller_outputs & 0xFFFF
    if a == 1:
        return 0  # outputs 16-31: none on a Lite 6
    if a == 2:
        return io.tool_outputs & ((1 << toolio.TOOL_OUTPUTS) - 1)
    if 3 <= a < 7:
        ch = a - 3
        return _volts_x1000(io.analog_out[ch], toolio.CONTROLLER_ANALOG_FULL_SCALE) if ch < len(io.analog_out) else 0
    if 7 <= a < 11:
        return 0  # tool analog outputs: not effective
    if a == 32:
        return s.mode
    if a == 33:
        return s.state
    if 48 <= a < 64:
        return io.plc_blockly[a - 48]
    if 64 <= a < 80:
        return io.plc_gcode[a - 64]
    return io.plc_registers[a - 256]


def _input_words(ctl: Controller, start: int, stop: int) -> dict[int, int]:
    """The input registers start..stop-1 as words; the costly groups (the pose needs the FK, the
    temperatures and speeds the report's values) are computed only when asked for."""
    s, st, io = ctl.s, ctl.s.settings, ctl.s.io
    words: dict[int, int] = {}

    def wanted(lo: int, hi: int) -> bool:
        return start < hi and lo < stop

    def put(at: int, values, scale: float | tuple[float, ...] = 1) -> None:
        for i, v in enumerate(values):
            k = scale[i] if isinstance(scale, tuple) else scale
            raw = round(v * k) if math.isfinite(v) else 0
            words[at + i] = max(-0x8000, min(0x7FFF, raw)) & 0xFFFF

    deg = 180 / math.pi
    words[0] = io.controller_inputs & 0xFFFF
    words[1] = 0
    words[2] = tool_io.tool_inputs(ctl) & ((1 << toolio.TOOL_OUTPUTS) - 1)
    for ch in range(4):
        words[3 + ch] = (_volts_x1000(io.analog_in[ch], toolio.CONTROLLER_ANALOG_FULL_SCALE)
                         if ch < len(io.analog_in) else 0)
        words[7 + ch] = (_volts_x1000(io.tool_analog[ch], toolio.TOOL_ANALOG_FULL_SCALE)
                         if ch < len(io.tool_analog) else 0)
    words[32] = s.error_code
    words[33] = s.warn_code
    counter = st.counter & 0xFFFFFFFF
    words[34], words[35] = counter >> 16, counter & 0xFFFF
    if wanted(64, 73):
        from ..kinematics import rotations

        pose = ctl.tcp_pose()
        put(64, [*pose[:3], *(r * deg for r in pose[3:6])], 10)
        put(70, [r * deg for r in rotations.rpy_to_axis_angle(*pose[3:6])], 10)
    put(73, st.tcp_load, (1000, 10, 10, 10))
    put(77, [*st.tcp_offset[:3], *(r * deg for r in st.tcp_offset[3:])], 10)
    put(83, [*st.world_offset[:3], *(r * deg for r in st.world_offset[3:])], 10)
    put(89, [q * deg for q in (*s.joints[:6], 0.0)], 10)
    if wanted(96, 111):
        from .reports import report_values  # the report's own temperatures and speeds

        rep = report_values(ctl)
        put(96, rep["temperatures"][:7])
        put(103, [v * deg for v in rep["joint_speeds"][:7]], 10)
        put(110, [rep["tcp_speed"]], 10)
    return words


def _check_range(table: str, start: int, count: int, most: int) -> None:
    if not 1 <= count <= most:
        raise _Exc(mb.ILLEGAL_VALUE)
    if start + count > 0x10000 or not mb.covered(table, start, count):
        raise _Exc(mb.ILLEGAL_ADDRESS)


def read(ctl: Controller, table: str, start: int, count: int) -> list[int]:
    """The values of `count` addresses from `start` (exception 2 if one is reserved)."""
    most = mb.MAX_READ_BITS if table in mb.BIT_TABLES else mb.MAX_READ_REGISTERS
    _check_range(table, start, count, most)
    addrs = range(start, start + count)
    if table == mb.COIL:
        return [_coil(ctl, a) for a in addrs]
    if table == mb.DISCRETE:
        return [_discrete(ctl, a) for a in addrs]
    if table == mb.HOLDING:
        return [_holding(ctl, a) for a in addrs]
    words = _input_words(ctl, start, start + count)
    return [words.get(a, 0) for a in addrs]


# -- writes ------------------------------------------------------------------------------------
def _writable_coil(a: int) -> bool:
    block = mb.block_at(mb.COIL, a)
    return block is not None and block.writable


def write_coils(ctl: Controller, start: int, bits: list[int]) -> None:
    if not all(_writable_coil(a) for a in range(start, start + len(bits))):
        raise _Exc(mb.ILLEGAL_ADDRESS)
    io = ctl.s.io
    user = list(io.plc_bits)
    for a, b in zip(range(start, start + len(bits)), bits, strict=True):
        if a < toolio.CONTROLLER_OUTPUTS:
            tool_io.write_controller_output(ctl, a, b)
        elif 32 <= a < 32 + toolio.TOOL_OUTPUTS:
            tool_io.set_tool_output(ctl, toolio.TOOL_OUTPUT_BITS[a - 32], b)
        elif a >= 256:
            user[a - 256] = b
    io.plc_bits = tuple(user)
    ctl.changed()


def _check_holding_value(ctl: Controller, a: int, v: int) -> None:
    """Exception 3 for a value the register cannot take (checked before anything is written)."""
    if 3 <= a < 11 and v > 1000 * toolio.CONTROLLER_ANALOG_FULL_SCALE:
        raise _Exc(mb.ILLEGAL_VALUE)
    # mode (32) and state (33): their handlers refuse what SET_MODE / SET_STATE refuse (_set)


def write_registers(ctl: Controller, start: int, regs: list[int], function: int) -> None:
    addrs = range(start, start + len(regs))
    for a in addrs:
        block = mb.block_at(mb.HOLDING, a)
        if block is None or not block.writable:
            raise _Exc(mb.ILLEGAL_ADDRESS)
        # the task registers are written only by function 16 from their first address (the manual)
        if block.name in ("blockly-task", "gcode-task") and (function != mb.WRITE_REGISTERS or start != block.start):
            raise _Exc(mb.ILLEGAL_ADDRESS)
    if (32 in addrs and 33 in addrs) or (32 in addrs and len(regs) > 1) or (33 in addrs and len(regs) > 1):
        raise _Exc(mb.ILLEGAL_ADDRESS)  # mode and state are written alone: each resets the arm
    for a, v in zip(addrs, regs, strict=True):
        _check_holding_value(ctl, a, v)
    io = ctl.s.io
    for a, v in zip(addrs, regs, strict=True):
        if a == 0:
            for i in range(toolio.CONTROLLER_OUTPUTS):
                tool_io.write_controller_output(ctl, i, _bit(v, i))
        elif a == 2:
            for i in range(toolio.TOOL_OUTPUTS):
                tool_io.set_tool_output(ctl, toolio.TOOL_OUTPUT_BITS[i], _bit(v, i))
        elif 3 <= a < 3 + toolio.CONTROLLER_ANALOG_OUTPUTS:
            tool_io.set_analog_out(ctl, a - 3, toolio.analog_to_raw(v / 1000))
        elif a == 32:
            _set(ctl, "set_mode", {"mode": v})
        elif a == 33:
            _set(ctl, "set_state", {"state": v})
        elif 48 <= a < 64:
            io.plc_blockly = _replace(io.plc_blockly, a - 48, v)
        elif 64 <= a < 80:
            io.plc_gcode = _replace(io.plc_gcode, a - 64, v)
        elif a >= 256:
            io.plc_registers = _replace(io.plc_registers, a - 256, v)
        # 1 (outputs 16-31), 5-10 (analog channels a Lite 6 lacks): accepted, nothing to drive
    if 48 <= start < 80:
        # a task register write asks for a new list: the rest of the run is cleared
        if start == 48:
            io.plc_blockly = tuple(regs) + (0,) * (16 - len(regs))
        else:
            io.plc_gcode = tuple(regs) + (0,) * (16 - len(regs))
    ctl.changed()


def _replace(values: tuple[int, ...], i: int, v: int) -> tuple[int, ...]:
    out = list(values)
    out[i] = v
    return tuple(out)


def _set(ctl: Controller, register: str, params: dict) -> None:
    """Mode and state take effect exactly as the private protocol's SET_MODE / SET_STATE."""
    from ..protocol.registers import lookup
    from .dispatch import HANDLERS

    try:
        HANDLERS[lookup(register).number](ctl, params, None)
    except Warn:
        raise _Exc(mb.ILLEGAL_VALUE) from None


# -- the request -------------------------------------------------------------------------------
def _u16(pdu: bytes, at: int) -> int:
    return struct.unpack_from(">H", pdu, at)[0]


def _registers(data: bytes) -> list[int]:
    return list(struct.unpack(f">{len(data) // 2}H", data))


def _answer(ctl: Controller, pdu: bytes) -> bytes:
    fn = pdu[0]
    if fn not in mb.FUNCTIONS:
        raise _Exc(mb.ILLEGAL_FUNCTION)
    size = {mb.READ_COILS: 5, mb.READ_DISCRETE: 5, mb.READ_HOLDING: 5, mb.READ_INPUT: 5,
            mb.WRITE_COIL: 5, mb.WRITE_REGISTER: 5, mb.MASK_WRITE: 7}.get(fn)
    if size is not None and len(pdu) != size:
        raise _Exc(mb.ILLEGAL_VALUE)
    if fn in (mb.READ_COILS, mb.READ_DISCRETE):
        table = mb.COIL if fn == mb.READ_COILS else mb.DISCRETE
        bits = read(ctl, table, _u16(pdu, 1), _u16(pdu, 3))
        data = mb.pack_bits(bits)
        return bytes([fn, len(data)]) + data
    if fn in (mb.READ_HOLDING, mb.READ_INPUT):
        table = mb.HOLDING if fn == mb.READ_HOLDING else mb.INPUT
        words = read(ctl, table, _u16(pdu, 1), _u16(pdu, 3))
        return bytes([fn, 2 * len(words)]) + b"".join(struct.pack(">H", w) for w in words)
    if fn == mb.WRITE_COIL:
        value = _u16(pdu, 3)
        if value not in (0, 0xFF00):
            raise _Exc(mb.ILLEGAL_VALUE)
        write_coils(ctl, _u16(pdu, 1), [int(value == 0xFF00)])
        return pdu
    if fn == mb.WRITE_REGISTER:
        write_registers(ctl, _u16(pdu, 1), [_u16(pdu, 3)], fn)
        return pdu
    if fn == mb.WRITE_COILS:
        if len(pdu) < 6:
            raise _Exc(mb.ILLEGAL_VALUE)
        start, count, nbytes = _u16(pdu, 1), _u16(pdu, 3), pdu[5]
        if not 1 <= count <= mb.MAX_WRITE_BITS or nbytes != (count + 7) // 8 or len(pdu) != 6 + nbytes:
            raise _Exc(mb.ILLEGAL_VALUE)
        _check_range(mb.COIL, start, count, mb.MAX_WRITE_BITS)
        write_coils(ctl, start, mb.unpack_bits(pdu[6:], count))
        return pdu[:5]
    if fn == mb.WRITE_REGISTERS:
        if len(pdu) < 6:
            raise _Exc(mb.ILLEGAL_VALUE)
        start, count, nbytes = _u16(pdu, 1), _u16(pdu, 3), pdu[5]
        if not 1 <= count <= mb.MAX_WRITE_REGISTERS or nbytes != 2 * count or len(pdu) != 6 + nbytes:
            raise _Exc(mb.ILLEGAL_VALUE)
        _check_range(mb.HOLDING, start, count, mb.MAX_WRITE_REGISTERS)
        write_registers(ctl, start, _registers(pdu[6:]), fn)
        return pdu[:5]
    if fn == mb.MASK_WRITE:
        a, and_mask, or_mask = _u16(pdu, 1), _u16(pdu, 3), _u16(pdu, 5)
        _check_range(mb.HOLDING, a, 1, 1)
        current = _holding(ctl, a)
        write_registers(ctl, a, [(current & and_mask) | (or_mask & ~and_mask & 0xFFFF)], fn)
        return pdu
    # READ_WRITE: the write is done first, then the read (the standard's order)
    if len(pdu) < 10:
        raise _Exc(mb.ILLEGAL_VALUE)
    r_start, r_count, w_start, w_count, nbytes = struct.unpack_from(">HHHHB", pdu, 1)
    if (not 1 <= r_count <= mb.MAX_READ_REGISTERS or not 1 <= w_count <= mb.MAX_READWRITE_WRITE
            or nbytes != 2 * w_count or len(pdu) != 10 + nbytes):
        raise _Exc(mb.ILLEGAL_VALUE)
    _check_range(mb.HOLDING, r_start, r_count, mb.MAX_READ_REGISTERS)
    _check_range(mb.HOLDING, w_start, w_count, mb.MAX_READWRITE_WRITE)
    write_registers(ctl, w_start, _registers(pdu[10:]), fn)
    words = read(ctl, mb.HOLDING, r_start, r_count)
    return bytes([fn, 2 * len(words)]) + b"".join(struct.pack(">H", w) for w in words)


def handle(ctl: Controller, frame: bytes) -> bytes | None:
    """One protocol-0 frame in, its reply out (None: too short to answer, like any server)."""
    if len(frame) < 8:
        return None
    tid, unit, pdu = (frame[0] << 8) | frame[1], frame[6], bytes(frame[7:])
    ctl.advance()
    try:
        reply = _answer(ctl, pdu)
    except _Exc as exc:
        reply = bytes([(pdu[0] | 0x80) & 0xFF, exc.code])
    ctl.notify()
    return mb.frame(tid, reply, unit)

