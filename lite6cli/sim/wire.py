"""The simulator's wire adapter: a request frame in, the register's handler run on the model, a reply out.

`handle_frame` decodes a request with the shared codec, dispatches it to the
register's handler (sim/handlers/<group>.py, found in dispatch.HANDLERS), and
encodes the reply with the state byte computed from the arm's condition
(docs/PROTOCOL.md §2.3). The model (sim/model.py) knows nothing of this.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ..protocol.errors import CodecError
from ..protocol.fields import zero_value
from ..protocol.frame import (
    PRIVATE_PROTOCOLS,
    PROTOCOL_MODBUS,
    STATE_ERROR,
    STATE_NOT_READY,
    STATE_WARNING,
    decode_request,
    encode_response_payload,
)
from ..protocol.registers import BY_NUMBER, Register
from . import handlers as _handlers  # noqa: F401 (importing it fills dispatch.HANDLERS)
from . import modbus_tcp
from .dispatch import HANDLERS, Fault, Refused, Warn

if TYPE_CHECKING:
    from .model import Controller


class Session:
    """One client connection: its feedback mask and a way to push frames to it."""

    def __init__(self, send: Callable[[bytes], None] | None = None):
        self.send = send
        self.feedback_mask = 0
        self.closed = False
        self.refused = False  # the last request's handler refused it (not ready, wrong mode)

    def push(self, frame: bytes) -> None:
        if self.send is not None and not self.closed:
            self.send(frame)


class Call:
    """What a handler knows about the request besides its parameters."""

    __slots__ = ("session", "tid", "protocol", "register", "payload")

    def __init__(self, session: Session, req):
        self.session = session
        self.tid, self.protocol, self.register, self.payload = req.tid, req.protocol, req.register, req.payload

    @property
    def origin(self) -> tuple[Session, int, int, int]:
        # the feedback mask is latched when the command arrives: the SDK sets 254, sends the
        # motion, and resets 254 to 0 at once, then waits for the frame when the motion ends
        return (self.session, self.tid, self.protocol, self.session.feedback_mask)


# fields where +inf means "keep this axis" (docs/PROTOCOL.md §4); elsewhere only finite values
_KEEP_FIELDS = frozenset({"pose", "pose1", "pose2", "joints", "pose_aa"})


def _finite_enough(spec: Register, params: dict[str, Any]) -> bool:
    for name, value in params.items():
        values = value if isinstance(value, tuple) else (value,)
        for v in values:
            if isinstance(v, float) and not math.isfinite(v):
                if v != v or v < 0 or name not in _KEEP_FIELDS or spec.modes is None:
                    return False
    return True


def handle_frame(ctl: Controller, frame: bytes, session: Session | None = None) -> bytes | None:
    """One request frame in, one response frame out (None: no reply is due)."""
    session = session or Session()
    protocol = (frame[2] << 8) | frame[3] if len(frame) >= 4 else -1
    if protocol == PROTOCOL_MODBUS:
        return modbus_tcp.handle(ctl, frame)  # the standard Modbus-TCP server beside it
    if protocol not in PRIVATE_PROTOCOLS:
        return None  # heartbeat (1) frames are not answered
    try:
        req = decode_request(frame, strict=False)
    except CodecError:
        return None
    delay = ctl.faults.before_reply(req.register)
    if delay is None:
        return None  # injected silence
    ctl.advance()
    session.refused = False
    spec = BY_NUMBER.get(req.register)
    handler = HANDLERS.get(req.register)
    params: dict[str, Any] | None = None
    extra_state = 0
    if spec is None or handler is None:
        ctl.warn(13)
    elif req.params is None or not _finite_enough(spec, req.params):
        ctl.warn(12)
    else:
        try:
            params = handler(ctl, req.params, Call(session, req))
        except Warn as w:
            ctl.warn(w.code)
            params = w.response
        except Refused as r:
            params = r.response
            extra_state = STATE_NOT_READY
            session.refused = True
        except Fault as f:
            ctl.fault(f.code, f.info)
        except (ValueError, ArithmeticError):
            # values the model cannot work with (huge or degenerate): a parameter error,
            # never a dead controller
            ctl.warn(12)
            params = None
    payload = response_payload(ctl, spec, params)
    reply = encode_response_payload(req.register, payload, tid=req.tid, protocol=req.protocol,
                                    state=state_byte(ctl) | extra_state)
    ctl.notify()
    return ctl.faults.mangle(req.register, reply)


def response_payload(ctl: Controller, spec: Register | None, params: dict[str, Any] | None) -> bytes:
    """The reply's parameters, with the fields the handler left out filled in (cmd_count, zeros)."""
    if spec is None:
        return b""
    layout = spec.response
    if params and len(params) == len(layout.fields) and layout.accepts(params):
        return layout.encode(params)  # every field given: nothing to fill in
    values = dict(params or {})
    if values and not layout.accepts(values):
        layout = spec.layout_for_values("response", values)
    for f in layout.fields:
        if f.optional or f.name in values:
            continue
        if f.name == "cmd_count":
            values["cmd_count"] = min(ctl.cmdnum, 0xFFFF)
        else:
            values[f.name] = zero_value(f)
    return layout.encode(values)


def state_byte(ctl: Controller) -> int:
    """The reply's state byte: error, warning, not ready (docs/PROTOCOL.md §2.3)."""
    b = 0
    if ctl.s.error_code:
        b |= STATE_ERROR
    if ctl.s.warn_code:
        b |= STATE_WARNING
    if not ctl.ready:
        b |= STATE_NOT_READY
    return b
