"""The simulator's G-code port: a line of UFACTORY G-code in, five bytes out (docs/PROTOCOL.md §16).

Each line is read by the shared interpreter (protocol/gcode.py) and performed
as the protocol requests it stands for, through the same handlers as on the
control port, so the simulator moves, queues and refuses exactly as it does
for those. The reply: a code (0 carried out, whatever the state; 1 the arm has an error,
2 a warning, 9 a move refused as the arm is not ready, 10 refused, 12 a line the controller
cannot read), then
`mode << 4 | state`, the error code, and the queued command count (u16, big-endian).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from ..protocol import gcode as G
from ..protocol.frame import decode_response, encode_request
from ..protocol.units import DEFAULT_TCP_ACC
from .wire import Session, handle_frame

if TYPE_CHECKING:
    from .model import Controller

CODE_OK, CODE_ERROR, CODE_WARNING, CODE_NOT_READY, CODE_INVALID, CODE_BAD_LINE = 0, 1, 2, 9, 10, 12
MAX_LINE = 4096  # bytes: a longer line is not G-code


class GcodeSession:
    """One connection to the G-code port: its modal state and its programmed position."""

    def __init__(self, controller: Controller):
        self.ctl = controller
        self.session = Session()
        self.interp: G.Interpreter | None = None
        self.tid = 0
        self.problems: list[G.Problem] = []  # the last refused line's, for the curious (tests)

    def _position(self) -> list[float]:
        pose = self.ctl.tcp_pose()
        return [*pose[:3], *(math.degrees(v) for v in pose[3:6])]

    def handle_line(self, raw: bytes) -> bytes:
        """One line (without its newline) -> the five-byte reply."""
        text = raw.decode("utf-8", "replace")
        idle = not (self.ctl.current or self.ctl.queue)
        if self.interp is None:
            self.interp = G.Interpreter(self._position())
        elif idle:  # nothing queued: the programmed position is where the arm is
            self.interp.place(self._position())
        actions, problems = self.interp.run(G.clean(text), 1)
        self.problems = problems
        code = CODE_BAD_LINE if problems else CODE_OK
        for action in actions:
            for register, params in G.requests(action, DEFAULT_TCP_ACC):
                code = self._request(register, params)
                if code != CODE_OK:
                    break
            if code != CODE_OK:
                break
        return self.reply(code)

    def _request(self, register: str, params: dict) -> int:
        self.tid = self.tid % 65535 + 1
        reply = handle_frame(self.ctl, encode_request(register, params, tid=self.tid), self.session)
        if reply is None:
            return CODE_INVALID
        rsp = decode_response(reply)
        if rsp.has_error:
            return CODE_ERROR
        if rsp.invalid:
            return CODE_INVALID
        if rsp.not_ready and self.session.refused:
            # only a command the arm refused (a move while not ready): an enable, a mode or a
            # state change is carried out whatever the state, and the state is in byte 1
            return CODE_NOT_READY
        if rsp.has_warning:
            return CODE_WARNING
        return CODE_OK

    def reply(self, code: int) -> bytes:
        s = self.ctl.s
        count = min(self.ctl.cmdnum, 0xFFFF)
        return bytes((code & 0xFF, ((s.mode & 0x0F) << 4) | (s.state & 0x0F), s.error_code & 0xFF,
                      count >> 8, count & 0xFF))


def feed(session: GcodeSession, buffer: bytes, data: bytes) -> tuple[bytes, list[bytes]]:
    """Split `buffer + data` into complete lines; (what is left, the replies to send)."""
    buffer += data
    replies = []
    while b"\n" in buffer:
        line, buffer = buffer.split(b"\n", 1)
        line = line.rstrip(b"\r")
        if line.strip():
            replies.append(session.handle_line(line))
    if len(buffer) > MAX_LINE:
        buffer = b""
        replies.append(session.reply(CODE_BAD_LINE))
    return buffer, replies
