"""Entries of docs/PROTOCOL.md §15 that no other test covered: what lite6 does where the
controller or the vendor SDK departs from the manual."""

from __future__ import annotations

import struct

from lite6cli.protocol import ReportSplitter, decode_report, decode_response, encode_report
from tests.sim.wire import Wire


def _with_size_field(frame: bytes, size: int) -> bytes:
    return struct.pack(">I", size) + frame[4:]


def test_old_firmware_report_sizes_233_and_133_are_read_as_245_and_145():
    rich = encode_report({"state": 2, "cmdnum": 3}, "rich", 245)
    normal = encode_report({"state": 1, "cmdnum": 4}, "normal", 145)
    stream = _with_size_field(rich, 233) + _with_size_field(normal, 133) + rich
    splitter = ReportSplitter()
    frames = [f for i in range(0, len(stream), 50) for f in splitter.feed(stream[i:i + 50])]
    assert [len(f) for f in frames] == [245, 145, 245]  # the 12 uncounted bytes stay in their frame
    assert frames[0] == rich and frames[1] == normal  # size field rewritten to what was sent
    assert [decode_report(f).cmdnum for f in frames] == [3, 4, 3]
    assert splitter.pending == 0


def test_a_trailing_cmd_count_the_sdk_ignores_decodes_with_or_without_it():
    # the manual's system_control reply carries a u16 cmd-count (length 4); the SDK reads none
    assert decode_response(bytes.fromhex("00 01 00 02 00 04 0A 00 00 05")).params == {"cmd_count": 5}
    assert decode_response(bytes.fromhex("00 01 00 02 00 02 0A 00")).params == {}


def test_common_param_integers_go_in_little_endian_and_come_back_big_endian():
    w = Wire()
    # an integer type (11); type 6 is six floats in the SDK, which come back as they went
    w("set_common_param", param_type=11, value=struct.pack("<i", 1805))
    assert w("get_common_param", param_type=11)["value"] == struct.pack(">i", 1805)
    floats = struct.pack("<6f", 1, 2, 3, 4, 5, 6)
    w("set_common_param", param_type=6, value=floats)
    assert w("get_common_param", param_type=6)["value"] == floats


def test_the_version_string_keeps_a_nul_inside_its_40_bytes():
    # the SDK cuts the string at its first NUL; without one it drops the last character
    payload = Wire().raw("get_version").payload
    assert len(payload) == 40 and b"\x00" in payload
    text = payload[: payload.index(b"\x00")].decode()
    assert text.startswith("6,9,") and text.rsplit(",", 1)[1].startswith("v")
