"""Self-checks for the SDK frame-capture harness (tests/interop/sdk_frames.py).

These tests prove the harness itself: that it records the SDK's own bytes, that
the canned replies satisfy the SDK (no timeouts, result code 0), and that the
recorded bytes are what the SDK really puts on a TCP socket.
"""
import math
import socket
import threading
import time

import pytest
from xarm.core.wrapper.uxbus_cmd_tcp import UxbusCmdTcp

from . import sdk_frames

capture = sdk_frames.capture
capture_one = sdk_frames.capture_one
capture_full = sdk_frames.capture_full
hexs = sdk_frames.hexs

pytestmark = pytest.mark.skipif(sdk_frames.sdk_version() != "1.18.4",
                                reason="harness expectations pinned to xarm-python-sdk 1.18.4")


def test_motion_enable_manual_example():
    assert hexs(capture_one(lambda c: c.motion_en(8, 1))) == "00 01 00 02 00 03 0B 08 01"


def test_get_version_connect_frame():
    assert hexs(capture_one(lambda c: c.get_version())) == "00 01 00 02 00 01 01"


def test_call_gets_well_formed_reply_and_succeeds():
    res = capture_full(lambda c: c.get_tcp_pose())
    assert res.result == [0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    # reply echoes tid / protocol / register, state 0, 24 parameter bytes
    assert res.replies == [bytes.fromhex("0001 0002 001A 29 00") + bytes(24)]
    assert capture_full(lambda c: c.motion_en(8, 1)).result == [0]


def test_protocol_and_tid_selection_and_wrap():
    frames = capture(lambda c: [c.get_state() for _ in range(3)], protocol=3, tid=65534)
    assert [hexs(f) for f in frames] == [
        "FF FE 00 03 00 01 0D", "FF FF 00 03 00 01 0D", "00 01 00 03 00 01 0D"]
    res = capture_full(lambda c: c.get_state(), tid=65535)
    assert res.next_tid == 1      # 65535 wraps to 1, never 0


def test_tid_counter_is_per_instance():
    with sdk_frames.session() as (a, port_a), sdk_frames.session(tid=100) as (b, port_b):
        a.get_state()
        a.get_state()
        b.get_state()
    assert [sdk_frames.parse_frame(f).tid for f in port_a.frames] == [1, 2]
    assert [sdk_frames.parse_frame(f).tid for f in port_b.frames] == [100]
    # a fresh SDK object always starts at 1 with protocol 2
    fresh = UxbusCmdTcp(sdk_frames.FakePort())
    assert fresh._get_trans_id() == 1 and fresh.get_protocol_identifier() == 2


def test_state_byte_and_canned_reply_are_passed_to_sdk():
    assert capture_full(lambda c: c.get_state(), state=0x40).result[0] == 1   # ERR_CODE
    assert capture_full(lambda c: c.get_state(), state=0x08).result[0] == 10  # INVALID
    # 128 read decodes its 4 result bytes big-endian (manual: 00 00 07 0D = 1805)
    res = capture_full(lambda c: c.tgpio_addr_r16(0x0A17), replies={128: b"\x00\x00\x07\x0D"})
    assert res.result == [0, 1805]
    assert hexs(res.frames[0]) == "00 01 00 02 00 04 80 09 0A 17"


def test_variable_length_reads_complete():
    # registers the SDK reads with num=-1 still get a decodable reply
    assert capture_full(lambda c: c.cgpio_get_state()).result[0] == 0
    assert capture_full(lambda c: c.get_traj_speeding(10)).result[0] == 0
    assert capture_full(lambda c: c.get_common_param(6)).result[0] == 0


def test_standard_modbus_frames_also_captured():
    res = capture_full(lambda c: c.read_holding_registers(0x0010, 2))
    assert hexs(res.frames[0]) == "00 01 00 00 00 06 01 03 00 10 00 02"
    assert res.result == (0, [0, 0])


def test_multi_frame_call_and_feedback_type():
    # set_nfp32 with a feedback key first switches the feedback mask (254), then moves
    seen = []
    res = capture_full(
        lambda c: c.move_joint([0] * 7, 0.35, 8.7, 0, feedback_key="k"),
        cmd_kwargs={"set_feedback_key_tranid": lambda key, tid, fb: seen.append((key, tid, fb))})
    assert [f[6] for f in res.frames] == [254, 23, 254]
    assert hexs(res.frames[0]) == "00 01 00 02 00 02 FE 02"
    assert hexs(res.frames[2]) == "00 03 00 02 00 02 FE 00"
    assert seen == [("k", 2, 0)]   # SDK passes its stored mask (still 0)


def test_capture_is_fast_and_skips_sdk_sleeps():
    t0 = time.perf_counter()
    res = capture_full(lambda c: c.save_traj("test.traj"))      # SDK sleeps 2 s here
    assert time.perf_counter() - t0 < 1.5  # the SDK's 2 s sleep was skipped (a bound on it, not on this machine)
    assert res.sleeps == [2]
    assert len(res.frames[0]) == 7 + 81
    t0 = time.perf_counter()
    for _ in range(200):
        capture(lambda c: c.move_line_common([200, 50, 200, math.pi, 0, 0], 100, 2000, 0, -1))
    # ~1 ms each on an idle machine; the bound is ten times that, so a loaded machine passes and
    # a capture that waits on a socket or an SDK sleep (tens of ms at least) does not
    assert (time.perf_counter() - t0) / 200 < 0.05


def test_no_reply_pending_fails_fast():
    with sdk_frames.session() as (cmd, _port):
        t0 = time.perf_counter()
        with pytest.raises(sdk_frames.NoReplyError):
            cmd.recv_modbus_response(13, 1, 1, 5)
        assert time.perf_counter() - t0 < 0.5


def test_captured_bytes_equal_bytes_on_real_tcp_socket():
    """Drive the SDK's own SocketPort against a 127.0.0.1 listener and compare
    the bytes received there with the harness capture."""
    from xarm.core.comm.socket_port import SocketPort

    srv = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    srv.bind(("127.0.0.1", 0))
    srv.listen(1)
    srv.settimeout(5)
    port = srv.getsockname()[1]
    received = bytearray()
    want = capture(lambda c: (c.move_joint([math.pi / 3, 0, 0, 0, 0, 0, 0], 0.3490658, 8.7266464, 0),
                              c.tgpio_addr_w16(0x0A15, 257.0)), protocol=3, tid=7)
    total = sum(len(f) for f in want)

    def serve():
        conn, _ = srv.accept()
        conn.settimeout(5)
        with conn:
            while len(received) < total:
                chunk = conn.recv(4096)
                if not chunk:
                    break
                received.extend(chunk)

    t = threading.Thread(target=serve, daemon=True)
    t.start()
    old_default = socket.getdefaulttimeout()      # SocketPort sets it process-wide
    try:
        sp = SocketPort("127.0.0.1", port, forbid_uds=True)
        assert sp.connected
        cmd = UxbusCmdTcp(sp)
        cmd.set_protocol_identifier(3)
        cmd._transaction_id = 7
        cmd.set_timeout(0.01)                   # nobody answers; keep the wait short
        cmd.move_joint([math.pi / 3, 0, 0, 0, 0, 0, 0], 0.3490658, 8.7266464, 0)
        cmd.tgpio_addr_w16(0x0A15, 257.0)
        t.join(5)
        sp.close()
    finally:
        socket.setdefaulttimeout(old_default)
        srv.close()
    assert bytes(received) == b"".join(want)
