"""Field types and layouts: how named values become bytes and back.

A *layout* is an ordered tuple of `Field`s. Layouts are compiled once into
`struct.Struct` segments (one per run of fields sharing a byte order), so that
encoding and decoding a frame costs a handful of C calls.

Byte order follows PROTOCOL.md section 3: integers of 16 bits and more are
big-endian unless a field says otherwise (i32 request parameters are
little-endian and say so in the register table), fp32 is always
little-endian, u8/i8/str/bytes have no byte order.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from itertools import combinations
from typing import Any, Iterable, Mapping

from .errors import CodecError

# type -> (struct code, element size, natural byte order or "" when it has none)
_TYPES: dict[str, tuple[str, int, str]] = {
    "u8": ("B", 1, ""),
    "i8": ("b", 1, ""),
    "u16": ("H", 2, ">"),
    "i16": ("h", 2, ">"),
    "u32": ("I", 4, ">"),
    "i32": ("i", 4, ">"),
    "u64": ("Q", 8, ">"),
    "fp32": ("f", 4, "<"),
    "str": ("s", 1, ""),
    "bytes": ("s", 1, ""),
}
TYPE_NAMES = tuple(_TYPES)

_INT_RANGES = {
    "u8": (0, 0xFF),
    "i8": (-0x80, 0x7F),
    "u16": (0, 0xFFFF),
    "i16": (-0x8000, 0x7FFF),
    "u32": (0, 0xFFFFFFFF),
    "i32": (-0x80000000, 0x7FFFFFFF),
    "u64": (0, 0xFFFFFFFFFFFFFFFF),
}

VARIABLE = "n"  # count of a field whose length is whatever the frame leaves for it


@dataclass(frozen=True, slots=True)
class Field:
    """One named field of a layout.

    `count` is the number of elements (or bytes for str/bytes), or "n" for a
    field that takes whatever length the frame leaves. `unit` is the wire
    unit (comma-separated per element when they differ, e.g. a pose).
    """

    name: str
    type: str
    count: int | str = 1
    unit: str | None = None
    endian: str | None = None  # "be" / "le"; None = the type's natural order
    optional: bool = False
    when: str | None = None
    note: str | None = None

    def __post_init__(self) -> None:
        if self.type not in _TYPES:
            raise ValueError(f"field {self.name}: unknown type {self.type!r}")
        if self.endian not in (None, "be", "le"):
            raise ValueError(f"field {self.name}: endian must be 'be' or 'le'")

    @property
    def variable(self) -> bool:
        return self.count == VARIABLE

    @property
    def element_size(self) -> int:
        return _TYPES[self.type][1]

    @property
    def size(self) -> int:
        """Byte size of a fixed-count field (0 for a variable one)."""
        return 0 if self.variable else self.element_size * int(self.count)

    @property
    def order(self) -> str:
        """struct byte-order prefix ('<', '>' or '' for order-free types)."""
        natural = _TYPES[self.type][2]
        if not natural:
            return ""
        if self.endian == "le":
            return "<"
        if self.endian == "be":
            return ">"
        return natural

    @property
    def is_text(self) -> bool:
        return self.type in ("str", "bytes")

    @property
    def is_scalar(self) -> bool:
        return not self.is_text and self.count == 1

    def code(self, count: int) -> str:
        letter = _TYPES[self.type][0]
        return f"{count}s" if self.is_text else letter * count

    def unit_of(self, index: int) -> str | None:
        """Unit of element `index` (per-element units are comma-separated)."""
        if not self.unit or "," not in self.unit:
            return self.unit
        parts = self.unit.split(",")
        return parts[index] if index < len(parts) else parts[-1]


class _Plan:
    """A compiled layout for one concrete frame length."""

    __slots__ = ("fields", "segments", "size")

    def __init__(self, fields: tuple[Field, ...], counts: tuple[int, ...]):
        self.fields = fields
        segments: list[tuple[struct.Struct, tuple[tuple[Field, int], ...]]] = []
        order = ""
        codes: list[str] = []
        members: list[tuple[Field, int]] = []
        for f, n in zip(fields, counts):
            if f.order and order and f.order != order:
                segments.append((struct.Struct(order + "".join(codes)), tuple(members)))
                codes, members, order = [], [], ""
            order = order or f.order
            codes.append(f.code(n))
            members.append((f, n))
        if members:
            segments.append((struct.Struct((order or "<") + "".join(codes)), tuple(members)))
        self.segments = tuple(segments)
        self.size = sum(s.size for s, _ in self.segments)

    def unpack(self, data: bytes | memoryview, offset: int = 0) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for st, members in self.segments:
            values = st.unpack_from(data, offset)
            offset += st.size
            i = 0
            for f, n in members:
                if f.is_text:
                    raw = values[i]
                    i += 1
                    out[f.name] = _text_out(f, raw)
                elif f.count == 1:
                    out[f.name] = values[i]
                    i += 1
                else:
                    out[f.name] = values[i : i + n]
                    i += n
        return out

    def pack(self, values: Mapping[str, Any]) -> bytes:
        chunks = []
        for st, members in self.segments:
            args: list[Any] = []
            for f, n in members:
                v = values[f.name]
                if f.is_text:
                    args.append(_text_in(f, v, n))
                elif f.count == 1 and n == 1:
                    args.append(v)
                else:
                    if len(v) != n:
                        raise CodecError(f"field {f.name!r} needs {n} values, got {len(v)}")
                    args.extend(v)
            try:
                chunks.append(st.pack(*args))
            except (struct.error, TypeError, OverflowError) as exc:
                raise CodecError(_explain_pack_error(members, values, exc)) from None
        return b"".join(chunks)


def _text_out(f: Field, raw: bytes) -> str | bytes:
    if f.type == "bytes":
        return bytes(raw)
    return raw.rstrip(b"\x00").decode("ascii", errors="replace")


def _text_in(f: Field, v: Any, n: int) -> bytes:
    if f.type == "bytes":
        if isinstance(v, str):
            v = bytes.fromhex(v)
        return bytes(v)
    if not isinstance(v, str):
        raise CodecError(f"field {f.name!r} needs a string, got {type(v).__name__}")
    try:
        raw = v.encode("ascii")
    except UnicodeEncodeError:
        raise CodecError(f"field {f.name!r} must be ASCII") from None
    if len(raw) > n:
        raise CodecError(f"field {f.name!r} holds at most {n} characters, got {len(raw)}")
    return raw


def _explain_pack_error(members, values, exc) -> str:
    for f, n in members:
        v = values.get(f.name)
        seq = v if isinstance(v, (list, tuple)) else [v]
        for item in seq:
            if f.type in _INT_RANGES:
                lo, hi = _INT_RANGES[f.type]
                if not isinstance(item, int):
                    return f"field {f.name!r} ({f.type}) needs integers, got {item!r}"
                if not lo <= item <= hi:
                    return f"field {f.name!r} ({f.type}) must be in {lo}..{hi}, got {item}"
            elif f.type == "fp32" and not isinstance(item, (int, float)):
                return f"field {f.name!r} (fp32) needs numbers, got {item!r}"
    return f"cannot encode {', '.join(f.name for f, _ in members)}: {exc}"


class Layout:
    """An ordered field list with optional trailing fields and at most one variable field.

    Decoding picks, from the frame length alone, which optional fields are
    present (the first matching subset in field order) and how long the
    variable field is. Encoding includes an optional field when its value is
    given (not None).
    """

    __slots__ = ("fields", "when", "_by_size", "_variable", "_plans", "_required", "_names")

    def __init__(self, fields: Iterable[Field], when: str | None = None):
        self.fields: tuple[Field, ...] = tuple(fields)
        self.when = when
        self._names = frozenset(f.name for f in self.fields)
        self._required = frozenset(f.name for f in self.fields if not f.optional)
        var = [f for f in self.fields if f.variable]
        if len(var) > 1:
            raise ValueError("a layout holds at most one variable-length field")
        self._variable = var[0] if var else None
        self._plans: dict[tuple[str, ...] | int, _Plan] = {}
        # payload size -> included fields, for every subset of optional fields
        self._by_size: dict[int, tuple[Field, ...]] = {}
        optional = [f for f in self.fields if f.optional]
        for k in range(len(optional) + 1):
            for chosen in combinations(optional, k):
                keep = tuple(f for f in self.fields if not f.optional or f in chosen)
                size = sum(f.size for f in keep)
                self._by_size.setdefault(size, keep)

    # -- introspection ---------------------------------------------------
    @property
    def names(self) -> frozenset[str]:
        return self._names

    @property
    def required(self) -> frozenset[str]:
        return self._required

    @property
    def fixed(self) -> bool:
        return self._variable is None

    @property
    def sizes(self) -> tuple[int, ...]:
        """Possible payload sizes (minimum sizes when a field is variable)."""
        return tuple(sorted(self._by_size))

    def describe_sizes(self) -> str:
        sizes = ", ".join(map(str, self.sizes))
        return sizes + (" (+ variable)" if self._variable else "")

    def accepts(self, values: Mapping[str, Any]) -> bool:
        """True when `values` names every required field and nothing unknown."""
        keys = {k for k, v in values.items() if v is not None}
        if not self._required <= keys <= self._names:
            return False
        for f in self.fields:  # vectors must have this layout's length
            v = values.get(f.name)
            if v is not None and not f.variable and not f.is_text and f.count != 1:
                if not hasattr(v, "__len__") or len(v) != f.count:
                    return False
        return True

    # -- codec -------------------------------------------------------------
    def _plan(self, keep: tuple[Field, ...], var_count: int = 0) -> _Plan:
        key = tuple(f.name for f in keep) + ((str(var_count),) if self._variable else ())
        plan = self._plans.get(key)
        if plan is None:
            counts = tuple(var_count if f.variable else int(f.count) for f in keep)
            plan = self._plans[key] = _Plan(keep, counts)
        return plan

    def match(self, size: int) -> _Plan | None:
        """The plan that decodes a payload of exactly `size` bytes, if any."""
        keep = self._by_size.get(size) if self._variable is None else None
        if keep is not None:
            return self._plan(keep)
        if self._variable is not None:
            for fixed_size, keep in self._by_size.items():
                rest = size - fixed_size
                if rest >= 0 and rest % self._variable.element_size == 0:
                    return self._plan(keep, rest // self._variable.element_size)
        return None

    def decode(self, payload: bytes | memoryview, offset: int = 0) -> dict[str, Any]:
        size = len(payload) - offset
        plan = self.match(size)
        if plan is None:
            raise CodecError(f"{size} parameter bytes fit none of the sizes {self.describe_sizes()}")
        return plan.unpack(payload, offset)

    def encode(self, values: Mapping[str, Any]) -> bytes:
        missing = self._required - {k for k, v in values.items() if v is not None}
        if missing:
            raise CodecError(f"missing field(s): {', '.join(sorted(missing))}")
        unknown = set(values) - self._names
        if unknown:
            raise CodecError(f"unknown field(s): {', '.join(sorted(unknown))}")
        keep = tuple(f for f in self.fields if not f.optional or values.get(f.name) is not None)
        var_count = 0
        if self._variable is not None:
            v = values[self._variable.name]
            var_count = len(_text_in(self._variable, v, 1 << 16)) if self._variable.is_text else len(v)
        return self._plan(keep, var_count).pack(values)


class PrefixLayout:
    """A layout decoded as far as the data reaches (report frames grow with firmware)."""

    __slots__ = ("fields", "_ends", "_plans")

    def __init__(self, fields: Iterable[Field]):
        self.fields = tuple(fields)
        ends, pos = [], 0
        for f in self.fields:
            pos += f.size
            ends.append(pos)
        self._ends = tuple(ends)
        self._plans: dict[int, _Plan] = {}

    @property
    def size(self) -> int:
        return self._ends[-1]

    def offset_of(self, name: str) -> int:
        for f, end in zip(self.fields, self._ends):
            if f.name == name:
                return end - f.size
        raise KeyError(name)

    def _plan(self, n_fields: int) -> _Plan:
        plan = self._plans.get(n_fields)
        if plan is None:
            keep = self.fields[:n_fields]
            plan = self._plans[n_fields] = _Plan(keep, tuple(int(f.count) for f in keep))
        return plan

    def fields_within(self, size: int) -> int:
        n = 0
        while n < len(self._ends) and self._ends[n] <= size:
            n += 1
        return n

    def decode(self, data: bytes | memoryview, size: int | None = None) -> dict[str, Any]:
        size = len(data) if size is None else size
        return self._plan(self.fields_within(size)).unpack(data, 0)

    def encode(self, values: Mapping[str, Any], size: int) -> bytes:
        """Encode the fields that fit in `size` bytes; absent values become zeros."""
        n = self.fields_within(size)
        plan = self._plan(n)
        filled = {f.name: values.get(f.name) for f in plan.fields}
        for f in plan.fields:
            if filled[f.name] is None:
                filled[f.name] = _zero(f)
        body = plan.pack(filled)
        return body + bytes(size - len(body))


def _zero(f: Field) -> Any:
    if f.is_text:
        return "" if f.type == "str" else b""
    z = 0.0 if f.type == "fp32" else 0
    return z if f.count == 1 else (z,) * int(f.count)
