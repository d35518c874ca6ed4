"""The controller's standard Modbus-TCP face (protocol id 0): its address map and its frames.

A controller answers standard Modbus-TCP on its control port beside the private
protocol, told apart by the protocol id (docs/PROTOCOL.md §2: 0 here, 2 or 3 there).
The address map below is THE map (the vendor's "UFACTORY ModbusTCP Manual",
appendix): the simulator serves it (sim/modbus_tcp.py), `lite6 modbus` reads and
writes it by name, and docs/MODBUS_TCP.md's table is generated from it.

Pure: bytes in, values out. The request builders produce exactly the frames the
vendor SDK's ten standard Modbus-TCP entries send (unit id 1, big-endian).
"""

from __future__ import annotations

import struct

from ..records import Record
from .modbus_rtu import pack_bits, unpack_bits  # the Modbus bit packing, one rule for RTU and TCP

TYPE_CHECKING = False
if TYPE_CHECKING:
    from collections.abc import Sequence

PROTOCOL_STANDARD = 0
UNIT_ID = 1  # the vendor SDK always addresses unit 1

COIL, DISCRETE, HOLDING, INPUT = "coil", "discrete-input", "holding", "input"
TABLES = (COIL, DISCRETE, HOLDING, INPUT)
BIT_TABLES = (COIL, DISCRETE)

# function codes
READ_COILS, READ_DISCRETE, READ_HOLDING, READ_INPUT = 0x01, 0x02, 0x03, 0x04
WRITE_COIL, WRITE_REGISTER = 0x05, 0x06
WRITE_COILS, WRITE_REGISTERS = 0x0F, 0x10
MASK_WRITE, READ_WRITE = 0x16, 0x17
FUNCTIONS = {
    READ_COILS: "read coils", READ_DISCRETE: "read discrete inputs",
    READ_HOLDING: "read holding registers", READ_INPUT: "read input registers",
    WRITE_COIL: "write single coil", WRITE_REGISTER: "write single register",
    WRITE_COILS: "write multiple coils", WRITE_REGISTERS: "write multiple registers",
    MASK_WRITE: "mask write register", READ_WRITE: "read/write multiple registers",
}
READ_FUNCTION = {COIL: READ_COILS, DISCRETE: READ_DISCRETE, HOLDING: READ_HOLDING, INPUT: READ_INPUT}

# exception codes (the manual's "Exception code explanation")
ILLEGAL_FUNCTION, ILLEGAL_ADDRESS, ILLEGAL_VALUE = 1, 2, 3
EXCEPTIONS = {ILLEGAL_FUNCTION: "illegal function", ILLEGAL_ADDRESS: "illegal data address",
              ILLEGAL_VALUE: "illegal data value"}

# the standard's per-request limits (Modbus Application Protocol v1.1b3 §6)
MAX_READ_BITS, MAX_READ_REGISTERS = 2000, 125
MAX_WRITE_BITS, MAX_WRITE_REGISTERS, MAX_READWRITE_WRITE = 1968, 123, 121

_HEAD = struct.Struct(">HHHB")  # transaction id, protocol id, length, unit id


class Block(Record):
    """A run of addresses in one table with one meaning.

    `scale` divides the register to give the value in `unit` (10: tenths); a tuple gives
    one scale per register. `signed` registers are two's complement. `writable` says a
    client may write it; `words` > 1 joins that many registers into one number, high first.
    """

    __slots__ = ("table", "start", "count", "name", "meaning", "scale", "unit", "signed", "writable",
                 "words", "effective")

    def __init__(self, table: str, start: int, count: int, name: str, meaning: str, *,
                 scale: float | tuple[float, ...] = 1, unit: str = "", signed: bool = False,
                 writable: bool = False, words: int = 1, effective: int | None = None):
        self.table, self.start, self.count, self.name, self.meaning = table, start, count, name, meaning
        self.scale, self.unit, self.signed, self.writable, self.words = scale, unit, signed, writable, words
        self.effective = count if effective is None else effective  # how many a Lite 6 has

    @property
    def stop(self) -> int:
        return self.start + self.count

    def scale_of(self, i: int) -> float:
        return self.scale[i] if isinstance(self.scale, tuple) else self.scale


_W = True
MAP: tuple[Block, ...] = (
    # coils: one bit each, read/write where `writable`
    Block(COIL, 0, 32, "controller-output", "controller digital outputs CO0-CO7, DO0-DO7 (16 of 32 effective)",
          writable=_W, effective=16),
    Block(COIL, 32, 8, "tool-output", "tool digital outputs TO0, TO1 (2 of 8 effective)", writable=_W, effective=2),
    Block(COIL, 128, 7, "brake", "joint J1-J7 brake states (1: released; the Lite 6 has 6 joints)", effective=6),
    Block(COIL, 135, 7, "enable", "joint J1-J7 enable states (1: enabled)", effective=6),
    Block(COIL, 142, 1, "reduced-mode", "reduced mode (0 off, 1 on)"),
    Block(COIL, 143, 1, "fence", "digital fence (0 off, 1 on)"),
    Block(COIL, 144, 1, "paused", "the arm is paused (state 3)"),
    Block(COIL, 145, 1, "stopped", "the arm is stopped (state 4)"),
    Block(COIL, 146, 14, "mode-bit", "robot mode 0-13, one bit each (1: in this mode)"),
    Block(COIL, 256, 256, "user-bit", "general purpose, user defined", writable=_W),
    # discrete inputs: one bit each, read only
    Block(DISCRETE, 0, 32, "controller-input", "controller digital inputs CI0-CI7, DI0-DI7 (16 of 32 effective)",
          effective=16),
    Block(DISCRETE, 32, 8, "tool-input", "tool digital inputs TI0, TI1 (2 of 8 effective)", effective=2),
    # holding registers: 16 bits, read/write
    Block(HOLDING, 0, 2, "controller-outputs", "controller digital outputs, a bit per output (16 of 32 effective)",
          writable=_W),
    Block(HOLDING, 2, 1, "tool-outputs", "tool digital outputs, a bit per output (2 of 8 effective)", writable=_W),
    Block(HOLDING, 3, 4, "analog-output", "controller analog outputs AO0, AO1 (2 of 4 effective)",
          scale=1000, unit="V", writable=_W, effective=2),
    Block(HOLDING, 7, 4, "tool-analog-output", "tool analog outputs (not effective)", scale=1000, unit="V",
          writable=_W, effective=0),
    Block(HOLDING, 32, 1, "robot-mode", "robot mode (writing it is `lite6 mode set`)", writable=_W),
    Block(HOLDING, 33, 1, "robot-state", "robot state (writing it is `lite6 state set`: 0, 3, 4 or 6)", writable=_W),
    Block(HOLDING, 48, 16, "blockly-task", "Blockly projects to run, in order (function 16 at 48 only)", writable=_W),
    Block(HOLDING, 64, 16, "gcode-task", "G-code files to run, in order (function 16 at 64 only)", writable=_W),
    Block(HOLDING, 256, 256, "user-register", "general purpose, user defined", writable=_W),
    # input registers: 16 bits, read only
    Block(INPUT, 0, 2, "controller-inputs", "controller digital inputs, a bit per input (16 of 32 effective)"),
    Block(INPUT, 2, 1, "tool-inputs", "tool digital inputs, a bit per input (2 of 8 effective)"),
    Block(INPUT, 3, 4, "analog-input", "controller analog inputs AI0, AI1 (2 of 4 effective)", scale=1000, unit="V",
          effective=2),
    Block(INPUT, 7, 4, "tool-analog-input", "tool analog inputs AI0, AI1 (2 of 4 effective)", scale=1000, unit="V",
          effective=2),
    Block(INPUT, 32, 1, "error-code", "the controller's error code"),
    Block(INPUT, 33, 1, "warning-code", "the controller's warning code"),
    Block(INPUT, 34, 2, "counter", "the counter (34 the high 16 bits, 35 the low)", words=2),
    Block(INPUT, 64, 6, "tcp-pose", "TCP pose x, y, z, roll, pitch, yaw", scale=10, unit="mm, deg", signed=True),
    Block(INPUT, 70, 3, "tcp-axis-angle", "TCP orientation as an axis-angle rx, ry, rz", scale=10, unit="deg",
          signed=True),
    Block(INPUT, 73, 4, "tcp-load", "TCP payload mass, centre of mass x, y, z", scale=(1000, 10, 10, 10),
          unit="kg, mm", signed=True),
    Block(INPUT, 77, 6, "tcp-offset", "TCP offset x, y, z, roll, pitch, yaw", scale=10, unit="mm, deg", signed=True),
    Block(INPUT, 83, 6, "world-offset", "user (world) frame offset x, y, z, roll, pitch, yaw", scale=10,
          unit="mm, deg", signed=True),
    Block(INPUT, 89, 7, "joints", "joint J1-J7 angles", scale=10, unit="deg", signed=True, effective=6),
    Block(INPUT, 96, 7, "temperatures", "joint J1-J7 temperatures", unit="°C", signed=True, effective=6),
    Block(INPUT, 103, 7, "joint-speeds", "joint J1-J7 speeds", scale=10, unit="deg/s", signed=True, effective=6),
    Block(INPUT, 110, 1, "tcp-speed", "TCP linear speed", scale=10, unit="mm/s"),
)
BY_NAME: dict[str, Block] = {b.name: b for b in MAP}
# the rows of the manual with no block of their own: an address there answers exception 2
TABLE_SIZE = {COIL: 512, DISCRETE: 128, HOLDING: 512, INPUT: 128}


def block_at(table: str, address: int) -> Block | None:
    for b in MAP:
        if b.table == table and b.start <= address < b.stop:
            return b
    return None


def covered(table: str, start: int, count: int) -> bool:
    """Every address of start..start+count-1 lies in some block of `table`."""
    return all(block_at(table, a) is not None for a in range(start, start + count))


def to_unsigned(value: int) -> int:
    return value & 0xFFFF


def to_signed(word: int) -> int:
    return word - 0x10000 if word & 0x8000 else word


def values_of(block: Block, words: Sequence[int], offset: int = 0) -> list[float | int]:
    """The values in the block's units of registers read from `block.start + offset` on."""
    if block.words > 1:
        value = 0
        for w in words:
            value = (value << 16) | w
        return [value]
    out: list[float | int] = []
    for i, w in enumerate(words):
        v = to_signed(w) if block.signed else w
        scale = block.scale_of(offset + i)
        out.append(v / scale if scale != 1 else v)
    return out


def words_of(block: Block, values: Sequence[float], offset: int = 0) -> list[int]:
    """Registers for values given in the block's units (ValueError if one does not fit 16 bits)."""
    words: list[int] = []
    for i, v in enumerate(values):
        raw = round(v * block.scale_of(offset + i))
        lo, hi = (-0x8000, 0x7FFF) if block.signed else (0, 0xFFFF)
        if not lo <= raw <= hi:
            raise ValueError(f"{v:g} does not fit {block.name} ({lo / block.scale_of(offset + i):g} to "
                             f"{hi / block.scale_of(offset + i):g} {block.unit})".replace(" )", ")"))
        words.append(to_unsigned(raw))
    return words


# -- frames ------------------------------------------------------------------------------------
def frame(tid: int, pdu: bytes, unit: int = UNIT_ID) -> bytes:
    """An MBAP header (protocol 0) and the PDU."""
    return _HEAD.pack(tid & 0xFFFF, PROTOCOL_STANDARD, len(pdu) + 1, unit) + pdu


def split(frame_bytes: bytes) -> tuple[int, int, int, bytes]:
    """tid, protocol, unit and the PDU of a whole frame (ValueError if it is not one)."""
    if len(frame_bytes) < _HEAD.size + 1:
        raise ValueError(f"a Modbus-TCP frame of {len(frame_bytes)} bytes (needs at least 8)")
    tid, protocol, length, unit = _HEAD.unpack_from(frame_bytes)
    if length != len(frame_bytes) - 6:
        raise ValueError(f"length field {length} does not match the frame's {len(frame_bytes) - 6} bytes")
    return tid, protocol, unit, bytes(frame_bytes[_HEAD.size:])



def _words(regs: Sequence[int]) -> bytes:
    return b"".join(struct.pack(">H", r & 0xFFFF) for r in regs)


# the PDUs of the ten requests, as the vendor SDK's entries build them
def read_pdu(function: int, address: int, count: int) -> bytes:
    return struct.pack(">BHH", function, address, count)


def write_coil_pdu(address: int, on: bool) -> bytes:
    return struct.pack(">BHH", WRITE_COIL, address, 0xFF00 if on else 0)


def write_register_pdu(address: int, value: int) -> bytes:
    return struct.pack(">BH", WRITE_REGISTER, address) + _words([value])


def write_coils_pdu(address: int, bits: Sequence[int]) -> bytes:
    data = pack_bits(bits)
    return struct.pack(">BHHB", WRITE_COILS, address, len(bits), len(data)) + data


def write_registers_pdu(address: int, regs: Sequence[int]) -> bytes:
    return struct.pack(">BHHB", WRITE_REGISTERS, address, len(regs), 2 * len(regs)) + _words(regs)


def mask_write_pdu(address: int, and_mask: int, or_mask: int) -> bytes:
    return struct.pack(">BHHH", MASK_WRITE, address, and_mask, or_mask)


def read_write_pdu(read_address: int, read_count: int, write_address: int, regs: Sequence[int]) -> bytes:
    return (struct.pack(">BHHHHB", READ_WRITE, read_address, read_count, write_address, len(regs), 2 * len(regs))
            + _words(regs))


class ModbusException(Exception):
    """The server answered a request with exception `code` (function | 0x80)."""

    def __init__(self, function: int, code: int):
        self.function, self.code = function, code
        name = EXCEPTIONS.get(code, "unknown exception")
        super().__init__(f"Modbus exception {code} ({name}) to function {function} "
                         f"({FUNCTIONS.get(function, 'unknown')})")

    @property
    def name(self) -> str:
        return EXCEPTIONS.get(self.code, "unknown exception")


def parse_reply(request_pdu: bytes, reply_pdu: bytes) -> list[int] | None:
    """The values a reply carries: bits or registers for reads, None for writes.

    ModbusException for an exception reply; ValueError for a reply that does not fit
    the request."""
    function = request_pdu[0]
    if not reply_pdu:
        raise ValueError("an empty Modbus reply")
    if reply_pdu[0] == function | 0x80:
        raise ModbusException(function, reply_pdu[1] if len(reply_pdu) > 1 else 0)
    if reply_pdu[0] != function:
        raise ValueError(f"reply to function {reply_pdu[0]}, expected {function}")
    if function in (READ_COILS, READ_DISCRETE, READ_HOLDING, READ_INPUT, READ_WRITE):
        count = struct.unpack_from(">H", request_pdu, 3)[0]
        data = reply_pdu[2:]
        if len(reply_pdu) < 2 or reply_pdu[1] != len(data):
            raise ValueError("reply byte count does not match its data")
        if function in (READ_COILS, READ_DISCRETE):
            if len(data) != (count + 7) // 8:
                raise ValueError(f"{len(data)} data bytes for {count} bits")
            return unpack_bits(data, count)
        if len(data) != 2 * count:
            raise ValueError(f"{len(data)} data bytes for {count} registers")
        return list(struct.unpack(f">{count}H", data))
    if reply_pdu != request_pdu[: len(reply_pdu)] or len(reply_pdu) not in (5, len(request_pdu)):
        raise ValueError("write reply does not echo the request")
    return None


# -- reads and writes by name: the one place their arguments are checked -------------------------
SETTABLE_MODES = (0, 1, 2, 4, 5, 6, 7)  # what SET_MODE takes on a Lite 6 (codes.MODES)
SETTABLE_STATES = (0, 3, 4, 6)  # what SET_STATE takes (codes.STATE_COMMANDS)
TASK_BLOCKS = ("blockly-task", "gcode-task")  # written only whole, by function 16 (the manual)


def lookup(name: str) -> Block:
    block = BY_NAME.get(name)
    if block is None:
        import difflib

        near = difflib.get_close_matches(name, BY_NAME, 1)
        raise ValueError(f"no Modbus-TCP block {name!r}" + (f" (did you mean {near[0]}?)" if near else "")
                         + "; `lite6 modbus map` lists them")
    return block


def _span(block: Block, address: int | None, count: int | None) -> tuple[int, int]:
    if address is None:
        return block.start, block.count if count is None else count
    if not block.start <= address < block.stop:
        raise ValueError(f"{block.name} is addresses {block.start}-{block.stop - 1}, not {address}")
    return address, 1 if count is None else count


def get_request(name: str, address: int | None = None) -> tuple[Block, int, bytes]:
    """The block, first address and request PDU that read `name` (one address of it, or all)."""
    block = lookup(name)
    start, count = _span(block, address, None)
    if block.words > 1:
        start, count = block.start, block.count  # one number in several registers: read it whole
    return block, start, read_pdu(READ_FUNCTION[block.table], start, count)


def set_request(name: str, address: int | None, values: Sequence[float]) -> tuple[Block, int, bytes]:
    """The request PDU that writes `values` (in the block's units) from `address` of block `name`.

    ValueError, before anything is sent, for a read-only block, an address outside it, a value
    the register cannot hold (a coil takes 0 or 1; robot-mode and robot-state what SET_MODE /
    SET_STATE take)."""
    block = lookup(name)
    if not block.writable:
        raise ValueError(f"{block.name} is read-only ({block.table} {block.start}-{block.stop - 1})")
    if not values:
        raise ValueError(f"no value to write to {block.name}")
    if block.name in TASK_BLOCKS and address not in (None, block.start):
        raise ValueError(f"{block.name} is written whole, from address {block.start}")
    if block.count > 1 and address is None and block.name not in TASK_BLOCKS:
        raise ValueError(f"{block.name} is addresses {block.start}-{block.stop - 1}: give the address first")
    start, count = _span(block, address, len(values))
    if start + count > block.stop:
        raise ValueError(f"{count} values from {start} run past {block.name}'s last address {block.stop - 1}")
    if block.table == COIL:
        if any(v not in (0, 1) for v in values):
            raise ValueError(f"a coil is 0 or 1, not {', '.join(f'{v:g}' for v in values if v not in (0, 1))}")
        bits = [int(v) for v in values]
        pdu = write_coil_pdu(start, bool(bits[0])) if count == 1 else write_coils_pdu(start, bits)
        return block, start, pdu
    if block.name == "robot-mode" and values[0] not in SETTABLE_MODES:
        raise ValueError(f"mode {values[0]:g} cannot be set (one of {', '.join(map(str, SETTABLE_MODES))})")
    if block.name == "robot-state" and values[0] not in SETTABLE_STATES:
        raise ValueError(f"state {values[0]:g} cannot be set (one of {', '.join(map(str, SETTABLE_STATES))})")
    if block.unit == "V" and any(not 0 <= v <= 10 for v in values):
        raise ValueError("an analog output is 0-10 V")
    regs = words_of(block, values, start - block.start)
    if count == 1 and block.name not in TASK_BLOCKS:
        return block, start, write_register_pdu(start, regs[0])
    return block, start, write_registers_pdu(start, regs)


def markdown_map() -> str:
    """docs/MODBUS_TCP.md's address table, made from MAP (tests/protocol/test_modbus_tcp.py checks
    the document holds exactly this)."""
    lines = ["| table | addresses | name | access | scale | unit | meaning |", "|---|---|---|---|---|---|---|"]
    for b in MAP:
        span = f"{b.start}-{b.stop - 1}" if b.count > 1 else str(b.start)
        scale = "/".join(f"{s:g}" for s in b.scale) if isinstance(b.scale, tuple) else f"{b.scale:g}"
        access = "read/write" if b.writable else "read"
        lines.append(f"| {b.table} | {span} | `{b.name}` | {access} | ×{scale} | {b.unit} | {b.meaning} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":  # print the table for docs/MODBUS_TCP.md
    print(markdown_map(), end="")


def describe(frame_bytes: bytes) -> str:
    """One line for --trace: the function and its addresses (or the exception) of a frame."""
    _tid, _protocol, unit, pdu = split(frame_bytes)
    fn = pdu[0] if pdu else 0
    if fn & 0x80:
        code = pdu[1] if len(pdu) > 1 else 0
        return f"Modbus-TCP exception {code} ({EXCEPTIONS.get(code, 'unknown')}) to function {fn & 0x7F}"
    text = f"Modbus-TCP {FUNCTIONS.get(fn, f'function {fn}')} unit={unit}"
    if len(pdu) >= 5:
        text += f" address={struct.unpack_from('>H', pdu, 1)[0]}"
    return text
