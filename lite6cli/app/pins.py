"""The digital pin numbers a user may name, per IO group (the command line and recipes share them).

Plain `range`s from the protocol's pin counts (protocol/toolio.py), no Click: cli/commands/gpio.py
wraps them in click.IntRange, recipes check against them directly.
"""

from __future__ import annotations

from ..protocol import toolio

TOOL_PINS = range(toolio.TOOL_OUTPUTS)  # TO0/TO1 (and TI0/TI1) on the end effector
CONTROLLER_PINS = range(toolio.CONTROLLER_OUTPUTS)  # CO0-7/DO0-7 (and CI0-7/DI0-7) in the control box
TOOL_INPUT_PINS = range(toolio.TOOL_INPUTS)
CONTROLLER_INPUT_PINS = range(toolio.CONTROLLER_INPUTS)
# what a controller input does and what an output signals (CGPIO_SET_IN_FUN / _OUT_FUN's codes)
IN_FUNCTIONS = {"general": 0, "estop": 1, "protection-reset": 2, "offline-task": 11, "teach": 12,
                "reduced": 13, "enable": 14}
OUT_FUNCTIONS = {"general": 0, "estop": 1, "in-motion": 2, "has-error": 11, "has-warning": 12,
                 "in-collision": 13, "in-teach": 14, "offline-task": 15, "in-reduced": 16, "enabled": 17,
                 "estop-pressed": 18}


def pin_range(io: str, inputs: bool = False) -> range:
    """The pins of `io` ("tool" or "controller"), its inputs' with `inputs`."""
    if io == "tool":
        return TOOL_INPUT_PINS if inputs else TOOL_PINS
    return CONTROLLER_INPUT_PINS if inputs else CONTROLLER_PINS


def function_name(table: dict[str, int], code: int) -> str:
    """An IO function's name from its code (one the table does not know: "function N")."""
    return next((k for k, v in table.items() if v == code), f"function {code}")


def pin_bits(word: int, count: int = toolio.CONTROLLER_OUTPUTS) -> str:
    """Pin 0 first, as `gpio controller get` and `monitor` both show IO words."""
    return "".join(str((word >> i) & 1) for i in range(count))
