"""Request/response over a transport: transaction ids, timeouts, protocol id, feedback, keep-alive.

Like the vendor SDK, the first request (GET_VERSION) goes out with protocol
id 2 and, on firmware that supports it (>= 1.8.6), every later one with 3.
Unlike the SDK, a controller that does not answer fails fast: one timeout,
then a clear error (exit 3), never a four-minute retry loop.
"""

from __future__ import annotations

import struct
import time
from _thread import RLock  # what threading.RLock is; threading itself loads only for keep-alive
from collections import deque
from collections.abc import Callable

from ..errors import ConnectionFailed
from ..protocol.errors import CodecError
from ..protocol.frame import (
    FEEDBACK_MARKER,
    HEADER,
    PROTOCOL_KEEPALIVE,
    PROTOCOL_PRIVATE,
    Feedback,
    FrameSplitter,
    Response,
    decode_feedback,
    decode_response,
    encode_request,
    is_feedback,
)
from ..protocol.registers import Register, lookup

TYPE_CHECKING = False  # annotations only: importing typing costs a one-off command ~3 ms
if TYPE_CHECKING:
    import threading
    from typing import Any

    from ..protocol.fields import Layout
    from .transport import Transport

_SPECS: dict[int | str, Register] = {}  # lookup() results by key (the table never changes)
_NO_PARAMS: dict[int, tuple[int, bytes]] = {}  # register -> (length field, parameter bytes) of a bare request

KEEPALIVE_IDLE = 30.0  # s without traffic before a GET_STATE, as the SDK does under protocol 3
# Feedback frames kept for a caller: a controller that floods them costs a bounded buffer
# (the newest are kept), like every other buffer of a connection (docs/PROTOCOL.md §5.4).
MAX_FEEDBACK = 256

Tracer = Callable[[str, bytes], None]  # ("send" | "recv", frame)


def parse_version(text: str) -> dict[str, Any]:
    """axis, device type, serial numbers and firmware (major, minor, patch) from register 1."""
    parts = text.split(",")
    out: dict[str, Any] = {"text": text}
    if len(parts) >= 4 and parts[0].isdigit() and parts[1].isdigit():
        out.update(axis=int(parts[0]), device_type=int(parts[1]), arm_sn=parts[2], box_sn=parts[3])
    firmware = _firmware(text)
    if firmware is not None:
        out["firmware"] = firmware
    return out


def _firmware(text: str) -> tuple[int, int, int] | None:
    """(major, minor, patch) of the first `vX.Y.Z` in the text (no `re`: ~5 ms of a one-off command)."""
    at = text.find("v")
    while at != -1:
        major, _, rest = text[at + 1:].partition(".")
        minor, _, rest = rest.partition(".")
        digits = len(rest) - len(rest.lstrip("0123456789"))
        if major.isdecimal() and minor.isdecimal() and major.isascii() and minor.isascii() and digits:
            return int(major), int(minor), int(rest[:digits])
        at = text.find("v", at + 1)
    return None


def _reply_layout(spec: Register, params: dict[str, Any] | None, variant: int | None) -> Layout | None:
    """The response layout this request asks for, when the table pairs them (get_joint_pos with
    `num` is answered in its own layout; without it, bytes after the joints are trailing)."""
    if not spec.response_variants:
        return None
    if variant is None:
        variant = spec.request_layouts.index(spec.layout_for_values("request", params or {}))
    return spec.reply_layout(variant)


def _non_finite(params: dict[str, Any]) -> str | None:
    """The first field holding NaN or an infinity (x - x is 0.0 for every finite float)."""
    for name, value in params.items():
        if type(value) is float:
            if value - value != 0.0:
                return name
        elif type(value) is tuple:
            for x in value:
                if type(x) is float and x - x != 0.0:
                    return name
    return None


def _instead(received: int, stray: int, feedback: int, pending: int) -> str:
    """What came instead of the reply: nothing, frames answering other requests, or bytes
    that never made a whole frame."""
    if not received:
        return " (nothing was received)"
    parts = []
    if stray:
        parts.append(f"{stray} frame{'s' * (stray != 1)} with other transaction ids")
    if feedback:
        parts.append(f"{feedback} feedback frame{'s' * (feedback != 1)}")
    if pending:
        parts.append(f"{pending} bytes that do not complete a frame")
    what = ", ".join(parts) or "no frame answering it"
    return f" (received {received} bytes: {what})"


class Connection:
    def __init__(self, transport: Transport, timeout: float = 3.0, tracer: Tracer | None = None):
        self.transport = transport
        self.timeout = timeout
        self.tracer = tracer
        self.protocol = PROTOCOL_PRIVATE
        self.version: dict[str, Any] | None = None
        self.feedback: deque[Feedback] = deque(maxlen=MAX_FEEDBACK)
        self.on_feedback: Callable[[Feedback], None] | None = None  # each feedback frame as it is read (--feedback)
        self._tid = 0
        self._splitter = FrameSplitter(minimum_length=2)
        self._frames: list[bytes] = []
        self._lock = RLock()
        self._last_traffic = time.monotonic()
        self._keepalive: threading.Thread | None = None
        self._closed = False

    @property
    def description(self) -> str:
        return self.transport.description

    @property
    def lock(self) -> RLock:
        """Held during each exchange; hold it to use the transport from another thread."""
        return self._lock

    @property
    def closed(self) -> bool:
        return self._closed

    @property
    def keepalive_running(self) -> bool:
        return self._keepalive is not None and self._keepalive.is_alive()

    def next_tid(self) -> int:
        self._tid = self._tid % 0xFFFF + 1  # 1..65535, never 0 (the SDK's rule)
        return self._tid

    def handshake(self) -> dict[str, Any]:
        """GET_VERSION with protocol 2; then switch to protocol 3 if the firmware has it."""
        rsp = self.request("get_version")
        self.handshake_state = rsp.state  # the arm's error/warning bits before the command's first request
        self.version = parse_version(rsp.params.get("version", ""))
        fw = self.version.get("firmware")
        if fw is not None and fw >= (1, 8, 6):
            self.protocol = PROTOCOL_KEEPALIVE
        return self.version

    def _receive(self, deadline: float, too_late: str) -> bytes | None:
        """The next bytes before `deadline` (monotonic), or None when a read timed out (look
        again); ConnectionFailed saying `too_late` once the deadline passed, or when the peer
        closed. Both request kinds wait for their reply with this."""
        left = deadline - time.monotonic()
        if left <= 0:
            raise ConnectionFailed(too_late)
        try:
            data = self.transport.recv(left)
        except TimeoutError:
            return None
        if not data:
            self._closed = True
            raise ConnectionFailed(f"{self.description} closed the connection")
        self._last_traffic = time.monotonic()
        return data

    def request(self, register: int | str | Register, params: dict[str, Any] | None = None,
                timeout: float | None = None, variant: int | None = None) -> Response:
        if isinstance(register, Register):
            spec = register
        else:
            found = _SPECS.get(register)
            if found is None:
                found = _SPECS[register] = lookup(register)
            spec = found
        with self._lock:
            tid = self.next_tid()
            if params is None and variant is None:
                # the parameter bytes of a parameterless request never change: encode them once
                fixed = _NO_PARAMS.get(spec.number)
                if fixed is None:
                    payload = spec.encode("request", None)
                    fixed = _NO_PARAMS[spec.number] = (len(payload) + 1, payload)
                try:
                    frame = HEADER.pack(tid, self.protocol, fixed[0], spec.number) + fixed[1]
                except struct.error:
                    frame = encode_request(spec, None, tid=tid, protocol=self.protocol)  # its error
            else:
                frame = encode_request(spec, params, tid=tid, protocol=self.protocol, variant=variant)
            rsp = self._exchange(spec, tid, frame, timeout, _reply_layout(spec, params, variant))
        bad = _non_finite(rsp.params)
        if bad is not None:
            raise ConnectionFailed(
                f"malformed reply to {spec.name} from {self.description}: {bad} is not a finite number",
                hint="the controller sent a value no arm has; check its firmware and the connection")
        return rsp

    def request_payload(self, spec: Register, payload: bytes, timeout: float | None = None) -> Response:
        """A request whose parameter bytes are given as is (`lite6 raw`): the reply is shown as
        it came, non-finite numbers included."""
        from ..protocol.frame import encode_request_payload

        with self._lock:
            tid = self.next_tid()
            frame = encode_request_payload(spec, payload, tid=tid, protocol=self.protocol)
            return self._exchange(spec, tid, frame, timeout)

    def modbus(self, pdu: bytes, timeout: float | None = None) -> bytes:
        """A standard Modbus-TCP request (protocol id 0) on this control connection, as the SDK
        sends one (its transaction ids shared with the private protocol): the reply's PDU."""
        from ..protocol import modbus_tcp as mb

        with self._lock:
            if self._closed:
                raise ConnectionFailed("the connection is closed")
            tid = self.next_tid()
            frame = mb.frame(tid, pdu)
            self._frames.clear()
            if self.tracer:
                self.tracer("send", frame)
            self.transport.send(frame)
            wait = self.timeout if timeout is None else timeout
            deadline = time.monotonic() + wait
            while True:
                while self._frames:
                    reply = self._frames.pop(0)
                    if self.tracer:
                        self.tracer("recv", reply)
                    if (reply[0] << 8) | reply[1] != tid or (reply[2] << 8) | reply[3] != mb.PROTOCOL_STANDARD:
                        continue  # feedback, or a late private-protocol answer
                    try:
                        return mb.split(reply)[3]
                    except ValueError as exc:
                        raise ConnectionFailed(f"malformed Modbus-TCP reply: {exc}") from None
                data = self._receive(deadline, f"no Modbus-TCP reply from {self.description} within {wait:g} s")
                if data is None:
                    continue
                try:
                    self._frames.extend(self._splitter.feed(data))
                except CodecError as exc:
                    raise ConnectionFailed(f"garbled stream from {self.description}: {exc}") from None

    def _got_feedback(self, frame: bytes) -> None:
        try:
            fb = decode_feedback(frame)
        except CodecError:
            return
        self.feedback.append(fb)
        if self.on_feedback is not None:
            self.on_feedback(fb)

    def _exchange(self, spec: Register, tid: int, frame: bytes, timeout: float | None,
                  layout: Layout | None = None) -> Response:
        if self._closed:
            raise ConnectionFailed("the connection is closed")
        frames = self._frames
        if frames:
            for stale in frames:  # like the SDK: nothing stale answers this request
                if is_feedback(stale):
                    self._got_feedback(stale)
            frames.clear()
        tracer = self.tracer
        if tracer:
            tracer("send", frame)
        self.transport.send(frame)
        now = self._last_traffic = time.monotonic()
        wait = self.timeout if timeout is None else timeout
        deadline = now + wait
        received = stray = feedback = 0  # what came instead of the reply, for the timeout message
        while True:
            while frames:
                reply = frames.pop(0)
                if tracer:
                    tracer("recv", reply)
                if len(reply) > 6 and reply[6] == FEEDBACK_MARKER:  # is_feedback, inlined
                    feedback += 1
                    self._got_feedback(reply)
                    continue
                if (reply[0] << 8) | reply[1] != tid:
                    stray += 1
                    continue  # a late answer to an earlier request
                try:
                    rsp = decode_response(reply, layout)
                except CodecError as exc:
                    raise ConnectionFailed(f"malformed reply to {spec.name}: {exc}") from None
                if rsp.register != spec.number:
                    raise ConnectionFailed(f"reply names register {rsp.register}, expected {spec.number}")
                return rsp
            data = self._receive(deadline, f"no reply to {spec.name} from {self.description} within {wait:g} s"
                                 + _instead(received, stray, feedback, self._splitter.pending))
            if data is None:
                continue
            received += len(data)
            try:
                frames.extend(self._splitter.feed(data))
            except CodecError as exc:
                raise ConnectionFailed(f"garbled stream from {self.description}: {exc}") from None

    # -- keep-alive for long sessions (shell, recipes) -----------------------------------
    def start_keepalive(self, idle: float = KEEPALIVE_IDLE) -> None:
        if self._keepalive is not None:
            return

        def run() -> None:
            while not self._closed:
                time.sleep(min(idle, 1.0))
                if time.monotonic() - self._last_traffic >= idle and not self._closed:
                    try:
                        self.request("get_state")
                    except ConnectionFailed:
                        return

        import threading

        self._keepalive = threading.Thread(target=run, name="lite6-keepalive", daemon=True)
        self._keepalive.start()

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            self.transport.close()
