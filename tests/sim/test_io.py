"""Tool and controller IO, the Lite 6 gripper and vacuum gripper, timed and positional IO."""

from __future__ import annotations

import math

import pytest

from lite6cli.protocol import decode_report
from lite6cli.sim import tool_io
from lite6cli.sim.admin import set_inputs
from lite6cli.sim.reports import encode as encode_report

from .wire import Wire

TO0_ON, TO0_OFF, TO1_ON, TO1_OFF = 257.0, 256.0, 514.0, 512.0


def tool_write(w: Wire, value: float, sync: int | None = None):
    params = {"host_id": 9, "addr": 0x0A15, "value": value}
    if sync is not None:
        params["sync"] = sync
    return w.raw("tgpio_w16b", params)


def tool_read(w: Wire, addr: int) -> int:
    return w("tgpio_r16b", host_id=9, addr=addr)["value"]


def test_tool_outputs_and_readback():
    w = Wire()
    tool_write(w, TO0_ON)
    assert tool_read(w, 0x0A18) == 0b01
    tool_write(w, TO1_ON)
    assert tool_read(w, 0x0A18) == 0b11
    tool_write(w, TO0_OFF)
    assert tool_read(w, 0x0A18) == 0b10


@pytest.mark.parametrize("first,second,state", [
    (TO0_ON, TO1_OFF, "open"), (TO0_OFF, TO1_ON, "closed"), (TO0_OFF, TO1_OFF, "stopped")])
def test_lite6_gripper_follows_the_two_frames(first, second, state):
    w = Wire()
    tool_write(w, first, sync=1)
    tool_write(w, second, sync=1)
    assert tool_io.gripper_status(w.ctl)["state"] == state


def test_vacuum_senses_a_held_object_on_ti0():
    w = Wire()
    tool_write(w, TO0_ON)
    tool_write(w, TO1_OFF)
    assert tool_read(w, 0x0A14) & 1 == 0  # suction on, nothing under the cup
    set_inputs(w.ctl, {"object_present": 1})
    assert tool_read(w, 0x0A14) & 1 == 1
    assert tool_io.gripper_status(w.ctl)["object_held"]
    tool_write(w, TO0_OFF)
    tool_write(w, TO1_ON)  # release
    assert tool_read(w, 0x0A14) & 1 == 0


TO3_ON, TO3_OFF, TO4_ON, TO4_OFF = 1028.0, 1024.0, 2056.0, 2048.0  # (mask 0x04 / 0x08 << 8) | level


def test_the_contact_pin_vacuum_senses_on_ti3_with_to3_on_and_to4_off():
    # the SDK's hardware_version=2: TO3/TO4 (bits 0x04, 0x08), the sensor on bit 2 of 0x0A14
    w = Wire()
    set_inputs(w.ctl, {"object_present": 1})
    tool_write(w, TO3_ON)
    tool_write(w, TO4_OFF)
    assert tool_read(w, 0x0A18) == 0x04
    assert tool_read(w, 0x0A14) == 0b100  # TI3 reads the object; TI0 does not (TO0/TO1 are off)
    assert tool_read(w, 0x0A12) == 0  # nor does TI2
    tool_write(w, TO4_ON)  # both on: not suction
    assert tool_read(w, 0x0A14) == 0
    tool_write(w, TO3_OFF)  # released
    assert tool_read(w, 0x0A18) == 0x08 and tool_read(w, 0x0A14) == 0
    tool_write(w, TO3_ON)
    tool_write(w, TO4_OFF)
    set_inputs(w.ctl, {"object_present": 0})
    assert tool_read(w, 0x0A14) == 0  # suction on, nothing under the cup


def test_the_contact_pin_vacuum_switches_by_delayed_io_2_and_3():
    w = Wire()
    set_inputs(w.ctl, {"object_present": 1})
    w("delayed_tgpio_set", io=2, level=1, delay=0.0)  # TO3 (143 numbers TO0, TO1, TO3, TO4 as 0-3)
    w("delayed_tgpio_set", io=3, level=0, delay=0.0)
    tool_io.tick(w.ctl)
    assert tool_read(w, 0x0A18) == 0x04 and tool_read(w, 0x0A14) == 0b100


def test_tool_inputs_and_analog_set_by_a_test():
    w = Wire()
    set_inputs(w.ctl, {"tool_inputs": 0b10, "tool_analog": [1805, 100]})
    assert tool_read(w, 0x0A14) == 0b10
    assert tool_read(w, 0x0A17) == 100 and tool_read(w, 0x0A16) == 1805
    with pytest.raises(ValueError):
        set_inputs(w.ctl, {"no_such_input": 1})


def test_synced_tool_output_waits_for_queued_motion():
    w = Wire()
    w.ready()
    w.move_joint([30, 0, 0, 0, 0, 0])
    tool_write(w, TO0_ON, sync=1)
    assert tool_read(w, 0x0A18) == 0  # queued behind the move
    w.settle()
    assert tool_read(w, 0x0A18) == 1
    tool_write(w, TO1_ON, sync=0)
    assert tool_read(w, 0x0A18) == 0b11  # immediate


def test_controller_digital_outputs_and_inputs():
    w = Wire()
    w("cgpio_set_digit", word_0_7=(0x0100 << 3) | (1 << 3))  # CO3 high
    w("cgpio_set_digit", word_0_7=0, word_8_15=(0x0100 << 1) | (1 << 1))  # DO1 high
    st = w("cgpio_get_state")
    assert st["do_config_state"] == (1 << 3) | (1 << 9)
    w("cgpio_set_digit", word_0_7=0x0100 << 3)  # CO3 low
    assert w("cgpio_get_state")["do_config_state"] == 1 << 9
    set_inputs(w.ctl, {"controller_inputs": 0b101})
    assert w("cgpio_get_digit")["inputs"] == 0b101
    rep = decode_report(encode_report(w.ctl, "rich"))
    assert rep.di_configurable == 0b101 and rep.do_configurable == 1 << 9


def test_controller_analog_and_function_config():
    w = Wire()
    w("cgpio_set_analog1", raw=2047)
    w("cgpio_set_analog2", raw=4095)
    set_inputs(w.ctl, {"analog_in": [18, 21]})
    assert w("cgpio_get_analog1")["raw"] == 18 and w("cgpio_get_analog2")["raw"] == 21
    w("cgpio_set_in_fun", io=2, function=1)
    w("cgpio_set_out_fun", io=3, function=11)
    st = w("cgpio_get_state")
    assert st["analog_out"] == (2047, 4095) and st["analog_in"] == (18, 21)
    assert st["input_func_config_ci"][2] == 1 and st["output_func_config_co"][3] == 11
    assert w.state_byte("cgpio_set_in_fun", io=2, function=99) & 0x20  # not a function


def test_delayed_output_fires_on_time():
    w = Wire()
    w("delayed_cgpio_set", io=4, level=1, delay=1.5)
    w.wait(1.4)
    assert not w.ctl.s.io.controller_outputs & (1 << 4)
    w.wait(0.2)
    assert w.ctl.s.io.controller_outputs & (1 << 4)
    w("delayed_tgpio_set", io=1, level=1, delay=0.5)
    w.wait(0.6)
    assert tool_read(w, 0x0A18) & 0b10


def test_position_triggered_output_fires_when_passing():
    w = Wire.at_work_pose()
    x, y, z, *rpy = w.pose()
    w("position_cgpio_set", io=0, level=1, xyz=(x + 50, y, z), tolerance_radius=2.0)
    w("position_tgpio_set", io=0, level=1, xyz=(x + 200, y, z), tolerance_radius=2.0)  # never reached
    w.move_line((x + 100, y, z, *(math.degrees(v) for v in rpy)))
    w.wait(0.3)
    assert not w.ctl.s.io.controller_outputs & 1
    w.settle()
    assert w.ctl.s.io.controller_outputs & 1
    assert not w.ctl.s.io.tool_outputs & 1


def test_position_triggers_queued_behind_motion_are_armed_in_turn():
    # a program queueing one trigger per cycle sends more than C36's 36 before the arm gets to
    # the first: they are armed as the queue reaches them, so no error, and each fires
    w = Wire.at_work_pose()
    x, y, z, *rpy = w.pose()
    deg = [math.degrees(v) for v in rpy]
    for _ in range(40):
        w.move_line((x + 40, y, z, *deg))
        w("position_cgpio_set", io=1, level=1, xyz=(x + 20, y, z), tolerance_radius=3.0)
        w("cgpio_set_digit", word_0_7=0x0100 << 1)  # CO1 low again
        w.move_line((x, y, z, *deg))
    assert w("get_error")["error_code"] == 0
    assert len(w.ctl.pending_io) <= 1  # armed one at a time
    w.settle()
    assert w("get_error")["error_code"] == 0 and not w.ctl.pending_io


def test_too_many_pending_io_is_error_36():
    w = Wire()
    for _ in range(36):
        w("delayed_cgpio_set", io=0, level=1, delay=100)
    assert w.state_byte("delayed_cgpio_set", io=0, level=1, delay=100) & 0x40
    assert w("get_error")["error_code"] == 36


def test_outputs_reset_on_stop_when_configured():
    w = Wire()
    w("set_io_stop_reset", io_type=0, on=1)
    w("cgpio_set_digit", word_0_7=(0x0100 << 2) | (1 << 2))
    tool_write(w, TO0_ON)
    w("set_state", state=4)
    assert w.ctl.s.io.controller_outputs == 0
    assert tool_read(w, 0x0A18) == 1  # tool IO not configured to reset
