"""The Modbus-TCP map and frames (lite6cli/protocol/modbus_tcp.py): the document's table is the
map's, blocks do not overlap, the arguments are checked before anything is sent."""

from __future__ import annotations

from pathlib import Path

import pytest

from lite6cli.protocol import modbus_tcp as mb

ROOT = Path(__file__).resolve().parents[2]


def test_the_documents_table_is_generated_from_the_map():
    text = (ROOT / "docs/MODBUS_TCP.md").read_text(encoding="utf-8")
    start = text.index("<!-- generated: python -m lite6cli.protocol.modbus_tcp -->\n")
    body = text[text.index("\n", start) + 1:text.index("<!-- end generated -->")]
    assert body == mb.markdown_map()


def test_blocks_do_not_overlap_and_lie_in_their_table():
    for table in mb.TABLES:
        seen: set[int] = set()
        for b in (b for b in mb.MAP if b.table == table):
            span = set(range(b.start, b.stop))
            assert not span & seen, b.name
            assert b.stop <= mb.TABLE_SIZE[table]
            seen |= span


def test_the_manuals_examples_are_the_frames_built_here():
    # the request examples of the vendor's manual (function, bytes after the MBAP header)
    assert mb.frame(1, mb.read_pdu(mb.READ_COILS, 0, 16)).hex(" ") == "00 01 00 00 00 06 01 01 00 00 00 10"
    assert mb.frame(1, mb.write_coil_pdu(2, True)).hex(" ") == "00 01 00 00 00 06 01 05 00 02 ff 00"
    assert mb.frame(1, mb.write_coils_pdu(2, [1, 1, 1])).hex(" ") == "00 01 00 00 00 08 01 0f 00 02 00 03 01 07"
    assert mb.frame(1, mb.write_registers_pdu(3, [1234, 3456])).hex(" ") == \
        "00 01 00 00 00 0b 01 10 00 03 00 02 04 04 d2 0d 80"
    assert mb.frame(4, mb.mask_write_pdu(0, 0x000F, 0x0F00)).hex(" ") == "00 04 00 00 00 08 01 16 00 00 00 0f 0f 00"
    assert mb.frame(1, mb.read_write_pdu(3, 2, 0x20, [6, 4])).hex(" ") == \
        "00 01 00 00 00 0f 01 17 00 03 00 02 00 20 00 02 04 00 06 00 04"


def test_replies_are_parsed_and_exceptions_named():
    assert mb.parse_reply(mb.read_pdu(1, 0, 16), bytes.fromhex("01 02 f7 00")) == [1, 1, 1, 0, 1, 1, 1, 1] + [0] * 8
    assert mb.parse_reply(mb.read_pdu(3, 3, 2), bytes.fromhex("03 04 00 05 00 06")) == [5, 6]
    with pytest.raises(mb.ModbusException, match=r"exception 2 \(illegal data address\)"):
        mb.parse_reply(mb.read_pdu(3, 40, 1), bytes.fromhex("83 02"))
    with pytest.raises(ValueError):
        mb.parse_reply(mb.read_pdu(3, 3, 2), bytes.fromhex("03 02 00 05"))


@pytest.mark.parametrize("name,address,values,message", [
    ("tcp-pose", None, [1], "read-only"),
    ("user-register", 600, [1], "256-511"),
    ("user-register", None, [1], "give the address"),
    ("user-register", 511, [1, 2], "run past"),
    ("user-bit", 300, [2], "0 or 1"),
    ("robot-mode", None, [3], "cannot be set"),
    ("robot-state", None, [5], "cannot be set"),
    ("analog-output", 3, [10.5], "0-10 V"),
    ("user-register", 256, [70000], "does not fit"),
    ("blockly-task", 49, [1], "written whole"),
    ("no-such", None, [1], "no Modbus-TCP block"),
])
def test_bad_writes_are_refused_before_sending(name, address, values, message):
    with pytest.raises(ValueError, match=message):
        mb.set_request(name, address, values)


def test_writes_by_name_use_the_functions_a_plc_would():
    assert mb.set_request("user-register", 256, [7])[2] == mb.write_register_pdu(256, 7)
    assert mb.set_request("user-register", 256, [7, 8])[2] == mb.write_registers_pdu(256, [7, 8])
    assert mb.set_request("blockly-task", None, [1])[2] == mb.write_registers_pdu(48, [1])  # 16 only
    assert mb.set_request("controller-output", 2, [1])[2] == mb.write_coil_pdu(2, True)
    assert mb.set_request("analog-output", 3, [2.5])[2] == mb.write_register_pdu(3, 2500)
    block, start, pdu = mb.get_request("counter", 35)
    assert (start, pdu) == (34, mb.read_pdu(mb.READ_INPUT, 34, 2))  # one number in two registers
    assert mb.values_of(block, [1, 2]) == [65538]
