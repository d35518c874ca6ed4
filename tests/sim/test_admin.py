"""The admin channel's inputs, hands and timed actions (sim/admin.py), on a manual clock."""

from __future__ import annotations

import math

import pytest

from lite6cli.protocol import toolio
from lite6cli.sim.admin import handle
from lite6cli.sim.tool_io import tool_inputs

from .wire import Wire


def test_digital_and_analog_inputs():
    w = Wire()
    assert handle(w.ctl, {"input": {"io": "controller", "pin": 12, "value": 1}})["ok"]
    assert handle(w.ctl, {"input": {"io": "tool", "pin": 1, "value": 1}})["ok"]
    assert w("cgpio_get_digit")["inputs"] == 1 << 12 and tool_inputs(w.ctl) == 0b10
    handle(w.ctl, {"input": {"io": "controller", "pin": 12, "value": 0}})
    assert w("cgpio_get_digit")["inputs"] == 0
    handle(w.ctl, {"analog": {"io": "controller", "pin": 1, "volts": 7.5}})
    handle(w.ctl, {"analog": {"io": "tool", "pin": 0, "volts": 3.3}})
    assert w.ctl.s.io.analog_in == (0, toolio.analog_to_raw(7.5)) and w.ctl.s.io.tool_analog[0] == 4095


@pytest.mark.parametrize("req", [
    {"input": {"io": "controller", "pin": 16, "value": 1}}, {"input": {"io": "tool", "pin": 3, "value": 1}},
    {"input": {"io": "tool", "pin": 0, "value": 2}}, {"input": {"io": "box", "pin": 0, "value": 1}},
    {"input": {"io": "tool", "pin": True, "value": 1}}, {"analog": {"io": "tool", "pin": 0, "volts": 3.4}},
    {"analog": {"io": "controller", "pin": 2, "volts": 1}}, {"object": 2}, {"object": "yes"},
    {"guide": [0, 0, 0]}, {"object": 1, "input": {"io": "tool", "pin": 0, "value": 1}}, {},
    {"object": 1, "after": -1}, {"object": 1, "after": "soon"}, {"script": []}, {"script": "x"},
])
def test_bad_requests_are_refused(req):
    with pytest.raises((ValueError, TypeError)):
        handle(Wire().ctl, req)


def test_the_object_sensor_reads_only_with_suction_on():
    w = Wire()
    handle(w.ctl, {"object": 1})
    assert tool_inputs(w.ctl) & 1 == 0  # suction off
    w("tgpio_w16b", host_id=9, addr=0x0A15, value=257.0)  # TO0 on: suction
    assert tool_inputs(w.ctl) & 1 == 1
    handle(w.ctl, {"object": 0})
    assert tool_inputs(w.ctl) & 1 == 0


def test_a_timed_input_fires_on_the_simulated_clock():
    w = Wire()
    reply = handle(w.ctl, {"after": 2.0, "input": {"io": "controller", "pin": 2, "value": 1}})
    assert reply["at"] == [pytest.approx(2.0)]
    w.wait(1.99)
    assert w.ctl.s.io.controller_inputs == 0
    w.wait(0.02)
    assert w.ctl.s.io.controller_inputs == 0b100 and w.ctl.scheduled == []


def test_a_script_runs_in_order_and_reports_what_it_could_not_do():
    w = Wire()
    w.wait(10)
    reply = handle(w.ctl, {"script": [
        {"after": 3, "object": 1}, {"after": 1, "input": {"io": "tool", "pin": 1, "value": 1}},
        {"after": 2, "guide": [0.1, 0, 0, 0, 0, 0]},  # not in teach mode then: refused, reported
        {"after": 3, "object": 0},  # same time as the first: in the script's order
    ]})
    assert reply["scheduled"] == 4 and reply["now"] == pytest.approx(10, abs=0.005)
    w.wait(1.5)
    assert tool_inputs(w.ctl) == 0b10 and w.ctl.s.io.object_present == 0
    w.wait(2)
    assert w.ctl.s.io.object_present == 0 and w.ctl.s.joints[0] == 0
    errors = handle(w.ctl, {"status": True})["status"]["schedule_errors"]
    assert len(errors) == 1 and "teach mode" in errors[0] and "12.0" in errors[0]


def test_a_bad_script_item_schedules_nothing():
    w = Wire()
    with pytest.raises(ValueError, match="script item 2"):
        handle(w.ctl, {"script": [{"after": 1, "object": 1}, {"after": 1, "object": 7}]})
    assert w.ctl.scheduled == []


def test_timed_inputs_fire_while_the_arm_moves():
    w = Wire()
    w.ready()
    w.move_joint([40, 0, 0, 0, 0, 0], speed_deg=20)
    handle(w.ctl, {"after": 1.0, "object": 1})
    w.wait(1.1)
    assert w.ctl.s.io.object_present == 1 and w.ctl.current is not None  # still moving


def test_guiding_a_pose_in_the_users_frame():
    w = Wire()
    w("set_world_offset", offset=(0, 0, 100, 0, 0, 0))
    w.ready()
    w("set_mode", mode=2)
    w("set_state", state=0)
    handle(w.ctl, {"guide_pose": [250, 0, 300, math.pi, 0, 0]})
    assert w("get_tcp_pose")["pose"][:3] == pytest.approx([250, 0, 300], abs=1e-3)
    with pytest.raises(ValueError, match="cannot reach"):
        handle(w.ctl, {"guide_pose": [2000, 0, 300, math.pi, 0, 0]})
