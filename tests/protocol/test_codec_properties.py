"""Property tests of the codec: round trips, stream splitting, hostile bytes."""

from __future__ import annotations

import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from lite6cli.protocol import (
    REGISTERS,
    CodecError,
    FrameSplitter,
    ReportSplitter,
    TruncatedFrame,
    decode_report,
    decode_request,
    decode_response,
    encode_request,
    encode_response,
)
from lite6cli.protocol.describe import describe_bytes
from lite6cli.protocol.reports import DEVELOP, RICH, STREAM_SIZES, encode_report

from ..strategies import FP32, layout_values, value

LAYOUTS = [
    pytest.param(reg, direction, i, id=f"{reg.number}-{reg.name}-{direction}{i or ''}")
    for reg in REGISTERS
    for direction in ("request", "response")
    for i, _ in enumerate(reg.layouts(direction))
]


def same(a, b) -> bool:
    if isinstance(a, (tuple, list)):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, float):
        return a == b and math.copysign(1, a) == math.copysign(1, b)
    return a == b


@pytest.mark.parametrize("reg,direction,variant", LAYOUTS)
@settings(max_examples=25, suppress_health_check=[HealthCheck.too_slow], deadline=None)
@given(data=st.data(), tid=st.integers(0, 0xFFFF), protocol=st.sampled_from([2, 3]))
def test_encode_then_decode_is_identity(reg, direction, variant, data, tid, protocol):
    layout = reg.layouts(direction)[variant]
    values = data.draw(layout_values(layout))
    if direction == "request":
        frame = encode_request(reg, values, tid=tid, protocol=protocol, variant=variant)
        msg = decode_request(frame)
    else:
        state = data.draw(st.integers(0, 255))
        frame = encode_response(reg, values, tid=tid, protocol=protocol, state=state, variant=variant)
        msg = decode_response(frame)
        assert msg.state == state
    assert (msg.tid, msg.protocol, msg.register) == (tid, protocol, reg.number)
    decoded_layout = reg.layout_for_size(direction, len(msg.payload))
    if decoded_layout is layout:
        assert set(msg.params) == set(values)
        for name, v in values.items():
            assert same(msg.params[name], v), name
    else:
        # a variant with the same size as another layout: the bytes still round-trip
        other = reg.layouts(direction).index(decoded_layout)
        encode = encode_request if direction == "request" else encode_response
        kw = {} if direction == "request" else {"state": msg.state}
        assert encode(reg, msg.params, tid=tid, protocol=protocol, variant=other, **kw) == frame


def _request_frames():
    reg = st.sampled_from(REGISTERS)
    return st.lists(reg.flatmap(lambda r: layout_values(r.request).map(
        lambda v, r=r: encode_request(r, v, tid=1, protocol=3))), min_size=1, max_size=8)


@settings(max_examples=200, deadline=None)
@given(frames=_request_frames(), data=st.data())
def test_splitter_gives_the_same_frames_for_any_split(frames, data):
    stream = b"".join(frames)
    cuts = sorted(data.draw(st.lists(st.integers(0, len(stream)), max_size=20)))
    pieces = [stream[a:b] for a, b in zip([0] + cuts, cuts + [len(stream)])]
    splitter = FrameSplitter()
    out = []
    for piece in pieces:
        out.extend(splitter.feed(piece))
    assert out == frames
    assert splitter.pending == 0


@settings(max_examples=300, deadline=None)  # a deadline measures the machine
@given(st.binary(max_size=700))
def test_random_bytes_raise_only_codec_errors(data):
    for decode in (decode_request, decode_response, decode_report, describe_bytes):
        try:
            decode(data)
        except CodecError:
            pass
    splitter = FrameSplitter()
    try:
        splitter.feed(data)
    except CodecError:
        pass
    try:
        ReportSplitter().feed(data)
    except CodecError:
        pass


@settings(max_examples=200, deadline=None)  # a deadline measures the machine
@given(frames=_request_frames(), data=st.data())
def test_truncated_frames_raise_truncated(frames, data):
    frame = frames[0]
    cut = data.draw(st.integers(0, len(frame) - 1))
    with pytest.raises(TruncatedFrame):
        decode_request(frame[:cut])
    with pytest.raises(TruncatedFrame):
        describe_bytes(frame[:cut])
    assert FrameSplitter().feed(frame[:cut]) == []


def _report_values(layout, skip=("size", "state_mode")):
    return st.fixed_dictionaries({f.name: value(f) for f in layout.fields if f.name not in skip})


@pytest.mark.parametrize("stream", ["develop", "normal", "rich"])
@settings(max_examples=40, deadline=None)
@given(data=st.data(), state=st.integers(0, 15), mode=st.integers(0, 15))
def test_report_round_trip(stream, data, state, mode):
    layout = DEVELOP if stream == "develop" else RICH
    size = STREAM_SIZES[stream]
    values = data.draw(_report_values(layout))
    frame = encode_report({**values, "state": state, "mode": mode}, stream)
    assert len(frame) == size and int.from_bytes(frame[:4], "big") == size
    rep = decode_report(frame)
    assert (rep.stream, rep.state, rep.mode, rep.size) == (stream, state, mode, size)
    for name, v in values.items():
        got = getattr(rep, name)
        if layout.offset_of(name) < size:
            assert same(got, v), name
        else:
            assert got is None, name


@settings(max_examples=100, deadline=None)
@given(n=st.integers(1, 6), data=st.data())
def test_report_splitter_any_split(n, data):
    frames = [encode_report({"state": i % 6, "pose": (float(i),) * 6}, "rich") for i in range(n)]
    stream = b"".join(frames)
    cuts = sorted(data.draw(st.lists(st.integers(0, len(stream)), max_size=10)))
    splitter = ReportSplitter()
    out = []
    for a, b in zip([0] + cuts, cuts + [len(stream)]):
        out.extend(splitter.feed(stream[a:b]))
    assert out == frames


@given(FP32)
def test_fp32_values_survive_a_move_frame(x):
    frame = encode_request(21, {"pose": (x, 0, 0, 0, 0, 0), "speed": 1, "acc": 1, "mvtime": 0,
                                "radius": -1, "coord": 0, "is_axis_angle": 0, "only_check_type": 0})
    assert same(decode_request(frame).params["pose"][0], x)


def test_an_optional_field_given_as_none_is_left_out_after_it_was_given():
    # the plan memo must not reuse the layout that included the field
    with_duration = encode_request(81, {"joint_speeds": (0.1,) * 7, "sync": 1, "duration": 1.0})
    without = encode_request(81, {"joint_speeds": (0.1,) * 7, "sync": 1, "duration": None})
    assert len(with_duration) == len(without) + 4
    assert decode_request(without).params == {"joint_speeds": decode_request(with_duration).params["joint_speeds"],
                                              "sync": 1}
