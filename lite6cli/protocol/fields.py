"""Field types and layouts: how named values become bytes and back.

A *layout* is an ordered tuple of `Field`s. Layouts are compiled once into
`struct.Struct` segments (one per run of fields sharing a byte order), so that
encoding and decoding a frame costs a handful of C calls.

Byte order follows docs/PROTOCOL.md §3: integers of 16 bits and more are
big-endian unless a field says otherwise (i32 request parameters are
little-endian and say so in the register table), fp32 is always
little-endian, u8/i8/str/bytes have no byte order.
"""

from __future__ import annotations

import struct
import threading
from collections.abc import Iterable, Mapping
from itertools import combinations

from ..records import Record
from .errors import CodecError

TYPE_CHECKING = False  # annotations only: importing typing costs a one-off command ~3 ms
if TYPE_CHECKING:
    from typing import Any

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


class Field(Record):
    """One named field of a layout.

    `count` is the number of elements (or bytes for str/bytes), or "n" for a
    field that takes whatever length the frame leaves. `unit` is the wire
    unit (comma-separated per element when they differ, e.g. a pose).
    `endian` is "be" / "le", or None for the type's natural order.
    """

    __slots__ = ("name", "type", "count", "unit", "endian", "optional", "when", "note")

    def __init__(self, name: str, type: str, count: int | str = 1, unit: str | None = None,
                 endian: str | None = None, optional: bool = False, when: str | None = None,
                 note: str | None = None):
        if type not in _TYPES:
            raise ValueError(f"field {name}: unknown type {type!r}")
        if endian not in (None, "be", "le"):
            raise ValueError(f"field {name}: endian must be 'be' or 'le'")
        self.name = name
        self.type = type
        self.count = count
        self.unit = unit
        self.endian = endian
        self.optional = optional
        self.when = when
        self.note = note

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

    def code(self, count: int) -> str:
        letter = _TYPES[self.type][0]
        return f"{count}s" if self.is_text else letter * count


class _Plan:
    """A compiled layout for one concrete frame length.

    Fields are grouped into struct segments (one per run of a byte order) and
    a specialised pack/unpack function is generated for the plan, so that a
    frame costs a few C calls rather than a Python loop per field.
    """

    __slots__ = ("fields", "counts", "segments", "size", "unpack_from", "_pack")

    def __init__(self, fields: tuple[Field, ...], counts: tuple[int, ...]):
        self.fields = fields
        self.counts = counts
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
        self.size = sum(st.size for st, _ in self.segments)
        self.unpack_from, self._pack = self._generate()

    def _generate(self):
        """Source for unpack/pack specialised to this plan (names come from the table)."""
        ns: dict[str, Any] = {"_text_out": _text_out, "_text_in": _text_in, "CodecError": CodecError}
        un = ["def unpack_from(data, offset=0):"]
        items, pk_pre, pk_parts = [], [], []
        pos = 0
        for k, (st, members) in enumerate(self.segments):
            ns[f"S{k}"] = st
            un.append(f"    t{k} = S{k}.unpack_from(data, offset + {pos})")
            pos += st.size
            args, i = [], 0
            for j, (f, n) in enumerate(members):
                key = repr(f.name)
                if f.is_text:
                    ns[f"F{k}_{j}"] = f
                    items.append(f"{key}: _text_out(F{k}_{j}, t{k}[{i}])")
                    args.append(f"_text_in(F{k}_{j}, g({key}), {n})")
                    i += 1
                elif f.count == 1:
                    items.append(f"{key}: t{k}[{i}]")
                    args.append(f"g({key})")
                    i += 1
                else:
                    items.append(f"{key}: t{k}[{i}:{i + n}]")
                    var = f"v{k}_{j}"
                    pk_pre.append(f"    {var} = g({key})")
                    message = repr(f"field {f.name!r} needs {n} values, got %d")
                    pk_pre.append(f"    if len({var}) != {n}: raise CodecError({message} % len({var}))")
                    args.append(f"*{var}")
                    i += n
            pk_parts.append(f"S{k}.pack({', '.join(args)})")
        un.append("    return {" + ", ".join(items) + "}")
        pk = ["def pack(values):", "    g = values.__getitem__", *pk_pre,
              "    return " + (" + ".join(pk_parts) or "b''")]
        exec("\n".join(un) + "\n" + "\n".join(pk), ns)  # noqa: S102 - code built from the table only
        return ns["unpack_from"], ns["pack"]

    def unpack(self, data: bytes | memoryview, offset: int = 0) -> dict[str, Any]:
        return self.unpack_from(data, offset)

    def pack(self, values: Mapping[str, Any]) -> bytes:
        try:
            return self._pack(values)
        except (struct.error, TypeError, OverflowError, KeyError) as exc:
            raise CodecError(_explain_pack_error(self.segments, values, exc)) from None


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


def _explain_pack_error(segments, values, exc) -> str:
    members = [m for _, ms in segments for m in ms]
    for f, _n in members:
        if f.name not in values or values[f.name] is None:
            return f"missing field {f.name!r}"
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


_PREPARING = threading.Lock()  # a layout's derived tables are built once, by one thread


class Layout:
    """An ordered field list with optional trailing fields and at most one variable field.

    Decoding picks, from the frame length alone, which optional fields are
    present (the first matching subset in field order) and how long the
    variable field is. Encoding includes an optional field when its value is
    given (not None).
    """

    __slots__ = ("fields", "when", "_by_size", "_variable", "_plans", "_required", "_names",
                 "_vectors", "_size_plans", "_key_plans")

    _DERIVED = frozenset(__slots__) - {"fields", "when"}

    def __init__(self, fields: Iterable[Field], when: str | None = None):
        # only the fields now: the rest is derived on first use (140 registers load at start-up)
        self.fields: tuple[Field, ...] = tuple(fields)
        self.when = when

    def __getattr__(self, name: str) -> Any:
        if name not in Layout._DERIVED:
            raise AttributeError(name)
        # fan-out threads decode with the same layouts at once (app/fanout.py): one derives,
        # the others wait, and none sees a table half filled
        with _PREPARING:
            try:
                return object.__getattribute__(self, name)  # derived meanwhile by another thread
            except AttributeError:
                self._prepare()
        return object.__getattribute__(self, name)

    def _prepare(self) -> None:
        var = [f for f in self.fields if f.variable]
        if len(var) > 1:
            raise ValueError("a layout holds at most one variable-length field")
        # payload size -> included fields, for every subset of optional fields
        by_size: dict[int, tuple] = {}
        optional = [f for f in self.fields if f.optional]
        for k in range(len(optional) + 1):
            for chosen in combinations(optional, k):
                keep = tuple(f for f in self.fields if not f.optional or f in chosen)
                by_size.setdefault(sum(f.size for f in keep), keep)
        # each attribute set whole, the memos last: a reader without the lock that finds one
        # set finds what it needs complete, and one not yet set sends it to wait above
        self._names = frozenset(f.name for f in self.fields)
        self._required = frozenset(f.name for f in self.fields if not f.optional)
        self._variable = var[0] if var else None
        self._vectors = tuple((f.name, f.count) for f in self.fields
                              if not f.variable and not f.is_text and f.count != 1)
        self._by_size = by_size
        self._plans: dict[tuple, _Plan] = {}
        # memos of the hot paths: payload size -> plan, value names (in order) -> plan
        self._key_plans: dict[tuple, _Plan] = {}
        self._size_plans: dict[int, _Plan | None] = {}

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
        keys: Any = values.keys()
        if None in values.values():
            keys = {k for k, v in values.items() if v is not None}
        if not self._required <= keys <= self._names:
            return False
        for name, count in self._vectors:  # vectors must have this layout's length
            v = values.get(name)
            if v is not None and (not hasattr(v, "__len__") or len(v) != count):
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
        try:
            return self._size_plans[size]
        except KeyError:
            pass
        plan = self._match(size)
        if len(self._size_plans) < 256:  # bounded: variable layouts see many sizes
            self._size_plans[size] = plan
        return plan

    def _match(self, size: int) -> _Plan | None:
        keep = self._by_size.get(size) if self._variable is None else None
        if keep is not None:
            return self._plan(keep)
        if self._variable is not None:
            for fixed_size, keep in self._by_size.items():
                rest = size - fixed_size
                if rest >= 0 and rest % self._variable.element_size == 0:
                    return self._plan(keep, rest // self._variable.element_size)
        return None

    def match_prefix(self, size: int) -> _Plan | None:
        """The plan that decodes the most of a `size`-byte payload from its start, if any.

        What is left after it are trailing bytes this table does not know (a newer firmware
        may append fields: docs/PROTOCOL.md §15.16); None when the payload is shorter than
        every form of the layout.
        """
        best: tuple[Field, ...] | None = None
        best_size, best_count = -1, 0
        element = self._variable.element_size if self._variable is not None else 0
        for fixed_size, keep in self._by_size.items():
            if fixed_size > size:
                continue
            count = (size - fixed_size) // element if element else 0
            covered = fixed_size + count * element
            if covered > best_size:
                best, best_size, best_count = keep, covered, count
        return None if best is None else self._plan(best, best_count)

    def decode(self, payload: bytes | memoryview, offset: int = 0) -> dict[str, Any]:
        size = len(payload) - offset
        plan = self.match(size)
        if plan is None:
            raise CodecError(f"{size} parameter bytes fit none of the sizes {self.describe_sizes()}")
        return plan.unpack(payload, offset)

    def encode(self, values: Mapping[str, Any]) -> bytes:
        if self._variable is None:
            plan = self._key_plans.get(tuple(values))
            # a None value leaves its (optional) field out: the names alone do not pick the plan
            if plan is not None and None not in values.values():
                return plan.pack(values)
        return self._encode(values)

    def _encode(self, values: Mapping[str, Any]) -> bytes:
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
        plan = self._plan(keep, var_count)
        if self._variable is None and None not in values.values():
            self._key_plans[tuple(values)] = plan  # these names always give this plan
        return plan.pack(values)


class PrefixLayout:
    """A layout decoded as far as the data reaches (report frames grow with firmware)."""

    __slots__ = ("fields", "_ends", "_plans", "_by_size")

    def __init__(self, fields: Iterable[Field]):
        self.fields = tuple(fields)
        ends, pos = [], 0
        for f in self.fields:
            pos += f.size
            ends.append(pos)
        self._ends = tuple(ends)
        self._plans: dict[int, tuple[_Plan, dict[str, Any]]] = {}
        self._by_size: dict[int, tuple[_Plan, dict[str, Any]]] = {}

    @property
    def size(self) -> int:
        return self._ends[-1]

    def offset_of(self, name: str) -> int:
        for f, end in zip(self.fields, self._ends):
            if f.name == name:
                return end - f.size
        raise KeyError(name)

    def fields_within(self, size: int) -> int:
        n = 0
        while n < len(self._ends) and self._ends[n] <= size:
            n += 1
        return n

    def _plan_for(self, size: int) -> tuple[_Plan, dict[str, Any]]:
        """(plan of the fields that fit in `size` bytes, their zero values)."""
        entry = self._by_size.get(size)
        if entry is None:
            n = self.fields_within(size)
            entry = self._plans.get(n)
            if entry is None:
                keep = self.fields[:n]
                plan = _Plan(keep, tuple(int(f.count) for f in keep))
                entry = self._plans[n] = (plan, {f.name: zero_value(f) for f in keep})
            if len(self._by_size) < 64:
                self._by_size[size] = entry
        return entry

    def decode(self, data: bytes | memoryview, size: int | None = None) -> dict[str, Any]:
        size = len(data) if size is None else size
        return self._plan_for(size)[0].unpack_from(data, 0)

    def encode(self, values: Mapping[str, Any], size: int) -> bytes:
        """Encode the fields that fit in `size` bytes; absent (or None) values become zeros."""
        plan, zeros = self._plan_for(size)
        if None in values.values():
            values = {k: v for k, v in values.items() if v is not None}
        body = plan.pack({**zeros, **values})
        return body + bytes(size - len(body)) if len(body) < size else body


def zero_value(f: Field) -> Any:
    """The all-zero value of a field (empty for a variable-length one)."""
    if f.is_text:
        return "" if f.type == "str" else b""
    if f.variable:
        return ()
    z = 0.0 if f.type == "fp32" else 0
    return z if f.count == 1 else (z,) * int(f.count)
