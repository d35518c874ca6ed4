"""A client of the controller's G-code port (504, shifted like the report ports; docs/PROTOCOL.md §16).

Each line, cleaned of comments and blanks and upper-cased, goes with a newline;
the controller answers five bytes: a code (0 done), `mode << 4 | state`, the
error code and the queued command count (u16, big-endian).
"""

from __future__ import annotations

import socket

from ..errors import ConnectionFailed
from ..protocol.ports import shifted
from ..records import Record

# the reply codes a controller uses (the vendor SDK's names for them)
CODES = {0: "done", 1: "the arm has an error", 2: "the arm has a warning", 9: "not ready to move",
         10: "refused", 12: "a line the controller cannot read"}


class Reply(Record):
    __slots__ = ("code", "mode", "state", "error", "cmdnum")

    def __init__(self, code: int, mode: int, state: int, error: int, cmdnum: int):
        self.code, self.mode, self.state, self.error, self.cmdnum = code, mode, state, error, cmdnum

    @classmethod
    def decode(cls, data: bytes) -> Reply:
        return cls(data[0], data[1] >> 4, data[1] & 0x0F, data[2], (data[3] << 8) | data[4])

    def meaning(self) -> str:
        return CODES.get(self.code, f"code {self.code}")


class GcodePort:
    def __init__(self, host: str, control_port: int, timeout: float):
        self.port = shifted(control_port)["gcode"]
        self.where = f"{host}:{self.port}"
        self.timeout = timeout
        try:
            self.sock = socket.create_connection((host, self.port), timeout=timeout)
        except OSError as exc:
            raise ConnectionFailed(f"no G-code port at {self.where}: {exc.strerror or exc}") from None

    def send(self, cleaned: str) -> Reply:
        """One cleaned line; the controller's reply."""
        try:
            self.sock.sendall(cleaned.encode("utf-8", "replace") + b"\n")
            data = b""
            while len(data) < 5:
                chunk = self.sock.recv(5 - len(data))
                if not chunk:
                    raise ConnectionFailed(f"the G-code port {self.where} closed the connection")
                data += chunk
        except TimeoutError:
            raise ConnectionFailed(f"no answer from the G-code port {self.where} within {self.timeout:g} s") from None
        except OSError as exc:
            raise ConnectionFailed(f"G-code port {self.where}: {exc.strerror or exc}") from None
        return Reply.decode(data)

    def close(self) -> None:
        self.sock.close()
