"""The simulator's G-code port: lines in, five bytes out, motion as the protocol requests it
(docs/PROTOCOL.md §16); arcs stay on their circle."""

from __future__ import annotations

import math
import socket

import pytest

from lite6cli import kinematics as kin
from lite6cli.protocol.ports import shifted
from lite6cli.sim.gcode import CODE_BAD_LINE, CODE_NOT_READY, GcodeSession, feed
from lite6cli.sim.motion import TICK

from ..helpers import serving
from .wire import Wire


def ready_at_start() -> tuple[Wire, GcodeSession]:
    w = Wire()
    w.ready()
    s = GcodeSession(w.ctl)
    assert s.handle_line(b"G0X250Y0Z200A180B0C0")[0] == 0
    w.settle()
    return w, s


def sampled_path(w: Wire) -> list[list[float]]:
    out = []
    while w.ctl.current or w.ctl.queue:
        w.wait(TICK)
        out.append(list(kin.fk(w.ctl.s.joints)[:3]))
    return out


def decode(reply: bytes) -> tuple[int, int, int, int, int]:
    return reply[0], reply[1] >> 4, reply[1] & 15, reply[2], reply[3] << 8 | reply[4]


def test_a_line_is_answered_with_code_mode_state_error_and_count():
    w, s = ready_at_start()
    code, mode, state, err, count = decode(s.handle_line(b"G1X260F600"))
    assert (code, mode, err) == (0, 0, 0) and state == 1 and count == 1
    assert decode(s.handle_line(b"G4P1"))[4] == 2


def test_a_line_it_cannot_read_is_code_12_and_moves_nothing():
    w, s = ready_at_start()
    reply = s.handle_line(b"G1X260S3")
    assert reply[0] == CODE_BAD_LINE and not w.ctl.queue and s.problems[0].col == 7


def test_a_disabled_arm_is_not_ready():
    w = Wire()
    s = GcodeSession(w.ctl)
    assert s.handle_line(b"G0X250Y0Z200")[0] == CODE_NOT_READY


def test_lines_are_split_on_newlines_and_blank_lines_get_no_reply():
    w, s = ready_at_start()
    rest, replies = feed(s, b"", b"G91\n\nG1X5F600\r\nG1Y")
    assert len(replies) == 2 and rest == b"G1Y"


@pytest.mark.parametrize("program, center, radius", [
    (b"G2X270Y0R10F1200", (260, 0, 200), 10),  # half a circle, clockwise, by R
    (b"G3X250Y0I20J0P2F3000", (270, 0, 200), 20),  # two full turns by I/J
    (b"G18G3X270Z200I10K0F1200", (260, 0, 200), 10),  # in the ZX plane
])
def test_arcs_stay_within_0_05_mm_of_the_true_circle(program, center, radius):
    w, s = ready_at_start()
    for line in program.replace(b"G3", b"\nG3").replace(b"G2", b"\nG2").split(b"\n"):
        if line:
            assert s.handle_line(line)[0] == 0, line
    path = sampled_path(w)
    assert len(path) > 50
    assert max(abs(math.dist(p, center) - radius) for p in path) < 0.05
    assert path[-1] == pytest.approx(list(s.interp.position[:3]), abs=0.05)


def test_the_served_simulator_listens_on_the_shifted_port_and_the_sdk_client_agrees():
    from xarm.tools.gcode import GcodeClient

    with serving(50.0) as sim:
        port = int(sim.target.rsplit(":", 1)[1])
        client = GcodeClient.__new__(GcodeClient)  # its constructor dials port 504 itself
        client.logger = __import__("logging").getLogger("test")
        client.sock = socket.create_connection(("127.0.0.1", shifted(port)["gcode"]), timeout=5)
        client._lock = __import__("threading").Lock()
        try:
            code, (mode, state, err, count) = client.execute("G0 X250 Y0 Z200 ; not enabled yet")
            assert (code, err) == (CODE_NOT_READY, 0)
            client.execute("M100 P1")
            client.execute("M104 P0")
            code, (mode, state, err, count) = client.execute("g1 x260 (lower case) f600")
            assert (code, mode, err) == (0, 0, 0) and count >= 1
        finally:
            client.close()


def test_enable_mode_and_state_lines_answer_0_whatever_the_state():
    w = Wire()  # powered on: disabled, state 4
    s = GcodeSession(w.ctl)
    for line in (b"M100P1", b"M103P0", b"M104P0"):
        code, _mode, _state, err, _count = decode(s.handle_line(line))
        assert (code, err) == (0, 0), line
    assert decode(s.handle_line(b"M103P1"))[0] == 0  # a mode change: state 5 afterwards, still 0
    assert decode(s.handle_line(b"G0X250Y0Z200"))[0] == CODE_NOT_READY  # a move it refuses


def test_the_vendor_clients_execute_file_runs_a_program_that_enables_the_arm_first(tmp_path):
    from xarm.tools.gcode import GcodeClient

    program = tmp_path / "part.nc"
    program.write_text("M100 P1\nM103 P0\nM104 P0\nG90\nG0 X250 Y0 Z200 A180 B0 C0\n"
                       "G1 X270 Y20 Z180 F3000\nM30\n")
    with serving(50.0) as sim:
        port = int(sim.target.rsplit(":", 1)[1])
        client = GcodeClient.__new__(GcodeClient)  # its constructor dials port 504 itself
        client.logger = __import__("logging").getLogger("test")
        client.sock = socket.create_connection(("127.0.0.1", shifted(port)["gcode"]), timeout=10)
        client._lock = __import__("threading").Lock()
        try:
            assert client.execute_file(str(program)) == 0
        finally:
            client.close()
        import time

        deadline = time.monotonic() + 30
        while sim.call(lambda c: bool(c.current or c.queue)) and time.monotonic() < deadline:
            time.sleep(0.02)
        pose = sim.call(lambda c: c.tcp_pose())
    assert pose[:3] == pytest.approx([270, 20, 180], abs=0.05)
