"""Every transport reads report streams its own way, and nothing reaches past the bytes."""

from __future__ import annotations

import threading
import time

import pytest

from lite6cli.client.arm import Arm
from lite6cli.client.connection import Connection
from lite6cli.client.transport import DryRunTransport, EmbeddedTransport, TcpTransport
from lite6cli.errors import ConnectionFailed
from lite6cli.protocol.ports import shifted
from lite6cli.protocol.reports import STREAM_SIZES, decode_report
from lite6cli.sim.embedded import EmbeddedSim

from ..helpers import serving


@pytest.fixture
def embedded(tmp_path):
    transport = EmbeddedTransport(EmbeddedSim(path=tmp_path / "default.json", speed=50))
    yield transport
    transport.close()


@pytest.mark.parametrize("stream", sorted(STREAM_SIZES))
def test_the_embedded_transport_generates_decodable_frames(embedded, stream):
    frames = list(embedded.reports(stream, count=3, interval=0.001))
    assert len(frames) == 3
    reports = [decode_report(f) for f in frames]
    assert {r.stream for r in reports} == {stream} and {r.size for r in reports} == {STREAM_SIZES[stream]}


def test_embedded_reports_come_at_the_asked_interval_and_follow_the_arm(embedded):
    arm = Arm(Connection(embedded)).connect()
    arm.enable()
    arm.move_joint([0.5, 0, 0.5, 0, 0, 0], speed=1.0, acc=10.0)
    start = time.monotonic()
    frames = list(arm.reports("normal", count=3, interval=0.05))
    assert time.monotonic() - start >= 0.1  # two waits between three frames
    assert decode_report(frames[-1]).joints[0] > decode_report(frames[0]).joints[0]


def test_embedded_reports_and_requests_from_two_threads_do_not_interleave(embedded):
    arm = Arm(Connection(embedded)).connect()
    errors: list[BaseException] = []

    def read() -> None:
        try:
            for frame in embedded.reports("rich", count=200, interval=1e-4):
                decode_report(frame)
        except BaseException as exc:  # noqa: BLE001 - reported below
            errors.append(exc)

    reader = threading.Thread(target=read)
    reader.start()
    for _ in range(200):
        assert arm.state() in (0, 4, 5)
    reader.join(10)
    assert not errors and not reader.is_alive()


def test_a_dry_run_has_no_report_streams():
    transport = DryRunTransport(lambda frame: None)
    assert list(transport.reports("rich", count=1)) == []
    assert Arm(Connection(transport), dry_run=True).report_once("rich") is None


def test_tcp_reads_the_report_port_shifted_from_the_control_port():
    with serving(50) as thread:
        port = thread.server.port
        transport = TcpTransport("127.0.0.1", port, 2.0)
        try:
            for stream, size in STREAM_SIZES.items():
                frames = list(transport.reports(stream, count=2))
                assert [decode_report(f).size for f in frames] == [size, size]
            arm = Arm(Connection(transport)).connect()
            assert decode_report(arm.report_once("normal")).stream == "normal"
        finally:
            transport.close()


def test_tcp_says_which_report_port_it_could_not_open():
    with serving(50) as thread:
        port = thread.server.port
        transport = TcpTransport("127.0.0.1", port, 1.0)
    try:  # the simulator has stopped: nothing listens on its report ports any more
        with pytest.raises(ConnectionFailed, match=f"rich report stream on 127.0.0.1:{shifted(port)['rich']}"):
            list(transport.reports("rich", count=1))
    finally:
        transport.close()
