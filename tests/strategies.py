"""Hypothesis strategies that produce valid values for any layout of the register table."""

from __future__ import annotations

import string

from hypothesis import strategies as st

from lite6cli.protocol.fields import Field, Layout

_INT_BOUNDS = {
    "u8": (0, 0xFF), "i8": (-0x80, 0x7F), "u16": (0, 0xFFFF), "i16": (-0x8000, 0x7FFF),
    "u32": (0, 0xFFFFFFFF), "i32": (-0x80000000, 0x7FFFFFFF), "u64": (0, 2**64 - 1),
}
FP32 = st.floats(width=32, allow_nan=False)
ASCII = string.ascii_letters + string.digits + ",._-"


def element(f: Field) -> st.SearchStrategy:
    if f.type == "fp32":
        return FP32
    lo, hi = _INT_BOUNDS[f.type]
    return st.integers(lo, hi)


def value(f: Field) -> st.SearchStrategy:
    if f.type == "str":
        return st.text(ASCII, min_size=0, max_size=80 if f.variable else int(f.count))
    if f.type == "bytes":
        return st.binary(min_size=0, max_size=64) if f.variable else st.binary(min_size=f.size, max_size=f.size)
    if f.variable:  # a variable vector has at least one element (none would be another layout)
        return st.lists(element(f), min_size=1, max_size=12).map(tuple)
    if f.count == 1:
        return element(f)
    return st.tuples(*[element(f)] * int(f.count))


@st.composite
def layout_values(draw, layout: Layout) -> dict:
    """Values for the required fields and a leading run of the optional ones."""
    optional = [f for f in layout.fields if f.optional]
    n_opt = draw(st.integers(0, len(optional)))
    chosen = set(f.name for f in optional[:n_opt])
    return {f.name: draw(value(f)) for f in layout.fields if not f.optional or f.name in chosen}
