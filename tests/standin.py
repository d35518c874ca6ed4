"""A recording stand-in controller: answers every request plausibly and keeps the frames.

Scriptable: `script(request, reply)` returns the bytes to send instead of `reply` (b"" for
none), so that a test can pad, garble, flood or corrupt what a controller sends.
"""

from __future__ import annotations

import socket
import struct
import threading
from collections.abc import Callable

from lite6cli.protocol import encode_response
from lite6cli.protocol.frame import FrameSplitter, encode_response_payload
from lite6cli.protocol.registers import BY_NUMBER

VERSION = "6,9,LI1006,DL1000,v2.5.5"
CANNED = {1: {"version": VERSION}, 13: {"state": 2}, 14: {"cmdnum": 0}}


class StandIn:
    """Listens on a free loopback port; `frames` holds every request received, in order."""

    def __init__(self, silent: bool = False, script: Callable[[bytes, bytes], bytes] | None = None):
        self.frames: list[bytes] = []
        self.silent = silent
        self.script = script
        self.sock = socket.socket()
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.listen()
        self.port = self.sock.getsockname()[1]
        self._stop = False
        self.thread = threading.Thread(target=self._serve, daemon=True)
        self.thread.start()

    @property
    def target(self) -> str:
        return f"tcp://127.0.0.1:{self.port}"

    def registers(self) -> list[int]:
        return [f[6] for f in self.frames]

    def frames_of(self, register: int) -> list[bytes]:
        return [f for f in self.frames if f[6] == register]

    def _serve(self) -> None:
        try:
            self.sock.settimeout(0.2)
        except OSError:  # closed before the thread started
            return
        while not self._stop:
            try:
                conn, _ = self.sock.accept()
            except OSError:
                continue
            threading.Thread(target=self._client, args=(conn,), daemon=True).start()

    def _client(self, conn: socket.socket) -> None:
        splitter = FrameSplitter()
        with conn:
            while not self._stop:
                try:
                    data = conn.recv(65536)
                except OSError:
                    return
                if not data:
                    return
                for frame in splitter.feed(data):
                    self.frames.append(frame)
                    if self.silent:
                        continue
                    reply = self._reply(frame)
                    if self.script is not None:
                        reply = self.script(frame, reply)
                    try:
                        conn.sendall(reply)
                    except OSError:  # the client went away mid-flood
                        return

    def _reply(self, frame: bytes) -> bytes:
        tid, protocol, reg = int.from_bytes(frame[:2], "big"), int.from_bytes(frame[2:4], "big"), frame[6]
        spec = BY_NUMBER.get(reg)
        if reg in CANNED:
            return encode_response(reg, CANNED[reg], tid=tid, protocol=protocol)
        size = spec.response.sizes[0] if spec else 0
        return encode_response_payload(reg, bytes(size), tid=tid, protocol=protocol, state=0)

    def close(self) -> None:
        self._stop = True
        self.sock.close()


def with_trailing(reply: bytes, extra: bytes) -> bytes:
    """`reply` with `extra` bytes after its parameters (its length field counts them)."""
    return reply[:4] + struct.pack(">H", len(reply) - 6 + len(extra)) + reply[6:] + extra


def with_floats(reply: bytes, *values: float) -> bytes:
    """`reply` with its first parameters overwritten by little-endian fp32 values (NaN, inf...)."""
    packed = struct.pack(f"<{len(values)}f", *values)
    return reply[:8] + packed + reply[8 + len(packed):]


def feedback(tid: int = 0) -> bytes:
    """One motion feedback frame (docs/PROTOCOL.md §5.4)."""
    return struct.pack(">HHHBBBBHBQ", tid, 3, 15, 0xFF, 0, 2, 21, 1, 0, 0)
