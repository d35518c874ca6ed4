"""One rule for the length of every register's reply (docs/PROTOCOL.md §15.16): the known
fields are read, bytes after them are trailing and ignored, a shorter reply is a clear error."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from lite6cli.protocol import REGISTERS, CodecError, decode_response
from lite6cli.protocol.frame import encode_response_payload

from ..strategies import value


def _full_sizes(reg) -> list[int]:
    """Sizes of each response layout with every optional field (a variable field empty)."""
    return [sum(f.size for f in lay.fields) for lay in reg.response_layouts]


def _gap(reg, index: int) -> int | None:
    """Trailing bytes that keep layout `index` the one using the most of the reply (None: any)."""
    mine = _full_sizes(reg)[index]
    larger = [s for s in _full_sizes(reg) if s > mine]
    if reg.response_layouts[index].fixed and any(not lay.fixed for lay in reg.response_layouts):
        return None if reg.reply_layout(index) is not None else 1  # decoded with the paired layout
    return min(larger) - mine if larger else None


CASES = [
    pytest.param(reg, i, id=f"{reg.number}-{reg.name}{'-' + str(i) if i else ''}")
    for reg in REGISTERS for i, _ in enumerate(reg.response_layouts)
    if _gap(reg, i) != 1
]


def _frame(reg, payload: bytes) -> bytes:
    return encode_response_payload(reg.number, payload, tid=7, protocol=3)


def _same_prefix(got, want) -> bool:
    """A variable field takes what the frame leaves: trailing bytes extend it."""
    if isinstance(want, (str, bytes, tuple)):
        return got[: len(want)] == want
    return got == want


@pytest.mark.parametrize("reg,index", CASES)
@settings(max_examples=8, suppress_health_check=[HealthCheck.too_slow], deadline=None)
@given(data=st.data())
def test_trailing_bytes_leave_the_known_fields_as_they_were(reg, index, data):
    layout = reg.response_layouts[index]
    values = {f.name: data.draw(value(f)) for f in layout.fields}  # every optional field too
    payload = layout.encode(values)
    pair = reg.reply_layout(index)
    exact = decode_response(_frame(reg, payload), pair)
    gap = _gap(reg, index)
    extra = data.draw(st.binary(min_size=1, max_size=min(64, gap - 1) if gap else 64))
    rsp = decode_response(_frame(reg, payload + extra), pair)
    assert set(rsp.params) == set(exact.params)
    if layout.fixed:
        assert rsp.params == exact.params
        assert rsp.trailing == extra and rsp.used == len(payload)
    else:  # the variable field takes whole elements of what follows; the rest is trailing
        for name, want in exact.params.items():
            assert _same_prefix(rsp.params[name], want), name
        element = next(f for f in layout.fields if f.variable).element_size
        assert len(rsp.trailing) == len(extra) % element


def test_get_joint_pos_reads_its_joints_when_a_firmware_appends_a_float():
    # without `num` the reply is the 7 joints; the variable form answers a request with `num`
    reg = next(r for r in REGISTERS if r.name == "get_joint_pos")
    payload = reg.response.encode({"joints": (0.5,) * 7}) + bytes(4)
    rsp = decode_response(_frame(reg, payload), reg.reply_layout(0))
    assert rsp.params == {"joints": (0.5,) * 7} and rsp.trailing == bytes(4)
    assert set(decode_response(_frame(reg, payload), reg.reply_layout(1)).params) == {"values"}


SHORT = [pytest.param(reg, id=f"{reg.number}-{reg.name}")
         for reg in REGISTERS if min(lay.sizes[0] for lay in reg.response_layouts) > 0]


@pytest.mark.parametrize("reg", SHORT)
def test_a_reply_shorter_than_every_layout_is_a_clear_error(reg):
    short = min(lay.sizes[0] for lay in reg.response_layouts) - 1
    with pytest.raises(CodecError) as err:
        decode_response(_frame(reg, bytes(short)))
    assert f"a reply of {short} parameter bytes is shorter" in str(err.value)
    assert reg.name in str(err.value)


def test_every_register_is_covered():
    covered = {p.values[0].number for p in CASES}
    assert covered == {r.number for r in REGISTERS}
    assert len(SHORT) > 50  # most registers answer with fields
