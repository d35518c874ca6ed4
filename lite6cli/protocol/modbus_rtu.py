"""Modbus-RTU on the tool's RS-485: the CRC, requests, replies, exception codes and baud rates.

Pure and shared by both sides: the client builds requests and reads replies with it, the
simulated tool device (sim/modbus_device.py) reads requests and builds replies with it
(docs/PROTOCOL.md §6.15). Frames here are the RTU bytes from the slave address on; register
124 carries them without the CRC (the controller adds and checks it), register 241
(transparent transmission) carries them as they go on the bus, CRC included.
"""

from __future__ import annotations

from ..errors import BadInput, ControllerError
from ..records import Record

TYPE_CHECKING = False  # annotations only (docs/ARCHITECTURE.md §2)
if TYPE_CHECKING:
    from collections.abc import Sequence

# the tool board's rate table: registers 127/128 write and read the index into it (§6.8)
BAUD_RATES = (4800, 9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600,
              1000000, 1500000, 2000000, 2500000)
# GET_COMMON_PARAM (233) types holding the tool's timeouts, ms (§6.12)
TIMEOUT_PARAM = {"rtu": 4, "transparent": 5}
TIMEOUT_REGISTER = {"rtu": "tgpio_mb_tiout", "transparent": "tgpio_com_tiout"}
# the control box's RS-485 timeouts, ms: common parameters both ways (set 232, read 233; §6.12)
BOX_TIMEOUT_PARAM = {"rtu": 24, "transparent": 25}
MAX_TIMEOUT_MS = 0xFFFF  # a u16 on the wire

READ_COILS, READ_DISCRETE, READ_HOLDING, READ_INPUT = 0x01, 0x02, 0x03, 0x04
WRITE_COIL, WRITE_SINGLE, WRITE_MULTIPLE = 0x05, 0x06, 0x10
WRITE_COILS, MASK_WRITE, READ_WRITE = 0x0F, 0x16, 0x17
BIT_READS = (READ_COILS, READ_DISCRETE)
REGISTER_READS = (READ_HOLDING, READ_INPUT)
FUNCTION_NAMES = {READ_COILS: "read coils", READ_DISCRETE: "read discrete inputs",
                  READ_HOLDING: "read holding registers", READ_INPUT: "read input registers",
                  WRITE_COIL: "write single coil", WRITE_SINGLE: "write single register",
                  WRITE_MULTIPLE: "write multiple registers", WRITE_COILS: "write multiple coils",
                  MASK_WRITE: "mask write register", READ_WRITE: "read/write multiple registers"}
# the Modbus application protocol's limits on one request
MAX_READ_BITS, MAX_READ_REGISTERS, MAX_WRITE_REGISTERS = 2000, 125, 123
MAX_WRITE_BITS, MAX_READ_WRITE_WRITES = 1968, 121  # 0x0F's coils, 0x17's written registers
UNITS = (1, 247)  # slave addresses a request may name (0 is broadcast: no device answers it)
COIL_ON, COIL_OFF = 0xFF00, 0x0000

# exception code -> (name, meaning), as the Modbus application protocol defines them
EXCEPTIONS = {
    1: ("illegal-function", "the device does not support this function"),
    2: ("illegal-data-address", "the address (or address + count) is outside the device's map"),
    3: ("illegal-data-value", "a value in the request is not acceptable to the device"),
    4: ("server-device-failure", "the device failed while performing the request"),
    5: ("acknowledge", "accepted; the device needs a long time to finish it"),
    6: ("server-device-busy", "the device is busy with a long request; try again later"),
    8: ("memory-parity-error", "the device found a parity error in its memory"),
    10: ("gateway-path-unavailable", "a gateway could not route the request"),
    11: ("gateway-target-failed", "a gateway got no answer from the target device"),
}
ILLEGAL_FUNCTION, ILLEGAL_ADDRESS, ILLEGAL_VALUE = 1, 2, 3


def exception_info(code: int) -> tuple[str, str]:
    """(name, meaning) of a Modbus exception code."""
    return EXCEPTIONS.get(code, (f"exception-{code}", "an exception code the Modbus standard does not define"))


# -- CRC-16/MODBUS (reflected polynomial 0xA001, start 0xFFFF, sent low byte first) ---------------

def _crc_table() -> tuple[int, ...]:
    table = []
    for byte in range(256):
        crc = byte
        for _ in range(8):
            crc = (crc >> 1) ^ 0xA001 if crc & 1 else crc >> 1
        table.append(crc)
    return tuple(table)


_TABLE = _crc_table()


def crc16(data: bytes) -> int:
    crc = 0xFFFF
    for b in data:
        crc = (crc >> 8) ^ _TABLE[(crc ^ b) & 0xFF]
    return crc


def with_crc(frame: bytes) -> bytes:
    """The frame as it goes on the bus: the CRC appended, low byte first."""
    crc = crc16(frame)
    return bytes(frame) + bytes((crc & 0xFF, crc >> 8))


def crc_ok(frame: bytes) -> bool:
    """True when the frame's last two bytes are the CRC of the rest."""
    return len(frame) >= 3 and crc16(frame[:-2]) == frame[-2] | (frame[-1] << 8)


def strip_crc(frame: bytes) -> bytes:
    """The frame without its CRC; ControllerError when the CRC does not match (a garbled reply)."""
    if not crc_ok(frame):
        raise ControllerError(f"the reply's CRC does not match: {hexs(frame) or 'no bytes'}",
                              hint="check the wiring, the termination and the baud rate")
    return bytes(frame[:-2])


def hexs(data: bytes) -> str:
    return " ".join(f"{b:02x}" for b in data)


def parse_hex(words: list[str] | tuple[str, ...]) -> bytes:
    """Bytes typed as hex: "01 03 00 00", "0x01 0x03", "01030000" (BadInput on anything else)."""
    text = "".join(w[2:] if w.lower().startswith("0x") else w for w in " ".join(words).split())
    if not text:
        raise BadInput("no bytes given", hint="e.g. 01 03 00 00 00 02")
    if len(text) % 2 or any(c not in "0123456789abcdefABCDEF" for c in text):
        raise BadInput(f"not hex bytes: {' '.join(words)!r}", hint="two hex digits a byte, e.g. 01 03 00 00 00 02")
    return bytes.fromhex(text)


def baud_index(rate: int, what: str = "the tool's RS-485") -> int:
    """The table index of a baud rate (BadInput naming `what` when the table has no such rate)."""
    if rate not in BAUD_RATES:
        raise BadInput(f"{what} does not support {rate} bit/s",
                       hint="one of " + ", ".join(str(r) for r in BAUD_RATES))
    return BAUD_RATES.index(rate)


def bus_seconds(nbytes: int, rate: int) -> float:
    """Time a frame of nbytes takes on the bus at `rate`: 10 bits a byte (8N1) and the 3.5-byte gap."""
    return (nbytes + 3.5) * 10 / rate


# -- requests ------------------------------------------------------------------------------------

def _u16(v: int) -> bytes:
    return bytes((v >> 8 & 0xFF, v & 0xFF))


def _check(what: str, value: int, low: int, high: int) -> None:
    if not low <= value <= high:
        raise BadInput(f"{what} {value} is out of range ({low}-{high})")


def _check_span(address: int, count: int, limit: int) -> None:
    _check("address", address, 0, 0xFFFF)
    _check("count", count, 1, limit)
    if address + count > 0x10000:
        raise BadInput(f"address {address} + count {count} runs past the last address (65535)")


def read_request(unit: int, function: int, address: int, count: int) -> bytes:
    """Read coils (1), discrete inputs (2), holding (3) or input registers (4)."""
    _check("unit", unit, *UNITS)
    _check_span(address, count, MAX_READ_BITS if function in BIT_READS else MAX_READ_REGISTERS)
    return bytes((unit, function)) + _u16(address) + _u16(count)


def write_single_request(unit: int, address: int, value: int) -> bytes:
    _check("unit", unit, *UNITS)
    _check("address", address, 0, 0xFFFF)
    _check("value", value, 0, 0xFFFF)
    return bytes((unit, WRITE_SINGLE)) + _u16(address) + _u16(value)


def write_coil_request(unit: int, address: int, on: bool) -> bytes:
    _check("unit", unit, *UNITS)
    _check("address", address, 0, 0xFFFF)
    return bytes((unit, WRITE_COIL)) + _u16(address) + _u16(COIL_ON if on else COIL_OFF)


def write_multiple_request(unit: int, address: int, values: list[int]) -> bytes:
    _check("unit", unit, *UNITS)
    _check_span(address, len(values), MAX_WRITE_REGISTERS)
    for v in values:
        _check("value", v, 0, 0xFFFF)
    return (bytes((unit, WRITE_MULTIPLE)) + _u16(address) + _u16(len(values)) + bytes((2 * len(values),))
            + b"".join(_u16(v) for v in values))


def write_coils_request(unit: int, address: int, bits: list[int]) -> bytes:
    """Function 15: the coils packed eight a byte, the first in bit 0 (as the SDK packs them)."""
    _check("unit", unit, *UNITS)
    _check_span(address, len(bits), MAX_WRITE_BITS)
    data = pack_bits(bits)
    return bytes((unit, WRITE_COILS)) + _u16(address) + _u16(len(bits)) + bytes((len(data),)) + data


def mask_write_request(unit: int, address: int, and_mask: int, or_mask: int) -> bytes:
    """Function 22: the register becomes (value AND and_mask) OR (or_mask AND NOT and_mask)."""
    _check("unit", unit, *UNITS)
    _check("address", address, 0, 0xFFFF)
    _check("AND mask", and_mask, 0, 0xFFFF)
    _check("OR mask", or_mask, 0, 0xFFFF)
    return bytes((unit, MASK_WRITE)) + _u16(address) + _u16(and_mask) + _u16(or_mask)


def read_write_request(unit: int, read_address: int, read_count: int, write_address: int,
                       values: list[int]) -> bytes:
    """Function 23: write `values` from write_address on, then read read_count from read_address."""
    _check("unit", unit, *UNITS)
    _check_span(read_address, read_count, MAX_READ_REGISTERS)
    _check_span(write_address, len(values), MAX_READ_WRITE_WRITES)
    for v in values:
        _check("value", v, 0, 0xFFFF)
    return (bytes((unit, READ_WRITE)) + _u16(read_address) + _u16(read_count) + _u16(write_address)
            + _u16(len(values)) + bytes((2 * len(values),)) + b"".join(_u16(v) for v in values))


def masked(value: int, and_mask: int, or_mask: int) -> int:
    """A register after a mask write (the Modbus application protocol's rule)."""
    return (value & and_mask) | (or_mask & ~and_mask & 0xFFFF)


def pack_bits(bits: Sequence[int]) -> bytes:
    """Coils or inputs, eight to a byte, the first in the lowest bit (the Modbus application
    protocol's rule, over RTU and TCP alike: protocol/modbus_tcp.py uses these too)."""
    data = bytearray((len(bits) + 7) // 8)
    for i, b in enumerate(bits):
        if b:
            data[i // 8] |= 1 << (i % 8)
    return bytes(data)


def unpack_bits(data: bytes, count: int) -> list[int]:
    return [(data[i // 8] >> (i % 8)) & 1 for i in range(count)]


# -- replies, as the client reads them -------------------------------------------------------------

class Reply(Record):
    """A decoded reply: `values` are the registers or bits read, or the written value(s) echoed."""

    __slots__ = ("unit", "function", "address", "values", "exception")

    def __init__(self, unit: int, function: int, address: int | None = None,
                 values: list[int] | None = None, exception: int | None = None):
        self.unit, self.function, self.address = unit, function, address
        self.values, self.exception = values or [], exception


def _bad(message: str, reply: bytes) -> ControllerError:
    return ControllerError(f"the device's reply is not a Modbus reply to the request ({message}): "
                           f"{hexs(reply) or 'no bytes'}", hint="another device with the same address on the bus?")


def decode_reply(request: bytes, reply: bytes) -> Reply:
    """The reply (without CRC) to `request` (without CRC), checked against it: same unit, same
    function (or its exception), the counts and echoes the request implies."""
    unit, function = request[0], request[1]
    if len(reply) < 2 or reply[0] != unit:
        raise _bad("wrong unit" if reply else "empty", reply)
    if reply[1] == function | 0x80:
        if len(reply) < 3:
            raise _bad("exception without a code", reply)
        return Reply(unit, function, exception=reply[2])
    if reply[1] != function:
        raise _bad(f"function {reply[1]} answers function {function}", reply)
    address = int.from_bytes(request[2:4], "big")
    if function in BIT_READS or function in REGISTER_READS or function == READ_WRITE:
        count = int.from_bytes(request[4:6], "big")
        size = (count + 7) // 8 if function in BIT_READS else 2 * count
        if len(reply) < 3 or reply[2] != size or len(reply) != 3 + size:
            raise _bad(f"{size} data bytes expected", reply)
        data = reply[3:]
        if function in BIT_READS:
            values = unpack_bits(data, count)
        else:
            values = [int.from_bytes(data[i:i + 2], "big") for i in range(0, size, 2)]
        return Reply(unit, function, address, values)
    if function == MASK_WRITE:  # echoes the whole request
        if reply != request:
            raise _bad("the echo differs from the request", reply)
        return Reply(unit, function, address, [int.from_bytes(request[4:6], "big"), int.from_bytes(request[6:8], "big")])
    if reply[:6] != request[:6] or len(reply) != 6:  # writes echo the address and value (or count)
        raise _bad("the echo differs from the request", reply)
    if function == WRITE_COILS:
        return Reply(unit, function, address, unpack_bits(request[7:], int.from_bytes(request[4:6], "big")))
    if function == WRITE_MULTIPLE:
        return Reply(unit, function, address, [int.from_bytes(request[7 + i:9 + i], "big")
                                               for i in range(0, request[6], 2)])
    value = int.from_bytes(request[4:6], "big")
    return Reply(unit, function, address, [1 if value == COIL_ON else 0] if function == WRITE_COIL else [value])


# -- requests and replies, as a device reads and builds them -----------------------------------------

def exception_reply(unit: int, function: int, code: int) -> bytes:
    return bytes((unit, function | 0x80, code))


def registers_reply(unit: int, function: int, values: list[int]) -> bytes:
    return bytes((unit, function, 2 * len(values))) + b"".join(_u16(v) for v in values)


def bits_reply(unit: int, function: int, bits: list[int]) -> bytes:
    data = pack_bits(bits)
    return bytes((unit, function, len(data))) + data
