"""Byte transports to a controller: a TCP socket, the in-process simulator, or a dry run.

All three carry the same bytes; the connection above them neither knows nor
cares which one it has. Each also reads the report streams (docs/PROTOCOL.md §7)
its own way: `reports(stream, count, interval)`.
"""

from __future__ import annotations

import os
import select
import socket
import time
from _thread import RLock  # what threading.RLock is, without importing threading
from collections.abc import Callable, Iterator

from ..errors import ConnectionFailed

TYPE_CHECKING = False  # the interface is for type checkers: typing costs a one-off command ~3 ms
if TYPE_CHECKING:
    from typing import Protocol

    class InProcessSimulator(Protocol):
        """What EmbeddedTransport needs of the in-process simulator (sim/embedded.py), by shape:
        the client does not import sim/ (docs/ARCHITECTURE.md §1)."""

        name: str
        pushed: list[bytes]  # feedback frames waiting for the client

        def request(self, frame: bytes) -> bytes | None: ...

        def report(self, stream: str) -> bytes: ...

        def admin(self, request: dict) -> dict: ...

        def studio(self, path: str, body: bytes) -> tuple[int, bytes]: ...

        def close(self) -> None: ...

    class Transport(Protocol):
        description: str
        # True: a report is made when asked, so reading one costs nothing; False: reports()
        # opens the stream's own socket, worth keeping open rather than reading one at a time
        reports_on_demand: bool

        def send(self, data: bytes) -> None: ...

        def recv(self, timeout: float) -> bytes:
            """Some bytes, b"" when the peer closed; raises TimeoutError after `timeout` seconds."""
            ...

        def reports(self, stream: str, count: int | None = None,
                    interval: float | None = None) -> Iterator[bytes]:
            """`count` frames of the "develop", "normal" or "rich" report stream (None: until closed)."""
            ...

        def close(self) -> None: ...


def _address(host: str, port: int) -> tuple[str, int]:
    # an ASCII host goes to getaddrinfo as bytes: as str it is IDNA-encoded, and
    # importing that codec (with stringprep and re) costs a one-off command ~4 ms
    # (getaddrinfo takes bytes; the stubs say str only)
    return (host.encode("ascii") if host.isascii() else host, port)  # type: ignore[return-value]


# Poll for the reply this long before sleeping in recv: a simulator on this machine answers in
# tens of microseconds, and being woken from sleep by a reply from another core costs more than
# that (~100 us on a VM, where the idle vCPU is halted). After a poll that found nothing (a real
# arm over Ethernet answers in ~1 ms) polling is off for the next SPIN_BACKOFF replies, so a slow
# peer costs at most SPIN_WINDOW of CPU every SPIN_BACKOFF requests.
SPIN_WINDOW = 0.0002
SPIN_BACKOFF = 64
# Where MSG_DONTWAIT and poll() exist (POSIX) the socket stays in blocking mode and every call
# says whether it may wait: a send and a receive are one syscall each when the data is there,
# where Python's timeout mode adds a poll() before each (and an ioctl per settimeout). Waits
# go through poll(), which Python restarts with the remaining time after a signal, so
# --timeout holds. Elsewhere (Windows) the socket uses Python's timeout mode.
_NONBLOCKING_CALLS = hasattr(socket, "MSG_DONTWAIT") and hasattr(select, "poll")
_CHUNK = 65536


class TcpTransport:
    reports_on_demand = False

    def __init__(self, host: str, port: int, timeout: float):
        self.description = f"tcp://{host}:{port}"
        self.host, self.port = host, port
        self.timeout = timeout  # bounds a send the peer does not read, and a silent report stream
        try:
            self.sock = socket.create_connection(_address(host, port), timeout=timeout)
        except TimeoutError:
            raise ConnectionFailed(f"no answer from {host}:{port} within {timeout:g} s") from None
        except OSError as exc:
            raise ConnectionFailed(f"cannot connect to {host}:{port}: {exc.strerror or exc}") from None
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self._spin_skip = -1  # -1: never poll before sleeping
        if _NONBLOCKING_CALLS:
            self.sock.settimeout(None)
            self._readable = select.poll()
            self._readable.register(self.sock, select.POLLIN)
            self._spin_skip = 0

    def _lost(self, exc: OSError) -> ConnectionFailed:
        return ConnectionFailed(f"connection to {self.description} lost: {exc.strerror or exc}")

    def send(self, data: bytes) -> None:
        if not _NONBLOCKING_CALLS:
            try:
                self.sock.settimeout(self.timeout)
                self.sock.sendall(data)
            except TimeoutError:
                raise ConnectionFailed(f"connection to {self.description} lost: send timed out") from None
            except OSError as exc:
                raise self._lost(exc) from None
            return
        view, deadline = memoryview(data), None
        while view:
            try:
                view = view[self.sock.send(view, socket.MSG_DONTWAIT):]
                continue
            except BlockingIOError:  # the send buffer is full: the peer is not reading
                pass
            except OSError as exc:
                raise self._lost(exc) from None
            now = time.monotonic()
            deadline = deadline or now + self.timeout
            writable = select.poll()
            writable.register(self.sock, select.POLLOUT)
            if now >= deadline or not writable.poll((deadline - now) * 1000):
                raise ConnectionFailed(f"connection to {self.description} lost: send timed out")

    def recv(self, timeout: float) -> bytes:
        """Some bytes, b"" when the peer closed; raises TimeoutError after `timeout` seconds."""
        if not _NONBLOCKING_CALLS:
            self.sock.settimeout(max(timeout, 1e-3))
            try:
                return self.sock.recv(_CHUNK)
            except TimeoutError:
                raise TimeoutError from None
            except OSError as exc:
                raise self._lost(exc) from None
        if self._spin_skip == 0:
            data = self._poll(SPIN_WINDOW)
            if data is not None:
                return data
            self._spin_skip = SPIN_BACKOFF
        elif self._spin_skip > 0:
            self._spin_skip -= 1
        deadline = time.monotonic() + timeout
        while True:
            try:
                return self.sock.recv(_CHUNK, socket.MSG_DONTWAIT)
            except BlockingIOError:
                pass
            except OSError as exc:
                raise self._lost(exc) from None
            left = deadline - time.monotonic()
            if left <= 0 or not self._readable.poll(left * 1000):
                raise TimeoutError

    def _poll(self, window: float) -> bytes | None:
        """Bytes that arrive within `window` seconds (None if none did), without sleeping."""
        end = time.perf_counter() + window
        while True:
            try:
                return self.sock.recv(_CHUNK, socket.MSG_DONTWAIT)
            except BlockingIOError:
                if time.perf_counter() >= end:
                    return None
                os.sched_yield()  # let a simulator sharing this core answer
            except OSError as exc:
                raise self._lost(exc) from None

    def reports(self, stream: str, count: int | None = None,
                interval: float | None = None) -> Iterator[bytes]:
        """Frames as the controller pushes them, from the stream's port (shifted like the control
        port, docs/PROTOCOL.md §1); the controller sets the rate, so `interval` is not used."""
        from ..protocol.errors import CodecError
        from ..protocol.ports import shifted
        from ..protocol.reports import ReportSplitter

        host, port = self.host, shifted(self.port)[stream]
        try:
            sock = socket.create_connection(_address(host, port), timeout=self.timeout)
        except OSError as exc:
            raise ConnectionFailed(f"cannot open the {stream} report stream on {host}:{port}: {exc}") from None
        splitter = ReportSplitter()
        n = 0
        try:
            while count is None or n < count:
                try:
                    data = sock.recv(_CHUNK)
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

    def studio(self, path: str, body: bytes) -> tuple[int, bytes]:
        """POST `body` to the controller's Studio HTTP service (docs/PROTOCOL.md §17), on the
        control host, at 18333 shifted like the report ports: (HTTP status, reply bytes)."""
        import urllib.error
        import urllib.request

        from ..protocol.ports import shifted

        port = shifted(self.port)["studio"]
        if not 0 < port < 65536:
            raise ConnectionFailed(f"no Studio service port goes with control port {self.port}",
                                   hint="Studio answers on 18333 of a controller on 502 (docs/PROTOCOL.md §17)")
        req = urllib.request.Request(f"http://{self.host}:{port}{path}", data=body,
                                     headers={"Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(req, timeout=self.timeout) as rsp:
                return rsp.status, rsp.read()
        except urllib.error.HTTPError as exc:
            return exc.code, exc.read()
        except (urllib.error.URLError, OSError) as exc:
            reason = getattr(exc, "reason", exc)
            raise ConnectionFailed(
                f"the controller's Studio service does not answer on {self.host}:{port} ({reason})",
                hint="trajectory list and delete go through UFACTORY Studio on the controller (1.2.0 or "
                     "later), not the arm's protocol; is Studio running there?") from None

    def close(self) -> None:
        try:
            self.sock.close()
        except OSError:
            pass


class EmbeddedTransport:
    """The embedded simulator: each request frame is answered in memory with the same bytes.

    Requests and reports may come from two threads (the shell's status bar reads reports while
    the prompt is shown), so every use of the simulator holds this transport's lock.
    """

    reports_on_demand = True

    def __init__(self, simulator: InProcessSimulator):
        self.simulator = simulator
        self.description = f"sim://{simulator.name}"
        self._pending = bytearray()
        self._lock = RLock()

    def _take_pushed(self) -> None:
        pushed = self.simulator.pushed
        for frame in pushed:
            self._pending += frame
        pushed.clear()

    def send(self, data: bytes) -> None:
        from ..protocol.frame import FrameSplitter

        with self._lock:
            for frame in FrameSplitter().feed(data):
                reply = self.simulator.request(frame)
                if reply is not None:
                    self._pending += reply
            self._take_pushed()

    def recv(self, timeout: float) -> bytes:
        with self._lock:
            if not self._pending:
                self._take_pushed()
            if self._pending:
                data, self._pending = bytes(self._pending), bytearray()
                return data
        time.sleep(timeout)  # a silent (fault-injected) controller
        raise TimeoutError

    def reports(self, stream: str, count: int | None = None,
                interval: float | None = None) -> Iterator[bytes]:
        """Frames generated as asked: the first at once, then one every `interval` s (default:
        the stream's own rate, develop 100 Hz, normal and rich 5 Hz)."""
        period = interval or (0.01 if stream == "develop" else 0.2)
        n = 0
        while count is None or n < count:
            if n:
                time.sleep(period)
            with self._lock:
                frame = self.simulator.report(stream)
            yield frame
            n += 1

    def studio(self, path: str, body: bytes) -> tuple[int, bytes]:
        """The simulator's Studio HTTP API (a served one has it on a port), answered in place."""
        with self._lock:
            return self.simulator.studio(path, body)

    def admin(self, request: dict) -> dict:
        """The simulator's admin channel (a served one has it on a port), answered in place."""
        with self._lock:
            return self.simulator.admin(request)

    def close(self) -> None:
        with self._lock:
            self.simulator.close()


class DryRunTransport:
    """--dry-run: frames are shown, not sent; each is answered by an all-zero reply."""

    description = "dry run (nothing sent)"
    reports_on_demand = False

    def __init__(self, show: Callable[[bytes], None]):
        self.show = show
        self._pending = bytearray()
        self.sent: list[bytes] = []

    def send(self, data: bytes) -> None:
        from ..protocol.frame import FrameSplitter, encode_response_payload
        from ..protocol.registers import BY_NUMBER

        for frame in FrameSplitter().feed(data):
            self.sent.append(frame)
            self.show(frame)
            spec = BY_NUMBER.get(frame[6])
            size = spec.response.sizes[0] if spec is not None else 0
            tid, protocol = int.from_bytes(frame[:2], "big"), int.from_bytes(frame[2:4], "big")
            self._pending += encode_response_payload(frame[6], bytes(size), tid=tid, protocol=protocol,
                                                     state=0)

    def recv(self, timeout: float) -> bytes:
        if not self._pending:
            raise TimeoutError
        data, self._pending = bytes(self._pending), bytearray()
        return data

    def reports(self, stream: str, count: int | None = None,
                interval: float | None = None) -> Iterator[bytes]:
        """None: no controller is there to push reports, so a dry run yields no frames."""
        return iter(())

    def close(self) -> None:
        pass
