"""Turn captured bytes into named fields with units (for `lite6 decode` and frame tracing).

Pure like the rest of protocol/: it returns data; the CLI renders it.
"""

from __future__ import annotations

import re
import struct
from dataclasses import dataclass, field
from typing import Any

from .errors import CodecError, TruncatedFrame
from .fields import Field
from .frame import (
    HEADER_SIZE,
    HEARTBEAT_FRAME,
    PRIVATE_PROTOCOLS,
    FrameSplitter,
    decode_feedback,
    decode_request,
    decode_response,
    is_feedback,
    state_flags,
)
from .registers import BY_NUMBER, Layout
from .reports import COMMON_SIZE, DEVELOP, MAX_REPORT_SIZE, RICH, ReportSplitter, decode_report

KINDS = ("request", "response", "report")

_HEX_NOISE = re.compile(r"0x|[\s:,\-_|]", re.IGNORECASE)


def parse_hex(text: str) -> bytes:
    """Bytes from hex text; spaces, colons, commas, dashes, pipes and 0x prefixes are ignored."""
    cleaned = _HEX_NOISE.sub("", text)
    if not cleaned:
        raise CodecError("no hex digits given")
    bad = re.search(r"[^0-9a-fA-F]", cleaned)
    if bad:
        raise CodecError(f"not a hex digit: {bad.group()!r}")
    if len(cleaned) % 2:
        raise CodecError(f"odd number of hex digits ({len(cleaned)}): a byte is cut in half")
    return bytes.fromhex(cleaned)


@dataclass(slots=True)
class DecodedField:
    """A field of a decoded frame: value, wire unit, note."""

    name: str
    value: Any
    unit: str | None = None
    note: str | None = None


@dataclass(slots=True)
class DecodedFrame:
    """A decoded frame of any kind, ready to render or dump as JSON."""

    kind: str  # request | response | feedback | report | heartbeat | modbus
    raw: bytes
    header: dict[str, Any] = field(default_factory=dict)
    register: int | None = None
    name: str | None = None
    layout: str | None = None  # which variant, when not the main layout
    fields: list[DecodedField] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    def as_dict(self) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "hex": self.raw.hex(" "),
            **self.header,
            **({"register": self.register, "name": self.name} if self.register is not None else {}),
            **({"layout": self.layout} if self.layout else {}),
            # values as decoded (tuples, bytes, non-finite floats): app/output.py makes them JSON
            "fields": {f.name: ({"value": f.value, "unit": f.unit} if f.unit else f.value)
                       for f in self.fields},
            **({"notes": self.notes} if self.notes else {}),
        }


def _fields_of(layout_fields: tuple[Field, ...], values: dict[str, Any]) -> list[DecodedField]:
    out = []
    for f in layout_fields:
        if f.name in values:
            out.append(DecodedField(f.name, values[f.name], f.unit, f.note))
    return out


def _layout_label(spec, direction: str, layout: Layout) -> str | None:
    return None if layout is spec.layouts(direction)[0] else layout.when


def describe_request(frame: bytes) -> DecodedFrame:
    req = decode_request(frame)
    spec = BY_NUMBER[req.register]
    layout = spec.layout_for_size("request", len(req.payload))
    return DecodedFrame(
        "request", bytes(frame),
        {"tid": req.tid, "protocol": req.protocol, "length": len(frame) - HEADER_SIZE},
        spec.number, spec.name, _layout_label(spec, "request", layout),
        _fields_of(layout.fields, req.params or {}),
    )


def describe_response(frame: bytes) -> DecodedFrame:
    if is_feedback(frame):
        fb = decode_feedback(frame)
        reg = BY_NUMBER.get(fb.register)
        return DecodedFrame(
            "feedback", bytes(frame), {"tid": fb.tid, "protocol": fb.protocol},
            fb.register, reg.name if reg else None, None,
            [DecodedField("feedback_type", fb.feedback_type, None, "1 start, 2 finish, 4 trigger, 32/64 other"),
             DecodedField("task_id", fb.task_id),
             DecodedField("code", fb.code, None, "0 success, 1 failure, 2 discarded"),
             DecodedField("timestamp_us", fb.timestamp_us, "us")],
        )
    rsp = decode_response(frame)
    spec = BY_NUMBER[rsp.register]
    layout = spec.layout_for_size("response", rsp.used)
    trailing = rsp.trailing
    notes = [f"{len(trailing)} trailing bytes not in the register's layout (ignored): "
             f"{trailing.hex(' ')}"] if trailing else []
    return DecodedFrame(
        "response", bytes(frame),
        {"tid": rsp.tid, "protocol": rsp.protocol, "length": len(frame) - HEADER_SIZE,
         "state": rsp.state, "flags": state_flags(rsp.state)},
        spec.number, spec.name, _layout_label(spec, "response", layout),
        _fields_of(layout.fields, rsp.params), notes,
    )


def describe_report(frame: bytes) -> DecodedFrame:
    rep = decode_report(frame)
    layout = DEVELOP if rep.stream == "develop" else RICH
    values = rep.as_dict()
    fields_ = [DecodedField("state", rep.state), DecodedField("mode", rep.mode)]
    fields_ += _fields_of(tuple(f for f in layout.fields if f.name not in ("size", "state_mode")), values)
    return DecodedFrame("report", bytes(frame), {"stream": rep.stream, "size": rep.size}, fields=fields_)


def _looks_like_report(data: bytes) -> bool:
    if len(data) < 4:
        return False
    size = struct.unpack_from(">I", data)[0]
    # read as a size, a control frame's tid and protocol id (2 or 3) give a number
    # far outside the report sizes, so the first word tells the two apart
    return COMMON_SIZE <= size <= MAX_REPORT_SIZE


def _describe_control(frame: bytes, as_: str | None) -> DecodedFrame:
    protocol = (frame[2] << 8) | frame[3]
    if as_ is None and frame == HEARTBEAT_FRAME:
        return DecodedFrame("heartbeat", frame, {"tid": 0, "protocol": 1},
                            notes=["legacy heartbeat frame (sent every 1 s with enable_heartbeat=True)"])
    if as_ is None and protocol not in PRIVATE_PROTOCOLS:
        return DecodedFrame("modbus" if protocol == 0 else "other", frame,
                            {"tid": (frame[0] << 8) | frame[1], "protocol": protocol},
                            notes=[f"protocol id {protocol} is not the private protocol (2 or 3); not decoded"])
    if as_ == "request":
        return describe_request(frame)
    if as_ == "response":
        return describe_response(frame)
    if is_feedback(frame):
        return describe_response(frame)
    attempts: list[DecodedFrame] = []
    errors: list[str] = []
    for fn in (describe_request, describe_response):
        try:
            attempts.append(fn(frame))
        except CodecError as exc:
            errors.append(f"as {fn.__name__.removeprefix('describe_')}: {exc}")
    if not attempts:
        raise CodecError("; ".join(errors))
    chosen = attempts[0]
    if len(attempts) > 1:
        chosen.notes.append("also decodes as a response; choose with --as response")
    return chosen


def describe_bytes(data: bytes, as_: str | None = None) -> list[DecodedFrame]:
    """Decode one or more captured frames of one kind; raises CodecError on anything invalid."""
    if as_ not in (None, *KINDS):
        raise CodecError(f"--as must be one of {', '.join(KINDS)}")
    if as_ == "report" or (as_ is None and _looks_like_report(data)):
        splitter = ReportSplitter()
        frames = splitter.feed(data)
        if splitter.pending or not frames:
            raise TruncatedFrame(_truncation(data, frames, report=True))
        return [describe_report(f) for f in frames]
    control = FrameSplitter(minimum_length=1)
    frames = control.feed(data)
    if control.pending or not frames:
        raise TruncatedFrame(_truncation(data, frames, report=False))
    return [_describe_control(f, as_) for f in frames]


def _truncation(data: bytes, frames: list[bytes], report: bool) -> str:
    used = sum(map(len, frames))
    rest = data[used:]
    if report:
        if len(rest) < 4:
            return f"truncated report: {len(rest)} bytes, no complete size field"
        want = struct.unpack_from(">I", rest)[0]
        return f"truncated report: size field says {want} bytes, {len(rest)} present"
    if len(rest) < HEADER_SIZE:
        return f"truncated frame: {len(rest)} bytes, shorter than the 6-byte header"
    want = (rest[4] << 8) | rest[5]
    return f"truncated frame: header announces {want} bytes after it, {len(rest) - HEADER_SIZE} present"
