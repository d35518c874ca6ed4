"""Commands put exactly the frames docs/PROTOCOL.md gives on the wire (recorded by a stand-in)."""

from __future__ import annotations

import math
import struct

from lite6cli.protocol import decode_request


def body(frame: bytes) -> str:
    """The frame without its transaction id (which depends on what went before)."""
    return frame[2:].hex(" ").upper()


def f32(*values: float) -> str:
    return struct.pack(f"<{len(values)}f", *values).hex(" ").upper()


def test_connect_sends_get_version_with_protocol_2_then_3(lite6, standin):
    r = lite6("-r", standin.target, "get", "joints")
    assert r.returncode == 0, r.stderr
    first, second = standin.frames[0], standin.frames[1]
    assert first.hex(" ") == "00 01 00 02 00 01 01"
    assert second[2:4] == b"\x00\x03" and second[6] == 42


def test_move_joint_frame(lite6, standin):
    r = lite6("-r", standin.target, "move", "joint", "60", "0", "0", "0", "0", "0", "--speed", "20",
              "--acc", "500")
    assert r.returncode == 0, r.stderr
    (frame,) = standin.frames_of(23)
    # docs/PROTOCOL.md §6.3 manual example, protocol 3 after the handshake
    assert body(frame) == ("00 03 00 29 17 92 0A 86 3F" + " 00" * 24 + " C2 B8 B2 3E 58 A0 0B 41 00 00 00 00")


def test_move_line_frame_is_the_sdk_common_form(lite6, standin):
    r = lite6("-r", standin.target, "move", "line", "200", "50", "200", "180", "0", "0", "--speed", "100")
    assert r.returncode == 0, r.stderr
    (frame,) = standin.frames_of(21)
    expected = ("00 03 00 2C 15 00 00 48 43 00 00 48 42 00 00 48 43 DB 0F 49 40" + " 00" * 8
                + " 00 00 C8 42 00 00 FA 44 00 00 00 00 00 00 80 BF 00 00 00")
    assert body(frame) == expected


def test_set_tcp_offset_frame(lite6, standin):
    r = lite6("-r", standin.target, "set", "tcp-offset", "600", "0", "200", "180", "0", "0")
    assert r.returncode == 2 and "X = 600" in r.stderr and standin.frames_of(35) == []
    # the manual's example (400, 0, 200, pi, 0, 0)
    r = lite6("-r", standin.target, "set", "tcp-offset", "400", "0", "200", "180", "0", "0")
    assert r.returncode == 0, r.stderr
    (frame,) = standin.frames_of(35)
    assert body(frame) == ("00 03 00 19 23 00 00 C8 43 00 00 00 00 00 00 48 43 DB 0F 49 40"
                           " 00 00 00 00 00 00 00 00")
    assert body(frame) == "00 03 00 19 23 " + f32(400, 0, 200, math.pi, 0, 0)
    assert standin.frames[-1][6] == 12  # then state ready, as the controller resets on this setting


def test_gpio_tool_set_frame(lite6, standin):
    r = lite6("-r", standin.target, "gpio", "tool", "set", "0", "1")
    assert r.returncode == 0, r.stderr
    (frame,) = standin.frames_of(127)
    assert body(frame) == "00 03 00 09 7F 09 0A 15 00 80 80 43 01"


def test_gripper_open_frames(lite6, standin):
    r = lite6("-r", standin.target, "gripper", "open")
    assert r.returncode == 0, r.stderr
    writes = standin.frames_of(127)
    # docs/PROTOCOL.md §11: TO0 = 1 then TO1 = 0, each with the sync byte
    assert [body(f) for f in writes] == ["00 03 00 09 7F 09 0A 15 00 80 80 43 01",
                                        "00 03 00 09 7F 09 0A 15 00 00 00 44 01"]


def test_bad_input_sends_nothing(lite6, standin):
    r = lite6("-r", standin.target, "move", "joint", "0", "0", "-30", "0", "0", "0")
    assert r.returncode == 2 and "J3 = -30" in r.stderr
    assert standin.frames == []  # not even a connection's first frame


def test_transaction_ids_count_up(lite6, standin):
    lite6("-r", standin.target, "status")
    tids = [int.from_bytes(f[:2], "big") for f in standin.frames]
    assert tids == list(range(1, len(tids) + 1))
    assert all(decode_request(f).protocol == 3 for f in standin.frames[1:])
