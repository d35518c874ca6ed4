"""Every register of the table has a handler, and any valid request gets a valid reply."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from lite6cli.protocol import REGISTERS, decode_response, encode_request
from lite6cli.sim.clock import ManualClock
from lite6cli.sim.dispatch import HANDLERS
from lite6cli.sim.model import Controller
from lite6cli.sim.wire import handle_frame

from ..strategies import layout_values


def test_every_register_has_a_handler():
    missing = [f"{r.number} {r.name}" for r in REGISTERS if r.number not in HANDLERS]
    assert missing == []


@pytest.mark.parametrize("reg", REGISTERS, ids=lambda r: f"{r.number}-{r.name}")
@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_any_valid_request_gets_a_decodable_reply(reg, data):
    ctl = Controller(clock=ManualClock())
    # half the time from a ready arm, so motion handlers run their accepting paths too
    if data.draw(st.booleans()):
        for frame in (encode_request(11, {"servo_id": 8, "enable": 1}),
                      encode_request(19, {"mode": data.draw(st.sampled_from([0, 1, 4, 5, 6, 7]))}),
                      encode_request(12, {"state": 0})):
            handle_frame(ctl, frame)
    variant = data.draw(st.integers(0, len(reg.request_layouts) - 1))
    params = data.draw(layout_values(reg.request_layouts[variant]))
    frame = encode_request(reg, params, tid=77, protocol=3, variant=variant)
    reply = handle_frame(ctl, frame)
    rsp = decode_response(reply)
    assert (rsp.tid, rsp.protocol, rsp.register) == (77, 3, reg.number)
    ctl.clock.advance(0.5)
    ctl.advance()  # whatever was queued runs without raising


@pytest.mark.parametrize("tool, relative", [(1, 0), (0, 1)])
def test_an_infinite_servo_offset_is_no_ik_solution_and_no_numpy_warning(tool, relative):
    """+inf (on the wire, "keep this axis") in a servo offset is refused like any unreachable target."""
    import warnings

    ctl = Controller(clock=ManualClock())
    for frame in (encode_request(11, {"servo_id": 8, "enable": 1}), encode_request(19, {"mode": 1}),
                  encode_request(12, {"state": 0})):
        handle_frame(ctl, frame)
    frame = encode_request(93, {"pose_aa": (float("inf"), 0.0, 0.0, 0.0, 0.0, 0.0), "speed": 0, "acc": 0,
                                "tool_coord": tool, "relative": relative})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rsp = decode_response(handle_frame(ctl, frame))
    assert rsp.has_error and ctl.s.error_code == 21
