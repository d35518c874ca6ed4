"""The digital pin numbers a user may name, per IO group (the command line and recipes share them).

Plain `range`s, no Click: cli/commands/gpio.py wraps them in click.IntRange, recipes check
against them directly.
"""

from __future__ import annotations

TOOL_PINS = range(0, 2)  # TI0/TI1 and TO0/TO1 on the end effector
CONTROLLER_PINS = range(0, 16)  # CI0-7/DI0-7 and CO0-7/DO0-7 in the control box


def pin_range(io: str) -> range:
    """The pins of `io` ("tool" or "controller")."""
    return TOOL_PINS if io == "tool" else CONTROLLER_PINS
