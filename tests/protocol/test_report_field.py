"""reports.report_field: one field of a report frame, as decode_report reads it."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from lite6cli.protocol.reports import NORMAL_SIZE, RICH, RICH_SIZE, decode_report, encode_report, report_field

f32 = st.floats(-1e4, 1e4, allow_nan=False, width=32)
six = st.tuples(*[f32] * 6)


@settings(max_examples=100, deadline=None)
@given(six, six, six)
def test_a_field_read_alone_is_the_decoded_field(tcp, world, joints):
    frame = encode_report({"tcp_offset": tcp, "world_offset": world, "angles": (*joints, 0.0)}, "rich")
    rep = decode_report(frame)
    assert report_field(frame, "tcp_offset") == tuple(rep.tcp_offset) == tcp
    assert report_field(frame, "world_offset") == tuple(rep.world_offset) == world


def test_a_frame_too_short_for_the_field_has_none():
    frame = encode_report({}, "rich")
    assert len(frame) == RICH_SIZE
    end = RICH.offset_of("world_offset") + 24
    assert end > NORMAL_SIZE
    assert report_field(frame[:end - 1], "world_offset") is None
    assert report_field(frame[:end], "world_offset") is not None
