"""Tool IO and controller GPIO facts: host id, word addresses, bit layout, pin counts, analog scaling.

Declared once for both sides of the wire: the client builds its frames from
these and the simulator answers them with the same numbers
(docs/PROTOCOL.md §6.8 tool IO, §6.9 controller GPIO, §6.10 delayed and
position-triggered IO, §11 the Lite 6 grippers).
"""

from __future__ import annotations

# -- tool (end-effector) IO: registers 127-130 address words on host 9 (§6.8) ---------------------
TOOL_HOST = 9  # the tool IO / RS-485 board; 11 is the control box's RS-485
TOOL_OUT_ADDR = 0x0A15  # digital outputs, written as (mask << 8) | levels
TOOL_IN_ADDR = 0x0A14  # digital inputs: bit 0 TI0, bit 1 TI1 (bits 2, 3: TI3, TI4 of other arms)
TOOL_IN2_ADDR = 0x0A12  # TI2 on bit 0 (Lite 6 and 850)
TOOL_OUT_READBACK_ADDR = 0x0A18  # the output levels, same bits as 0x0A15
TOOL_AI_ADDRS = (0x0A16, 0x0A17)  # AI0, AI1
TOOL_BAUD_WRITE_ADDR, TOOL_BAUD_READ_ADDR = 0x1A0B, 0x0A0B  # tool RS-485 baud index (modbus_rtu.BAUD_RATES)
TOOL_REBOOT_ADDR = 0x0607  # write 1: the end board's soft reboot, after a new baud rate
# the control box's RS-485: the same two baud words on its own host id, and no reboot after a write
BOX_HOST = 11
BOX_COMM_ERROR = 111  # the controller's error when a control-box RS-485 device does not answer (100 + host)
# firmware version words (major, minor, patch) of a board: the tool board on host 9, the base board
# on host 10 (both via 128), each joint's servo by its id (via 102); a word of 1000 or more is no number
VERSION_ADDRS = (0x0801, 0x0802, 0x0803)
# a joint servo's 16-bit register holding its harmonic (reducer) type: the SDK's get_harmonic_type
HARMONIC_TYPE_ADDR = 0x081F
BASE_BOARD_HOST = 10
VERSION_WORD_MAX = 1000
# bit of each tool output TO0..TO4 in the 0x0A15 and 0x0A18 words
TOOL_OUTPUT_BITS = (0x01, 0x02, 0x10, 0x04, 0x08)
# delayed and position-triggered tool IO (143, 145) number outputs 0-3 as TO0, TO1, TO3, TO4 (§6.10)
TIMED_TOOL_BITS = (0x01, 0x02, 0x04, 0x08)

# -- pin counts of a Lite 6 (inputs and outputs are numbered alike) --------------------------------
TOOL_INPUTS = 3  # TI0, TI1 (at 0x0A14) and TI2 (at 0x0A12, a Lite 6 and 850 input)
TOOL_OUTPUTS = 2  # TO0, TO1
CONTROLLER_INPUTS = 16  # 0-7 CI0-CI7, 8-15 DI0-DI7 (§6.9)
CONTROLLER_OUTPUTS = 16  # 0-7 CO0-CO7, 8-15 DO0-DO7
CONTROLLER_ANALOG_OUTPUTS = 2  # AO0, AO1
CONTROLLER_ANALOG_INPUTS = 2  # AI0, AI1 (cgpio_get_analog1/2)
TOOL_ANALOG_INPUTS = 2  # AI0, AI1 on the end effector (§6.8)

# -- the Lite 6 gripper and vacuum gripper: (TO0, TO1) levels for each action (§11) ---------------
GRIPPER_OUTPUTS = {"open": (1, 0), "close": (0, 1), "stop": (0, 0), "on": (1, 0), "off": (0, 1)}
# the vacuum gripper by hardware version (the SDK's hardware_version): 1 plugged in, on TO0/TO1 with
# its object sensor on TI0; 2 on the contact pins, TO3/TO4 with the sensor on TI3 (bit 2 of 0x0A14).
# Outputs and input in the SDK's numbering (TO0, TO1, TI2, TO3/TI3, TO4/TI4 = 0-4); the outputs
# take GRIPPER_OUTPUTS' levels for "on"/"off", written in this order
VACUUM_OUTPUTS: dict[int, tuple[int, int]] = {1: (0, 1), 2: (3, 4)}
VACUUM_SENSOR: dict[int, int] = {1: 0, 2: 3}
VACUUM_VERSIONS = tuple(VACUUM_OUTPUTS)


def timed_tool_index(pin: int) -> int:
    """A tool output (0-4, TO2 aside) as delayed and position-triggered IO number it: 0-3 (§6.10)."""
    return pin if pin < 2 else pin - 1


def tool_input_bit(pin: int) -> int:
    """The bit of tool input TI0, TI1, TI3 or TI4 (0, 1, 3, 4) in the 0x0A14 word (TI2 has 0x0A12)."""
    return 1 << (pin if pin < 2 else pin - 1)

# -- analog values: 12-bit raw words ----------------------------------------------------------------
ANALOG_RAW_MAX = 4095
CONTROLLER_ANALOG_FULL_SCALE = 10.0  # V at raw 4095, controller AI and AO (§6.9)
TOOL_ANALOG_FULL_SCALE = 3.3  # V at raw 4095, tool AI0/AI1 (§6.8)


def tool_output_word(bit: int, level: int) -> int:
    """The 0x0A15 value that sets the output on `bit` to `level` and leaves the others alone."""
    return (bit << 8) | (bit if level else 0)


def controller_output_words(io: int, level: int) -> dict[str, int]:
    """CGPIO_SET_DIGIT's words that set controller output `io` (0-15) to `level`, the others alone:
    (mask << 8) | levels in the first word for 0-7, in a second one (the first 0) for 8-15 (§6.9)."""
    word = (0x0100 << (io % 8)) | ((1 if level else 0) << (io % 8))
    return {"word_0_7": word} if io < 8 else {"word_0_7": 0, "word_8_15": word}


def analog_to_raw(volts: float, full_scale: float = CONTROLLER_ANALOG_FULL_SCALE) -> int:
    """Volts -> the 12-bit raw value (controller GPIO by default: 0-4095 = 0-10 V)."""
    return int(volts / full_scale * ANALOG_RAW_MAX)


def raw_to_analog(raw: int, full_scale: float = CONTROLLER_ANALOG_FULL_SCALE) -> float:
    """The 12-bit raw value -> volts (controller GPIO by default: 0-4095 = 0-10 V)."""
    return raw * full_scale / ANALOG_RAW_MAX


def tool_raw_to_volts(raw: int) -> float:
    """A tool analog input's raw value -> volts (0-4095 = 0-3.3 V)."""
    return raw_to_analog(raw, TOOL_ANALOG_FULL_SCALE)
