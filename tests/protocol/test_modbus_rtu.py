"""Modbus-RTU framing (protocol/modbus_rtu.py): the CRC, requests, and replies read back."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from lite6cli.errors import BadInput, ControllerError
from lite6cli.protocol import modbus_rtu as M


def test_the_crc_of_known_frames():
    # the Modbus over serial line specification's example and two common requests
    assert M.with_crc(bytes.fromhex("010300000002")).hex() == "010300000002c40b"
    assert M.with_crc(bytes.fromhex("0103000a0001")).hex() == "0103000a0001a408"
    assert M.crc16(b"123456789") == 0x4B37  # the CRC-16/MODBUS check value


@given(st.binary(min_size=1, max_size=300))
def test_a_framed_message_checks_and_strips_back(data):
    framed = M.with_crc(data)
    assert M.crc_ok(framed) and M.strip_crc(framed) == data


@given(st.binary(min_size=1, max_size=300), st.data())
def test_any_single_bit_flip_is_caught(data, draw):
    framed = bytearray(M.with_crc(data))
    bit = draw.draw(st.integers(0, 8 * len(framed) - 1))
    framed[bit // 8] ^= 1 << (bit % 8)
    assert not M.crc_ok(bytes(framed))
    with pytest.raises(ControllerError, match="CRC"):
        M.strip_crc(bytes(framed))


@given(st.integers(1, 247), st.integers(0, 0xFFFF - 124), st.integers(1, 125))
def test_a_register_read_decodes_its_reply(unit, address, count):
    req = M.read_request(unit, M.READ_HOLDING, address, count)
    values = [(address + i) & 0xFFFF for i in range(count)]
    reply = M.decode_reply(req, M.registers_reply(unit, M.READ_HOLDING, values))
    assert (reply.unit, reply.function, reply.address, reply.values, reply.exception) == \
        (unit, 3, address, values, None)


@given(st.lists(st.integers(0, 1), min_size=1, max_size=2000))
def test_a_bit_read_decodes_its_reply(bits):
    req = M.read_request(1, M.READ_COILS, 0, len(bits))
    assert M.decode_reply(req, M.bits_reply(1, M.READ_COILS, bits)).values == bits


def test_requests_are_the_standard_bytes():
    assert M.read_request(1, M.READ_INPUT, 8, 2).hex() == "010400080002"
    assert M.write_single_request(2, 1, 0xABCD).hex() == "02060001abcd"
    assert M.write_coil_request(1, 3, True).hex() == "01050003ff00"
    assert M.write_coil_request(1, 3, False).hex() == "010500030000"
    assert M.write_multiple_request(1, 0, [10, 0x1234]).hex() == "01100000000204000a1234"


@pytest.mark.parametrize("build", [
    lambda: M.read_request(0, 3, 0, 1), lambda: M.read_request(248, 3, 0, 1),
    lambda: M.read_request(1, 3, 0, 126), lambda: M.read_request(1, 1, 0, 2001),
    lambda: M.read_request(1, 3, 0xFFFF, 2), lambda: M.read_request(1, 3, 0, 0),
    lambda: M.write_single_request(1, 0, 0x10000), lambda: M.write_multiple_request(1, 0, [0] * 124),
    lambda: M.write_multiple_request(1, 0, []), lambda: M.baud_index(1234),
    lambda: M.parse_hex(["zz"]), lambda: M.parse_hex(["123"]), lambda: M.parse_hex([]),
])
def test_a_bad_request_is_bad_input(build):
    with pytest.raises(BadInput):
        build()


def test_hex_as_users_type_it():
    assert M.parse_hex(["01", "03", "0x00", "0000", "02"]) == bytes.fromhex("010300000002")


def test_exceptions_and_writes_are_decoded():
    req = M.read_request(1, M.READ_HOLDING, 7, 2)
    r = M.decode_reply(req, M.exception_reply(1, 3, 2))
    assert r.exception == 2 and M.exception_info(2)[0] == "illegal-data-address"
    assert M.exception_info(1)[0] == "illegal-function" and M.exception_info(99)[0] == "exception-99"
    w = M.write_multiple_request(1, 4, [5, 6])
    assert M.decode_reply(w, w[:6]).values == [5, 6]
    c = M.write_coil_request(1, 3, True)
    assert M.decode_reply(c, c).values == [1]


@pytest.mark.parametrize("reply", ["", "02030200", "0104020000", "0103020000", "010301", "0106000000ff"])
def test_a_reply_that_does_not_answer_the_request_is_refused(reply):
    req = M.read_request(1, M.READ_HOLDING, 0, 2) if not reply.startswith("0106") else \
        M.write_single_request(1, 0, 1)
    with pytest.raises(ControllerError):
        M.decode_reply(req, bytes.fromhex(reply))


def test_bus_time():
    assert M.bus_seconds(8, 9600) == pytest.approx(11.5 * 10 / 9600)
    assert M.BAUD_RATES.index(2000000) == 11 and M.baud_index(115200) == 5
