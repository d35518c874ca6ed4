"""Control-socket frames (docs/PROTOCOL.md §2): requests, responses, feedback.

Request:  tid u16 | protocol u16 | length u16 (= 1 + n) | register u8 | n parameter bytes
Response: tid u16 | protocol u16 | length u16 (= 2 + n) | register u8 | state u8 | n bytes
Feedback: an unsolicited response-shaped frame whose register byte is 0xFF (section 5.4).

Both directions encode and decode: the client encodes requests and decodes
responses, the simulator does the opposite, over the same functions.
"""

from __future__ import annotations

import struct
from collections.abc import Callable, Mapping

from ..records import Record
from .errors import CodecError, TruncatedFrame, UnknownRegister
from .fields import Layout
from .registers import BY_NUMBER, Register, lookup

TYPE_CHECKING = False  # typing itself costs a one-off command ~3 ms; annotations only
if TYPE_CHECKING:
    from typing import Any

HEADER = struct.Struct(">HHHB")  # tid, protocol, length, register
_HEADER_STATE = struct.Struct(">HHHBB")
HEADER_SIZE = 6  # bytes before the register byte; `length` counts the rest

PROTOCOL_MODBUS = 0
PROTOCOL_HEARTBEAT = 1
PROTOCOL_PRIVATE = 2
PROTOCOL_KEEPALIVE = 3  # private protocol with keep-alive, used by the SDK on fw >= 1.8.6
PRIVATE_PROTOCOLS = (PROTOCOL_PRIVATE, PROTOCOL_KEEPALIVE)

FEEDBACK_MARKER = 0xFF
HEARTBEAT_FRAME = bytes.fromhex("0000 0001 0002 0000")

# state byte flags (section 2.3)
STATE_INVALID = 0x08
STATE_NOT_READY = 0x10
STATE_WARNING = 0x20
STATE_ERROR = 0x40

MAX_LENGTH = 0xFFFF


def _register(key: int | str | Register) -> Register:
    return key if isinstance(key, Register) else lookup(key)


class Request(Record):
    """A decoded request frame (what a controller receives)."""

    __slots__ = ("tid", "protocol", "register", "payload", "params", "error")
    __hash__ = None  # type: ignore[assignment]  # mutable

    def __init__(self, tid: int, protocol: int, register: int, payload: bytes,
                 params: dict[str, Any] | None = None, error: str | None = None):
        self.tid = tid
        self.protocol = protocol
        self.register = register
        self.payload = payload
        self.params = params  # None: unknown register or undecodable payload
        self.error = error  # why params is None

    @property
    def spec(self) -> Register | None:
        return BY_NUMBER.get(self.register)


class Response(Record):
    """A decoded response frame, with its state-byte flags."""

    __slots__ = ("tid", "protocol", "register", "state", "payload", "params", "used")
    __hash__ = None  # type: ignore[assignment]  # mutable

    def __init__(self, tid: int, protocol: int, register: int, state: int, payload: bytes,
                 params: dict[str, Any] | None = None, used: int | None = None):
        self.tid = tid
        self.protocol = protocol
        self.register = register
        self.state = state
        self.payload = payload
        self.params = {} if params is None else params
        self.used = len(payload) if used is None else used  # payload bytes the params came from

    @property
    def trailing(self) -> bytes:
        """Payload bytes after the register's known fields (docs/PROTOCOL.md §15.16)."""
        return bytes(self.payload[self.used:])

    @property
    def spec(self) -> Register | None:
        return BY_NUMBER.get(self.register)

    @property
    def has_error(self) -> bool:
        return bool(self.state & STATE_ERROR)

    @property
    def has_warning(self) -> bool:
        return bool(self.state & STATE_WARNING)

    @property
    def not_ready(self) -> bool:
        return bool(self.state & STATE_NOT_READY)

    @property
    def invalid(self) -> bool:
        return bool(self.state & STATE_INVALID)

    @property
    def flags(self) -> list[str]:
        return state_flags(self.state)


class Feedback(Record):
    """An unsolicited motion feedback frame (section 5.4)."""

    __slots__ = ("tid", "protocol", "feedback_type", "register", "task_id", "code", "timestamp_us")

    def __init__(self, tid: int, protocol: int, feedback_type: int, register: int, task_id: int,
                 code: int, timestamp_us: int):
        self.tid = tid
        self.protocol = protocol
        self.feedback_type = feedback_type
        self.register = register
        self.task_id = task_id
        self.code = code
        self.timestamp_us = timestamp_us


_FEEDBACK = struct.Struct(">HHHBBBBHBQ")
FEEDBACK_SIZE = _FEEDBACK.size  # 21


def state_flags(state: int) -> list[str]:
    """Names of the flags set in a response state byte."""
    names = []
    if state & STATE_ERROR:
        names.append("error")
    if state & STATE_WARNING:
        names.append("warning")
    if state & STATE_NOT_READY:
        names.append("not-ready")
    if state & STATE_INVALID:
        names.append("invalid")
    return names


# -- encoding -----------------------------------------------------------------

def encode_request_payload(
    register: int | str | Register,
    payload: bytes,
    *,
    tid: int = 1,
    protocol: int = PROTOCOL_PRIVATE,
) -> bytes:
    """A request frame around already-encoded parameter bytes."""
    number = register.number if isinstance(register, Register) else _register_number(register)
    if len(payload) + 1 > MAX_LENGTH:
        raise CodecError(f"{len(payload)} parameter bytes do not fit a frame")
    try:
        return HEADER.pack(tid, protocol, len(payload) + 1, number) + payload
    except struct.error:
        raise CodecError(f"tid {tid} / protocol {protocol} / register {number} out of range") from None


def _register_number(key: int | str) -> int:
    if isinstance(key, int):
        return key
    return lookup(key).number


def encode_request(
    register: int | str | Register,
    params: Mapping[str, Any] | None = None,
    *,
    tid: int = 1,
    protocol: int = PROTOCOL_PRIVATE,
    variant: int | None = None,
) -> bytes:
    """Encode a request: `params` maps field names to values (tuples for vectors).

    The layout is the main one unless the values fit a variant only, or
    `variant` (an index into Register.layouts) names one.
    """
    spec = _register(register)
    return encode_request_payload(spec, spec.encode("request", params, variant), tid=tid, protocol=protocol)


def encode_response_payload(
    register: int, payload: bytes, *, tid: int, protocol: int = PROTOCOL_PRIVATE, state: int = 0
) -> bytes:
    """A response frame around already-encoded parameter bytes."""
    if len(payload) + 2 > MAX_LENGTH:
        raise CodecError(f"{len(payload)} parameter bytes do not fit a frame")
    try:
        return _HEADER_STATE.pack(tid, protocol, len(payload) + 2, register, state) + payload
    except struct.error:
        raise CodecError("response header field out of range") from None


def encode_response(
    register: int | str | Register,
    params: Mapping[str, Any] | None = None,
    *,
    tid: int = 1,
    protocol: int = PROTOCOL_PRIVATE,
    state: int = 0,
    variant: int | None = None,
) -> bytes:
    """Encode a response (the simulator's side)."""
    spec = _register(register)
    payload = spec.encode("response", params, variant)
    return encode_response_payload(spec.number, payload, tid=tid, protocol=protocol, state=state)


def encode_feedback(fb: Feedback) -> bytes:
    return _FEEDBACK.pack(
        fb.tid, fb.protocol, FEEDBACK_SIZE - HEADER_SIZE, FEEDBACK_MARKER, 0,
        fb.feedback_type, fb.register, fb.task_id, fb.code, fb.timestamp_us,
    )


# -- decoding -----------------------------------------------------------------

def _check_frame(frame: bytes | memoryview, minimum_length: int) -> tuple[int, int, int]:
    if len(frame) < HEADER_SIZE + minimum_length:
        raise TruncatedFrame(
            f"frame of {len(frame)} bytes is shorter than a header "
            f"({HEADER_SIZE + minimum_length} bytes)"
        )
    tid, protocol, length = struct.unpack_from(">HHH", frame, 0)
    if length < minimum_length:
        raise CodecError(f"length field {length} is below the minimum {minimum_length}")
    if len(frame) < HEADER_SIZE + length:
        raise TruncatedFrame(
            f"frame announces {length} bytes after the header but only "
            f"{len(frame) - HEADER_SIZE} are there"
        )
    if len(frame) > HEADER_SIZE + length:
        raise CodecError(
            f"{len(frame) - HEADER_SIZE - length} bytes follow the frame "
            f"(length field {length}); split the stream first"
        )
    return tid, protocol, length


def decode_request(frame: bytes | memoryview, *, strict: bool = True) -> Request:
    """Decode one request frame.

    With strict=False an unknown register or a payload that fits no layout
    still gives a Request (params None, `error` saying why) so that a
    controller can answer it with a warning instead of failing.
    """
    if len(frame) >= 7:  # the common case in one unpack: a whole frame
        tid, protocol, length, number = HEADER.unpack_from(frame)
        if length >= 1 and len(frame) == HEADER_SIZE + length:
            payload = frame[7:] if type(frame) is bytes else bytes(frame[7:])
            spec = BY_NUMBER.get(number)
            if spec is not None:
                try:
                    return Request(tid, protocol, number, payload, spec.decode("request", payload))
                except CodecError as exc:
                    if strict:
                        raise
                    return Request(tid, protocol, number, payload, None, str(exc))
    tid, protocol, length = _check_frame(frame, 1)
    number = frame[6]
    payload = bytes(frame[7 : HEADER_SIZE + length])
    spec = BY_NUMBER.get(number)
    if spec is None:
        if strict:
            raise UnknownRegister(f"no register {number}")
        return Request(tid, protocol, number, payload, None, f"no register {number}")
    try:
        params = spec.decode("request", payload)
    except CodecError as exc:
        if strict:
            raise
        return Request(tid, protocol, number, payload, None, str(exc))
    return Request(tid, protocol, number, payload, params)


def decode_response(frame: bytes | memoryview, layout: Layout | None = None) -> Response:
    """Decode one response frame (not a feedback frame; see decode_feedback).

    Liberal in what the controller sends (Register.decode_reply): bytes after the known fields
    are kept in `Response.trailing`; `layout` is the response layout the request asked for.
    """
    if len(frame) >= 8:  # the common case in one unpack: a whole frame of a known register
        tid, protocol, length, number, state = _HEADER_STATE.unpack_from(frame)
        if length >= 2 and len(frame) == HEADER_SIZE + length:
            spec = BY_NUMBER.get(number)
            if spec is not None:
                payload = frame[8:] if type(frame) is bytes else bytes(frame[8:])
                params, used = spec.decode_reply(payload, 0, layout)
                return Response(tid, protocol, number, state, payload, params, used)
    tid, protocol, length = _check_frame(frame, 2)
    number = frame[6]
    state = frame[7]
    payload = bytes(frame[8 : HEADER_SIZE + length])
    spec = BY_NUMBER.get(number)
    if spec is None:
        raise UnknownRegister(f"response for unknown register {number}")
    params, used = spec.decode_reply(payload, 0, layout)
    return Response(tid, protocol, number, state, payload, params, used)


def is_feedback(frame: bytes | memoryview) -> bool:
    return len(frame) > 6 and frame[6] == FEEDBACK_MARKER


def decode_feedback(frame: bytes | memoryview) -> Feedback:
    if len(frame) < FEEDBACK_SIZE:
        raise TruncatedFrame(f"feedback frame of {len(frame)} bytes (needs {FEEDBACK_SIZE})")
    tid, protocol, length, marker, _state, ftype, reg, task, code, ts = _FEEDBACK.unpack_from(frame)
    if marker != FEEDBACK_MARKER:
        raise CodecError("not a feedback frame (byte 6 is not 0xFF)")
    if length != len(frame) - HEADER_SIZE:
        raise CodecError(f"feedback length field {length} does not match {len(frame) - HEADER_SIZE}")
    return Feedback(tid, protocol, ftype, reg, task, code, ts)


class StreamSplitter:
    """Cuts a byte stream into whole frames; a subclass says how long the frame at `pos` is.

    Tolerates any segmentation: feed it whatever recv() returned and it returns the frames
    completed so far, keeping the remainder. A size that cannot be resynchronised raises
    CodecError; the caller drops the connection.
    """

    __slots__ = ("_buf",)
    prefix_size = HEADER_SIZE  # bytes needed to know a frame's size

    def __init__(self) -> None:
        self._buf = bytearray()

    @property
    def pending(self) -> int:
        """Bytes held back waiting for the rest of a frame."""
        return len(self._buf)

    frame_size: Callable[[bytearray, int], int]  # each subclass: the size of the frame at pos

    def take(self, buf: bytearray, pos: int, total: int) -> bytes:
        return bytes(buf[pos : pos + total])

    def feed(self, data: bytes) -> list[bytes]:
        buf = self._buf
        buf += data
        frames: list[bytes] = []
        pos = 0
        end = len(buf)
        while end - pos >= self.prefix_size:
            try:
                total = self.frame_size(buf, pos)
            except CodecError:
                del buf[:pos]
                raise
            if end - pos < total:
                break
            frames.append(self.take(buf, pos, total))
            pos += total
        if pos:
            del buf[:pos]
        return frames


class FrameSplitter(StreamSplitter):
    """Cuts a TCP byte stream into whole frames at `length + 6`.

    A length field below `minimum_length` or above `maximum_length` raises CodecError.
    """

    __slots__ = ("minimum_length", "maximum_length")

    def __init__(self, minimum_length: int = 1, maximum_length: int = MAX_LENGTH):
        super().__init__()
        self.minimum_length = minimum_length
        self.maximum_length = maximum_length

    def frame_size(self, buf: bytearray, pos: int) -> int:
        length = (buf[pos + 4] << 8) | buf[pos + 5]
        if not self.minimum_length <= length <= self.maximum_length:
            raise CodecError(f"frame length field {length} outside {self.minimum_length}..{self.maximum_length}")
        return HEADER_SIZE + length
