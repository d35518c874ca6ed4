"""`lite6 sim serve`: the controller model on real TCP, control port plus three report ports,
the G-code port and the Studio HTTP port.

One asyncio loop owns the controller: requests are answered as they arrive,
and a ticker on absolute deadlines pushes the develop report every 10 ms and
the normal and rich reports every 200 ms (and at once after any visible
change). Report ports are 30001-30003 shifted by (control port - 502).
"""

from __future__ import annotations

import asyncio
import threading
import time
from collections.abc import Callable, Mapping
from pathlib import Path

from ..protocol.errors import CodecError
from ..protocol.frame import FrameSplitter
from ..protocol.ports import REPORT_PORTS, shifted
from . import guard, reports
from .embedded import EmbeddedSim
from .model import Controller
from .store import serials_for
from .wire import Session, handle_frame

DEVELOP_PERIOD = 0.010
SLOW_EVERY = 20  # normal and rich: every 20th develop period = 5 Hz
RECV_BUFFER = 1 << 16  # bytes read per recv_into on a control connection
MAX_CLIENT_BUFFER = 1 << 20  # a report client that stops reading is dropped past this


class _Admin(asyncio.Protocol):
    """One JSON object per line in, one per line out (see sim/admin.py)."""

    def __init__(self, server: SimServer):
        self.server = server
        self.buf = b""

    def connection_made(self, transport):
        self.transport = transport
        self.server.admin_clients.add(self)

    def data_received(self, data: bytes) -> None:
        from .admin import authenticate, handle_line

        self.buf += data
        while b"\n" in self.buf and not self.transport.is_closing():
            line, self.buf = self.buf.split(b"\n", 1)
            try:
                refusal = authenticate(line, self.server.admin_token)
                if refusal is not None:
                    self.server.refused_admin(self.transport.get_extra_info("peername"))
                    guard.write(self.transport, refusal + b"\n")
                    continue
                reply = self.server.admin_line(line)
                reply = reply if reply is not None else handle_line(self.server.controller, line)
            except Exception as exc:  # noqa: BLE001 - no request may end the server's answering
                guard.request_failed("admin port", exc)
                reply = b'{"ok": false, "error": "the simulator could not handle this request"}'
            guard.write(self.transport, reply + b"\n")
        if len(self.buf) > 65536:
            self.transport.close()

    def connection_lost(self, exc):
        self.server.admin_clients.discard(self)


class _Control(asyncio.BufferedProtocol):
    """Reads into one preallocated buffer (recv_into). With a plain Protocol the transport
    allocates a fresh 256 KiB bytes object per recv (then shrinks it); depending on the heap,
    glibc serves that with mmap/munmap or heap trimming: page faults and TLB flushes per request."""

    def __init__(self, server: SimServer):
        self.server = server
        self.splitter = FrameSplitter(minimum_length=1)
        self.transport: asyncio.Transport | None = None
        self.session: Session | None = None
        self._rbuf = memoryview(bytearray(RECV_BUFFER))

    def get_buffer(self, sizehint: int) -> memoryview:
        return self._rbuf

    def buffer_updated(self, nbytes: int) -> None:
        self.data_received(bytes(self._rbuf[:nbytes]))

    def connection_made(self, transport):
        self.transport = transport
        self.session = Session(send=self._push)
        self.server.control_clients.add(self)

    def _push(self, frame: bytes) -> None:
        guard.write(self.transport, frame)

    def data_received(self, data: bytes) -> None:
        try:
            frames = self.splitter.feed(data)
        except CodecError:
            self.close()  # an impossible length field: the stream cannot be resynchronised
            return
        server = self.server
        for frame in frames:
            if self.transport is None or self.transport.is_closing():
                return  # the peer left: the rest would be answered to no one
            try:
                reply = server.handle_frame(frame, self.session)
            except Exception as exc:  # noqa: BLE001 - the protocol has no reply for it: drop the link
                guard.request_failed("control port", exc)
                self.close()
                return
            if reply is None:
                continue
            delay = server.controller.faults.reply_delay
            if delay > 0:
                asyncio.get_running_loop().call_later(delay, self._push, reply)
            else:
                self._push(reply)

    def close(self) -> None:
        if self.transport is not None:
            self.transport.close()

    def connection_lost(self, exc):
        if self.session is not None:
            self.session.closed = True
        self.server.control_clients.discard(self)


class _Gcode(asyncio.Protocol):
    """The G-code port (504 shifted): one line in, five bytes out (sim/gcode.py)."""

    def __init__(self, server: SimServer):
        from .gcode import GcodeSession

        self.server, self.buf = server, b""
        self.session = GcodeSession(server.controller)

    def connection_made(self, transport):
        self.transport = transport

    def data_received(self, data: bytes) -> None:
        from .gcode import feed

        try:
            self.buf, replies = feed(self.session, self.buf, data)
        except Exception as exc:  # noqa: BLE001 - no request may end the server's answering
            guard.request_failed("G-code port", exc)
            self.transport.close()
            return
        for reply in replies:
            guard.write(self.transport, reply)


class _Studio(asyncio.Protocol):
    """The Studio HTTP port (18333 shifted): one POST per connection, a JSON reply (sim/studio.py)."""

    MAX_REQUEST = 1 << 16

    def __init__(self, server: SimServer):
        self.server, self.buf = server, b""

    def connection_made(self, transport):
        self.transport = transport

    def data_received(self, data: bytes) -> None:
        from .studio import answer

        self.buf += data
        head, sep, body = self.buf.partition(b"\r\n\r\n")
        if not sep:
            if len(self.buf) > self.MAX_REQUEST:
                self.transport.close()
            return
        lines = head.decode("latin-1").split("\r\n")
        method, _, rest = lines[0].partition(" ")
        path = rest.partition(" ")[0].partition("?")[0]
        length = 0
        for line in lines[1:]:
            key, _, value = line.partition(":")
            if key.strip().lower() == "content-length" and value.strip().isdigit():
                length = int(value.strip())
        if length > self.MAX_REQUEST:
            self.transport.close()
            return
        if len(body) < length:
            return  # the rest of the body is on its way
        try:
            status, reply = answer(self.server.controller, path, body[:length]) if method == "POST" else \
                (405, b'{"code": 1, "data": "POST only"}')
        except Exception as exc:  # noqa: BLE001 - no request may end the server's answering
            guard.request_failed("Studio HTTP port", exc)
            status, reply = 500, b'{"code": 1, "data": "the simulator could not handle this request"}'
        reason = {200: "OK", 400: "Bad Request", 404: "Not Found", 405: "Method Not Allowed"}.get(status, "Error")
        guard.write(self.transport, f"HTTP/1.1 {status} {reason}\r\nContent-Type: application/json\r\n"
                    f"Content-Length: {len(reply)}\r\nConnection: close\r\n\r\n".encode() + reply)
        self.transport.close()


class _Report(asyncio.Protocol):
    def __init__(self, server: SimServer, stream: str):
        self.server, self.stream = server, stream
        self.transport: asyncio.Transport | None = None

    def connection_made(self, transport):
        self.transport = transport
        self.server.report_clients[self.stream].add(transport)
        # the controller starts pushing right after accept
        guard.write(transport, reports.encode(self.server.controller, self.stream))

    def data_received(self, data: bytes) -> None:
        pass  # clients send nothing on report sockets; anything sent is ignored

    def connection_lost(self, exc):
        self.server.report_clients[self.stream].discard(self.transport)


class SimServer:
    def __init__(self, controller: Controller, host: str = "127.0.0.1", port: int = 502,
                 on_stop: Callable[[Controller], None] | None = None):
        self.controller = controller
        self.host, self.port = host, port
        ports = shifted(port)
        self.ports = {stream: ports[stream] for stream in REPORT_PORTS}
        self.admin_port = ports["admin"]
        self.gcode_port = ports["gcode"]
        self.studio_port = ports["studio"]
        self.on_stop = on_stop
        self.control_clients: set[_Control] = set()
        self.admin_clients: set[_Admin] = set()
        self.started = time.time()
        self.stop_requested: Callable[[], None] = self.request_stop  # {"stop": true}; sim/daemon.py locks first
        self.last_client = time.monotonic()  # when the last client left (the idle exit counts from it)
        self.report_clients: dict[str, set[asyncio.Transport]] = {s: set() for s in self.ports}
        self._servers: list[asyncio.base_events.Server] = []
        self._push_now = False
        self._stopping: asyncio.Event | None = None
        self.loop: asyncio.AbstractEventLoop | None = None
        self.admin_token: str | None = None  # made at start (sim/admin_token.py)
        self.token_file: str | None = None
        self._refusal_logged = False
        controller.listeners.append(self._on_change)

    def refused_admin(self, peer: object) -> None:
        """A request without the token: said once on stderr (the log), never per request."""
        if not self._refusal_logged:
            import sys

            self._refusal_logged = True
            sys.stderr.write(f"lite6: warning: refused an admin request without this simulator's token "
                             f"(from {peer}); later refusals are not logged\n")
            sys.stderr.flush()

    def _on_change(self) -> None:
        self._push_now = True

    @property
    def speed(self) -> float:
        """The simulated time factor."""
        return self.controller.clock.speed

    def clients(self) -> int:
        """Connections open now: control, report streams and admin."""
        n = len(self.control_clients) + len(self.admin_clients) + sum(map(len, self.report_clients.values()))
        if n:
            self.last_client = time.monotonic()
        return n

    def admin_line(self, line: bytes) -> bytes | None:
        """The server's own admin requests ({"server": true}, {"stop": true}, {"reset": true});
        None for the controller's (sim/admin.py)."""
        import json

        try:
            req = guard.loads(line)
        except ValueError:
            return None
        if not isinstance(req, dict):
            return None
        if req.get("server"):
            reply = {"ok": True, **self.info()}
        elif req.get("stop"):
            self.stop_requested()
            reply = {"ok": True, "message": "stopping"}
        elif req.get("reset"):
            self.controller.power_on_reset()
            reply = {"ok": True, "message": "reset to a freshly powered-on arm"}
        elif req.get("trajectories"):
            reply = {"ok": True, "trajectories": self.trajectory_names()}
        else:
            return None
        return json.dumps(reply).encode()

    def info(self) -> dict:
        import os

        ctl = self.controller
        ctl.advance()
        return {"pid": os.getpid(), "host": self.host, "port": self.port, "uptime": time.time() - self.started,
                "clients": max(0, self.clients() - 1), "speed": self.speed,  # not counting the asker
                "state": ctl.s.state, "mode": ctl.s.mode, "error_code": ctl.s.error_code}

    def trajectory_names(self) -> list[str]:
        """Trajectories this arm saved: in its state, and as files in its directory."""
        from .studio import trajectory_names

        return trajectory_names(self.controller)

    def handle_frame(self, frame: bytes, session: Session) -> bytes | None:
        """One request from a control connection, answered by the model (sim/wire.py)."""
        return handle_frame(self.controller, frame, session)

    def set_scene(self, scene: object) -> None:
        """Keep-out volumes (kinematics.keepout.Scene): a move reaching one stops with error 31
        (docs/KINEMATICS.md §8); `sim serve --scene` gives them before serving."""
        self.controller.scene = scene if scene is not None and getattr(scene, "objects", ()) else None
        self.controller.scene_checked_at = None

    def describe(self) -> str:
        p = self.ports
        return (f"lite6 simulator listening on {self.host}:{self.port} "
                f"(reports: normal {p['normal']}, rich {p['rich']}, develop {p['develop']}; "
                f"G-code {self.gcode_port}; Studio HTTP {self.studio_port}; "
                f"admin 127.0.0.1:{self.admin_port}"
                + (f", its token in {self.token_file}" if self.token_file else "") + ")")

    async def start(self) -> None:
        self.loop = asyncio.get_running_loop()
        self._stopping = asyncio.Event()
        loop = self.loop
        loop.set_exception_handler(guard.loop_exception)  # one bounded line, never a traceback per request
        guard.throttle_asyncio_log()
        try:
            self._servers.append(await loop.create_server(lambda: _Control(self), self.host, self.port,
                                                          reuse_address=True))
            for stream, port in self.ports.items():
                self._servers.append(await loop.create_server(
                    lambda s=stream: _Report(self, s), self.host, port, reuse_address=True))
            self._servers.append(await loop.create_server(lambda: _Gcode(self), self.host, self.gcode_port,
                                                          reuse_address=True))
            self._servers.append(await loop.create_server(lambda: _Studio(self), self.host, self.studio_port,
                                                          reuse_address=True))
            # fault injection and test inputs: loopback only, whatever the control port binds to
            self._servers.append(await loop.create_server(lambda: _Admin(self), "127.0.0.1",
                                                          self.admin_port, reuse_address=True))
        except OSError:  # one port of the set is taken: release the others (the caller may try more)
            for srv in self._servers:
                srv.close()
            self._servers.clear()
            raise
        from . import admin_token

        self.admin_token, self.token_file = admin_token.publish(self.port)
        self._ticker_task = loop.create_task(self._ticker())

    async def _ticker(self) -> None:
        loop = asyncio.get_running_loop()
        start = loop.time()
        k = 0
        while True:
            k += 1
            deadline = start + k * DEVELOP_PERIOD
            delay = deadline - loop.time()
            if delay > 0:
                await asyncio.sleep(delay)
            elif delay < -0.5:  # far behind (machine suspended): re-anchor rather than burst
                start, k = loop.time(), 0
            self._tick(k % SLOW_EVERY == 0)

    def _tick(self, slow: bool) -> None:
        ctl = self.controller
        ctl.advance()
        ctl.notify()  # a motion that ended (or inputs set) between requests pushes reports now
        if ctl.faults.drop_requested:
            ctl.faults.drop_requested = False
            for client in list(self.control_clients):
                client.close()
        self._broadcast("develop")
        if slow or self._push_now:
            self._push_now = False
            self._broadcast("normal")
            self._broadcast("rich")

    def _broadcast(self, stream: str) -> None:
        clients = self.report_clients[stream]
        if not clients:
            return
        frame = reports.encode(self.controller, stream)
        for transport in list(clients):
            if transport.is_closing() or transport.get_write_buffer_size() > MAX_CLIENT_BUFFER:
                transport.abort()
                clients.discard(transport)
            else:
                transport.write(frame)

    async def serve_until_stopped(self) -> None:
        """Serve (starting first unless start() was awaited) until request_stop(), then close."""
        if self._stopping is None:
            await self.start()
        assert self._stopping is not None
        await self._stopping.wait()
        await self.close()

    def request_stop(self) -> None:
        if self.loop is not None and self._stopping is not None:
            self.loop.call_soon_threadsafe(self._stopping.set)

    async def close(self) -> None:
        self._ticker_task.cancel()
        for srv in self._servers:
            srv.close()
        for client in list(self.control_clients):
            client.close()
        for clients in self.report_clients.values():
            for t in list(clients):
                t.close()
        for srv in self._servers:
            await srv.wait_closed()
        if self.admin_token is not None:
            from . import admin_token

            admin_token.withdraw(self.port, self.admin_token)
        if self.on_stop is not None:
            self.on_stop(self.controller)


def served_simulator(host: str = "127.0.0.1", port: int = 502, *, name: str | None = None,
                     state_file: Path | None = None, speed: float | None = None,
                     environ: Mapping[str, str] | None = None,
                     warn: Callable[[str], None] | None = None) -> SimServer:
    """A simulator to serve on TCP: the embedded arm NAME, or the arm saved in `state_file`
    (saved back there when the server stops, trajectories beside it), or with neither a
    freshly powered-on arm that is saved nowhere. `speed` defaults to LITE6_SIM_SPEED or 1;
    a bad LITE6_SIM_SPEED raises ValueError."""
    if state_file is not None:
        sim = EmbeddedSim(state_file.stem, speed=speed, environ=environ, warn=warn, path=state_file)
    elif name is not None:
        sim = EmbeddedSim(name, speed=speed, environ=environ, warn=warn)
    else:
        sim = EmbeddedSim(speed=speed, environ=environ, persist=False)
        sim.controller.serials = serials_for(f":{port}")  # an unnamed arm is told apart by its port
    return SimServer(sim.controller, host, port, on_stop=lambda _ctl: sim.save())


class ServerThread:
    """A SimServer on its own thread and loop (tests, and `lite6 sim serve`'s worker)."""

    def __init__(self, server: SimServer):
        self.server = server
        self._ready = threading.Event()
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, name="lite6-sim", daemon=True)

    def _run(self) -> None:
        async def main():
            try:
                await self.server.start()
            except BaseException as exc:  # port in use, permission denied...
                self._error = exc
                self._ready.set()
                return
            self._ready.set()
            await self.server.serve_until_stopped()

        asyncio.run(main())

    def start(self, timeout: float = 10.0) -> ServerThread:
        self._thread.start()
        if not self._ready.wait(timeout):
            raise TimeoutError("simulator did not start")
        if self._error is not None:
            raise self._error
        return self

    def call(self, fn: Callable[[Controller], object]) -> object:
        """Run `fn(controller)` on the server's loop (tests inject faults and inputs this way)."""
        loop = self.server.loop
        assert loop is not None
        fut = asyncio.run_coroutine_threadsafe(_call(fn, self.server.controller), loop)
        return fut.result(10)

    def stop(self) -> None:
        self.server.request_stop()
        self._thread.join(10)


async def _call(fn, ctl):
    return fn(ctl)
