"""The shared codec of the controller's private protocol: bytes in, values out.

Pure: no sockets, no Click, no rich, no numpy. See registers.py (the table),
fields.py (types and layouts), frame.py (control frames), reports.py (report
streams), codes.py (states, modes, error codes), units.py (units, ranges),
toolio.py (tool IO and GPIO layout, analog scaling) and ports.py (the port shift).
"""

from .errors import CodecError, TruncatedFrame, UnknownRegister
from .frame import (
    Feedback,
    FrameSplitter,
    Request,
    Response,
    decode_feedback,
    decode_request,
    decode_response,
    encode_feedback,
    encode_request,
    encode_request_payload,
    encode_response,
    encode_response_payload,
    is_feedback,
)
from .registers import BY_NAME, BY_NUMBER, GROUPS, REGISTERS, Register, lookup

_REPORT_NAMES = ("Report", "ReportSplitter", "decode_report", "encode_report")


def __getattr__(name: str):
    # the report layouts load on first use: most one-off commands never read a report
    if name in _REPORT_NAMES:
        from . import reports

        return getattr(reports, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

__all__ = [
    "BY_NAME", "BY_NUMBER", "GROUPS", "REGISTERS", "CodecError", "Feedback", "FrameSplitter",
    "Register", "Report", "ReportSplitter", "Request", "Response", "TruncatedFrame",
    "UnknownRegister", "decode_feedback", "decode_report", "decode_request", "decode_response",
    "encode_feedback", "encode_report", "encode_request", "encode_request_payload",
    "encode_response", "encode_response_payload", "is_feedback", "lookup",
]
