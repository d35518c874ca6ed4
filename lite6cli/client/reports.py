"""Report streams from a controller: the TCP report ports, or the embedded simulator."""

from __future__ import annotations

import socket
import time
from collections.abc import Iterator

from ..errors import ConnectionFailed
from ..protocol.errors import CodecError
from ..protocol.reports import STREAM_PORTS, ReportSplitter


def read_reports(arm, stream: str = "rich", count: int | None = None,
                 interval: float | None = None) -> Iterator[bytes]:
    """Report frames as the controller pushes them (embedded: generated at the stream's rate)."""
    transport = arm.conn.transport
    if hasattr(transport, "sim"):
        period = interval or (0.01 if stream == "develop" else 0.2)
        n = 0
        while count is None or n < count:
            if n:
                time.sleep(period)
            yield transport.sim.report(stream)
            n += 1
        return
    host, port = getattr(transport, "host", None), getattr(transport, "port", None)
    if host is None:
        return
    report_port = STREAM_PORTS[stream] + port - 502
    try:
        sock = socket.create_connection((host, report_port), timeout=arm.conn.timeout)
    except OSError as exc:
        raise ConnectionFailed(f"cannot open the {stream} report stream on {host}:{report_port}: {exc}") from None
    splitter = ReportSplitter()
    n = 0
    try:
        while count is None or n < count:
            try:
                data = sock.recv(65536)
            except TimeoutError:
                raise ConnectionFailed(f"the {stream} report stream went silent") from None
            if not data:
                raise ConnectionFailed(f"the {stream} report stream closed")
            try:
                frames = splitter.feed(data)
            except CodecError as exc:
                raise ConnectionFailed(f"garbled report stream: {exc}") from None
            for frame in frames:
                yield frame
                n += 1
                if count is not None and n >= count:
                    return
    finally:
        sock.close()
