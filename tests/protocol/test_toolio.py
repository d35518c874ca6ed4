"""Tool IO and controller GPIO facts (docs/PROTOCOL.md §6.8-6.10, §11), shared by client and simulator."""

from __future__ import annotations

import pytest

from lite6cli.protocol import toolio, units


def test_analog_conversion():
    assert toolio.analog_to_raw(10.0) == 4095
    assert toolio.analog_to_raw(5.0) == 2047
    assert toolio.raw_to_analog(1805, 3.3) == pytest.approx(1.4545, abs=1e-3)


def test_tool_analog_inputs_read_0_to_3_3_volts():
    # the manual's AI1 read: raw 1805 = 1.454 V (docs/PROTOCOL.md §6.8)
    assert toolio.tool_raw_to_volts(1805) == pytest.approx(1.454, abs=1e-3)
    assert toolio.tool_raw_to_volts(toolio.ANALOG_RAW_MAX) == pytest.approx(3.3)
    assert toolio.tool_raw_to_volts(0) == 0.0


def test_controller_analog_round_trips_within_one_step():
    for volts in (0.0, 0.044, 2.5, 7.5, 10.0):
        raw = toolio.analog_to_raw(volts)
        assert 0 <= raw <= toolio.ANALOG_RAW_MAX
        assert toolio.raw_to_analog(raw) == pytest.approx(volts, abs=10 / 4095)


def test_the_argument_ranges_are_the_full_scales():
    assert units.ANALOG_OUT_V.high == 10.0 and units.TOOL_ANALOG_V.high == 3.3


@pytest.mark.parametrize("pin,on,off", [(0, 257, 256), (1, 514, 512), (2, 0x1010, 0x1000),
                                        (3, 0x0404, 0x0400), (4, 0x0808, 0x0800)])
def test_tool_output_words_are_the_documented_values(pin, on, off):
    bit = toolio.TOOL_OUTPUT_BITS[pin]
    assert (toolio.tool_output_word(bit, 1), toolio.tool_output_word(bit, 0)) == (on, off)


def test_timed_tool_outputs_skip_to2():
    # 143/145 number tool outputs 0-3 as TO0, TO1, TO3, TO4 (docs/PROTOCOL.md §6.10)
    bits = toolio.TOOL_OUTPUT_BITS
    assert toolio.TIMED_TOOL_BITS == (bits[0], bits[1], bits[3], bits[4])


def test_gripper_actions_drive_to0_and_to1():
    g = toolio.GRIPPER_OUTPUTS
    assert g["open"] == g["on"] == (1, 0) and g["close"] == g["off"] == (0, 1) and g["stop"] == (0, 0)


def test_pin_counts_of_a_lite6():
    assert (toolio.TOOL_INPUTS, toolio.TOOL_OUTPUTS) == (3, 2)  # TI0, TI1 and the Lite 6's TI2; TO0, TO1
    assert (toolio.CONTROLLER_INPUTS, toolio.CONTROLLER_OUTPUTS, toolio.CONTROLLER_ANALOG_OUTPUTS) == (16, 16, 2)
