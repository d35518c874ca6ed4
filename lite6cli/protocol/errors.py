"""The codec's own error types: every decoding failure raises one of these."""

from __future__ import annotations


class CodecError(ValueError):
    """Bytes that are not a valid frame, or values that cannot be encoded."""


class TruncatedFrame(CodecError):
    """The data ends before the frame it announces."""


class UnknownRegister(CodecError):
    """A register number or name that is not in the table."""
