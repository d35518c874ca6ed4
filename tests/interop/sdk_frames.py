"""Offline oracle: the exact bytes the vendor SDK writes to the control socket.

The vendor SDK (``xarm-python-sdk``, package ``xarm``) builds every control-socket
frame in ``xarm.core.wrapper.uxbus_cmd_tcp.UxbusCmdTcp.send_modbus_request`` and
hands it to ``self.arm_port.write()``; that byte string is what ``socket.send``
puts on the wire (6-byte header included).  Replies are consumed with
``arm_port.read(timeout)``, which must return one complete frame.

This module gives an SDK command object a fake port that

* records every frame written (request frames, exactly as the SDK built them);
* answers each request at once with a well-formed private-protocol reply that
  echoes transaction id, protocol id and register, carries state byte 0 (or the
  one asked for) and exactly the number of parameter bytes the SDK is about to
  decode (zeros unless a canned reply is given);
* raises :class:`NoReplyError` instead of letting the SDK poll until its
  2-500 s timeout, should the SDK ever read without having written.

Nothing here opens a socket.  A capture takes well under a millisecond.

Usage::

    from sdk_frames import capture, hexs

    frames = capture(lambda c: c.motion_en(8, 1))            # tid 1, protocol 2
    assert hexs(frames[0]) == "00 01 00 02 00 03 0B 08 01"

    frames = capture(lambda c: (c.get_state(), c.get_state()), protocol=3, tid=65535)
    # -> tids FF FF then 00 01 (the SDK wraps 65535 -> 1)

Only the SDK's *own* code builds the bytes; this module never encodes a request.
"""
from __future__ import annotations

import contextlib
import io
import struct
import threading
import time as _real_time
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

import xarm.core.wrapper.uxbus_cmd as _sdk_uxbus_cmd_module
from xarm.core.wrapper.uxbus_cmd_tcp import UxbusCmdTcp

__all__ = [
    "CaptureResult",
    "FakePort",
    "Frame",
    "NoReplyError",
    "capture",
    "capture_full",
    "capture_one",
    "hexs",
    "parse_frame",
    "sdk_version",
    "session",
]

# A canned reply: either the parameter bytes that follow the state byte, or a
# callable taking the request frame and returning those bytes.
ReplySpec = bytes | bytearray | Callable[[bytes], bytes]


class NoReplyError(RuntimeError):
    """The SDK tried to read a reply although no request is pending."""


def sdk_version() -> str:
    """Version string of the installed vendor SDK."""
    try:
        from xarm.version import __version__  # type: ignore
    except Exception:  # pragma: no cover - layout differs between releases
        from xarm.core.version import __version__  # type: ignore
    return __version__


def hexs(frame: bytes) -> str:
    """``b'\\x00\\x01'`` -> ``'00 01'`` (upper case, space separated)."""
    return " ".join(f"{b:02X}" for b in frame)


@dataclass(frozen=True)
class Frame:
    tid: int
    protocol: int
    length: int
    register: int
    params: bytes


def parse_frame(frame: bytes) -> Frame:
    """Split a request frame into header fields and parameter bytes."""
    if len(frame) < 7:
        raise ValueError(f"frame shorter than 7 bytes: {frame!r}")
    tid, prot, length = struct.unpack(">HHH", frame[:6])
    return Frame(tid, prot, length, frame[6], bytes(frame[7:]))


# --------------------------------------------------------------------------- replies

def _variable_reply_len(register: int, frame: bytes) -> int | None:
    """Parameter count for reads the SDK issues with ``num = -1`` (length taken
    from the reply).  Values are the sizes the SDK decodes without error."""
    sub = frame[7] if len(frame) > 7 else None
    if register == 139:          # CGPIO_GET_STATE: 34 (50 on 1300-series boxes)
        return 34
    if register == 230:          # GET_TRAJ_SPEEDING: i32, i32, fp32
        return 12
    if register == 233:          # GET_COMMON_PARAM, shape depends on the type byte
        if sub in (6, 12, 14):
            return 24
        if sub == 26:
            return 1
        return 4
    if register == 234:          # GET_COMMON_INFO
        return {1: 1, 2: 1, 50: 4, 101: 9, 107: 9, 102: 5, 104: 5,
                105: 8, 103: 29, 106: 29}.get(sub, 1)
    return None


def _rs485_reply(frame: bytes) -> bytes:
    """Reply parameters for 124/241: host id + a plausible Modbus-RTU answer."""
    params = bytes(frame[7:])
    if len(params) >= 7 and params[2] in (0x03, 0x04):
        count = struct.unpack(">H", params[5:7])[0]
        return params[:3] + bytes([2 * count & 0xFF]) + bytes(2 * count)
    if len(params) >= 7 and params[2] == 0x10:
        return params[:7]
    return params


def _standard_modbus_pdu(pdu: bytes) -> bytes:
    """Normal (non-exception) response PDU for a standard Modbus TCP request."""
    fc = pdu[0]
    if fc in (0x01, 0x02) and len(pdu) >= 5:
        qty = struct.unpack(">H", pdu[3:5])[0]
        n = (qty + 7) // 8
        return bytes([fc, n]) + bytes(n)
    if fc in (0x03, 0x04) and len(pdu) >= 5:
        qty = struct.unpack(">H", pdu[3:5])[0]
        return bytes([fc, 2 * qty & 0xFF]) + bytes(2 * qty)
    if fc in (0x05, 0x06, 0x0F, 0x10):
        return pdu[:5]
    if fc == 0x16:
        return pdu[:7]
    if fc == 0x17 and len(pdu) >= 5:
        qty = struct.unpack(">H", pdu[3:5])[0]
        return bytes([fc, 2 * qty & 0xFF]) + bytes(2 * qty)
    return pdu


class FakePort:
    """Duck-typed stand-in for the SDK's control-socket port.

    The SDK uses only ``connected``, ``flush()``, ``write(data) -> 0`` and
    ``read(timeout) -> frame | -1`` on it.
    """

    port_type = "main-socket"

    def __init__(self, replies: Mapping[int, ReplySpec] | None = None,
                 state: int = 0, cmd_count: bool = False):
        self.frames: list[bytes] = []
        self.replies: list[bytes] = []
        self._canned: dict[int, ReplySpec] = dict(replies or {})
        self._state = state & 0xFF
        self._cmd_count = cmd_count
        self._pending: bytes | None = None
        self._expect: int | None = None
        self.sleeps: list[float] = []
        # parameter count the SDK asked for on each read (-1 = "whatever the
        # reply's length field says"); one entry per reply, in order
        self.expects: list[int] = []
        self.connected = True

    # -- called by the recording command object just before it reads a reply
    def expect(self, num: int) -> None:
        self._expect = num

    # -- SDK port interface
    def flush(self, fromid: int = -1, toid: int = -1) -> int:
        return 0

    def write(self, data: bytes) -> int:
        frame = bytes(data)
        self.frames.append(frame)
        self._pending = frame
        return 0

    def read(self, timeout: float | None = None):
        if self._pending is None:
            raise NoReplyError("SDK waits for a reply but no request is pending")
        frame, self._pending = self._pending, None
        reply = self._reply_for(frame, self._expect)
        self.expects.append(-1 if self._expect is None else self._expect)
        self._expect = None
        self.replies.append(reply)
        return reply

    def close(self) -> None:
        self.connected = False

    # -- reply construction
    def _reply_for(self, frame: bytes, expect: int | None) -> bytes:
        tid_prot = frame[:4]
        register = frame[6]
        if struct.unpack(">H", frame[2:4])[0] == 0:      # standard Modbus TCP
            pdu = _standard_modbus_pdu(bytes(frame[7:]))
            return tid_prot + struct.pack(">HB", len(pdu) + 1, register) + pdu
        params = self._params_for(frame, register, expect)
        return tid_prot + struct.pack(">HBB", len(params) + 2, register, self._state) + params

    def _params_for(self, frame: bytes, register: int, expect: int | None) -> bytes:
        canned = self._canned.get(register)
        if canned is not None:
            return bytes(canned(frame) if callable(canned) else canned)
        if register in (124, 241):
            return _rs485_reply(frame)
        if expect is not None and expect >= 0:
            n = expect
            if n == 0 and self._cmd_count:
                n = 2
            return bytes(n)
        return bytes(_variable_reply_len(register, frame) or 0)


class _RecordingUxbusCmdTcp(UxbusCmdTcp):
    """The SDK's own command class; the only addition tells the fake port how many
    parameter bytes the SDK is about to decode.  Frame building is untouched."""

    def recv_modbus_response(self, t_unit_id, t_trans_id, num, timeout, *args, **kwargs):
        expect = getattr(self.arm_port, "expect", None)
        if expect is not None:
            expect(num)
        return super().recv_modbus_response(t_unit_id, t_trans_id, num, timeout, *args, **kwargs)


# --------------------------------------------------------------------------- sleeps

class _SleeplessTime:
    """Proxy for the ``time`` module as seen by ``xarm.core.wrapper.uxbus_cmd``:
    everything is the real module except ``sleep``, which is recorded."""

    def __init__(self, record: list[float]):
        self._record = record

    def sleep(self, seconds: float) -> None:
        self._record.append(seconds)

    def __getattr__(self, name: str) -> Any:
        return getattr(_real_time, name)


_capture_lock = threading.RLock()


@contextlib.contextmanager
def _no_sdk_sleeps(record: list[float]) -> Iterator[None]:
    # The command module sleeps in save_traj/load_traj (2 s), set_modbus_baudrate
    # (0.3 s) and rate-limited RS-485 calls.  Replace its ``time`` binding for the
    # duration of the capture (captures are serialised by _capture_lock).
    saved = _sdk_uxbus_cmd_module.time
    _sdk_uxbus_cmd_module.time = _SleeplessTime(record)
    try:
        yield
    finally:
        _sdk_uxbus_cmd_module.time = saved


# --------------------------------------------------------------------------- API

@dataclass
class CaptureResult:
    frames: list[bytes]              # request frames, in send order
    replies: list[bytes]             # the fake replies, one per read
    result: Any = None               # whatever ``call`` returned
    sleeps: list[float] = field(default_factory=list)   # skipped SDK sleeps
    expects: list[int] = field(default_factory=list)    # param bytes the SDK asked for, per reply
    next_tid: int = 0                # the command object's tid counter afterwards


def _check_u16(name: str, value: int) -> int:
    if not isinstance(value, int) or not 0 <= value <= 0xFFFF:
        raise ValueError(f"{name} must be an int in 0..65535, got {value!r}")
    return value


@contextlib.contextmanager
def session(*, protocol: int = 2, tid: int = 1,
            replies: Mapping[int, ReplySpec] | None = None, state: int = 0,
            cmd_count: bool = False, skip_sleeps: bool = True,
            cmd_kwargs: Mapping[str, Any] | None = None):
    """Context manager yielding ``(cmd, port)`` for multi-step use.

    ``cmd`` is an instance of the SDK's ``UxbusCmdTcp`` (the tid counter is
    per instance, so one session = one counter).  ``port.frames`` collects the
    frames.  ``protocol`` sets the private protocol id (2 after connect, 3 once
    the SDK has switched to keep-alive); ``tid`` is the first transaction id.
    ``replies`` maps register -> reply parameter bytes (or callable(frame)).
    ``cmd_count=True`` appends a zero cmd-count u16 where the SDK reads nothing.
    """
    _check_u16("protocol", protocol)
    _check_u16("tid", tid)
    sleeps: list[float] = []
    with _capture_lock:
        port = FakePort(replies=replies, state=state, cmd_count=cmd_count)
        cmd = _RecordingUxbusCmdTcp(port, **dict(cmd_kwargs or {}))
        if protocol != cmd.get_protocol_identifier():
            with contextlib.redirect_stdout(io.StringIO()):   # SDK prints a notice
                cmd.set_protocol_identifier(protocol)
        cmd._transaction_id = tid
        port.sleeps = sleeps
        ctx = _no_sdk_sleeps(port.sleeps) if skip_sleeps else contextlib.nullcontext()
        with ctx:
            yield cmd, port


def capture_full(call: Callable[[UxbusCmdTcp], Any], **kwargs) -> CaptureResult:
    """Run ``call(cmd)`` against a fake port; return frames, replies, result."""
    with session(**kwargs) as (cmd, port):
        result = call(cmd)
        return CaptureResult(frames=list(port.frames), replies=list(port.replies),
                             result=result, sleeps=list(port.sleeps),
                             expects=list(port.expects),
                             next_tid=cmd._get_trans_id())


def capture(call: Callable[[UxbusCmdTcp], Any], *, protocol: int = 2, tid: int = 1,
            replies: Mapping[int, ReplySpec] | None = None, state: int = 0,
            **kwargs) -> list[bytes]:
    """Frames the SDK writes while running ``call(cmd)``.

    >>> capture(lambda c: c.get_version())
    [b'\\x00\\x01\\x00\\x02\\x00\\x01\\x01']
    """
    return capture_full(call, protocol=protocol, tid=tid, replies=replies,
                        state=state, **kwargs).frames


def capture_one(call: Callable[[UxbusCmdTcp], Any], **kwargs) -> bytes:
    """Like :func:`capture` but requires exactly one frame and returns it."""
    frames = capture(call, **kwargs)
    if len(frames) != 1:
        raise AssertionError(f"expected 1 frame, SDK wrote {len(frames)}: {[hexs(f) for f in frames]}")
    return frames[0]
