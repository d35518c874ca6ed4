"""A controller that sends more, less, too much or nonsense: bounded work and true messages."""

from __future__ import annotations

import time

import pytest

from lite6cli.client.connection import MAX_FEEDBACK, Connection
from lite6cli.client.transport import TcpTransport

from ..standin import StandIn, feedback, with_floats, with_trailing


@pytest.fixture
def scripted():
    stands: list[StandIn] = []

    def make(script) -> StandIn:
        stands.append(StandIn(script=script))
        return stands[-1]

    yield make
    for s in stands:
        s.close()


# -- liberal in what the controller sends (docs/PROTOCOL.md §15.16) ---------------------------

@pytest.mark.parametrize("args", [
    ("gripper", "open"), ("gpio", "tool", "set", "0", "1"), ("set", "collision-sensitivity", "3"),
    ("get", "joints"), ("get", "position"), ("enable",), ("move", "joint", "10", "0", "0", "0", "0", "0"),
])
def test_replies_with_trailing_bytes_are_read_by_every_command(lite6, scripted, args):
    s = scripted(lambda request, reply: with_trailing(reply, bytes(range(16))))
    r = lite6("-r", s.target, *args)
    assert r.returncode == 0, r.stderr


def test_trace_shows_the_trailing_bytes(lite6, scripted):
    s = scripted(lambda request, reply: with_trailing(reply, b"\xab\xcd"))
    r = lite6("-r", s.target, "--trace", "get", "position")
    assert r.returncode == 0, r.stderr
    assert "get_tcp_pose" in r.stderr and "2 trailing bytes not in the register's layout (ignored): ab cd" in r.stderr


def test_a_reply_shorter_than_its_register_is_a_clear_error(lite6, scripted):
    def short(request, reply):
        return reply[:4] + b"\x00\x06" + reply[6:12] if request[6] == 41 else reply

    r = lite6("-r", scripted(short).target, "get", "position")
    assert r.returncode == 3
    assert "malformed reply to get_tcp_pose" in r.stderr
    assert "a reply of 4 parameter bytes is shorter than any form it has (sizes 24)" in r.stderr


# -- non-finite numbers are a malformed reply ----------------------------------------------

@pytest.mark.parametrize("args,register,bad", [
    (("get", "joints"), 42, float("nan")),
    (("get", "position"), 41, float("inf")),
    (("get", "position"), 41, float("-inf")),
    (("kin", "fk", "0", "0", "0", "0", "0", "0"), 44, float("nan")),
])
def test_non_finite_values_from_the_controller_exit_3(lite6, scripted, args, register, bad):
    s = scripted(lambda request, reply: with_floats(reply, 1.0, bad) if request[6] == register else reply)
    r = lite6("-r", s.target, *args)
    assert r.returncode == 3, (r.stdout, r.stderr)
    assert "malformed reply" in r.stderr and "is not a finite number" in r.stderr
    assert r.stdout == ""


# -- bounded buffers, --timeout, what was received --------------------------------------------

def test_a_flood_of_feedback_frames_is_kept_within_a_bound(scripted):
    flood = feedback() * 3000
    s = scripted(lambda request, reply: flood + reply)
    conn = Connection(TcpTransport("127.0.0.1", s.port, 3.0), 3.0)
    try:
        conn.handshake()
        for _ in range(5):
            assert conn.request("get_state").params == {"state": 2}
        assert len(conn.feedback) == MAX_FEEDBACK
    finally:
        conn.close()


def test_a_motion_request_honours_timeout(lite6, scripted):
    s = scripted(lambda request, reply: b"" if request[6] == 23 else reply)
    start = time.monotonic()
    r = lite6("-r", s.target, "--timeout", "0.4", "move", "joint", "10", "0", "0", "0", "0", "0")
    assert r.returncode == 3 and "no reply to move_joint" in r.stderr and "within 0.4 s" in r.stderr
    assert "nothing was received" in r.stderr
    assert time.monotonic() - start < 8  # not the old fixed 10 s


def test_garbage_instead_of_a_reply_is_named(lite6, scripted):
    def garbage(request, reply):
        if request[6] != 42:
            return reply
        stray = bytearray(reply)
        stray[0:2] = (0xBEEF).to_bytes(2, "big")  # another request's transaction id
        return bytes(stray) * 3 + feedback() + b"\x00\x01\x00\x03\xff\xff\x2a"  # then a frame cut short

    r = lite6("-r", scripted(garbage).target, "--timeout", "0.5", "get", "joints")
    assert r.returncode == 3
    assert "no reply to get_joint_pos" in r.stderr
    assert "3 frames with other transaction ids, 1 feedback frame, 7 bytes that do not complete a frame" \
        in r.stderr
