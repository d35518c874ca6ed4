"""Tool and controller IO, the Lite 6 gripper and vacuum gripper, timed and positional IO.

The Lite 6 gripper and vacuum gripper are driven only by the tool outputs
TO0/TO1 (docs/PROTOCOL.md §11): TO0=1,TO1=0 opens the gripper / turns suction on,
TO0=0,TO1=1 closes it / releases, both 0 stops. With suction on and an object
under the cup (`object_present`, set by a test or `lite6 sim fault`), the
vacuum sensor on TI0 reads 1. The vacuum gripper on the contact pins (the SDK's
hardware_version=2) is driven by TO3/TO4 the same way, and its sensor is TI3 (bit 2 of 0x0A14).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ..protocol import toolio
from .dispatch import Fault

if TYPE_CHECKING:
    from .model import Controller

MAX_PENDING = 36


@dataclass
class PendingIO:
    """A delayed or position-triggered output waiting to fire."""

    kind: str  # "cgpio" | "tgpio" | "analog"
    io: int
    value: int
    fire_at: float = -1.0  # simulated time, for delayed IO
    xyz: tuple[float, float, float] | None = None  # for position-triggered IO
    radius: float = 0.0
    origin: Any = None  # who sent it (a position trigger answers with a type-4 feedback when it fires)
    register: int = 0


def add_pending(ctl: Controller, item: PendingIO) -> None:
    if len(ctl.pending_io) >= MAX_PENDING:
        raise Fault(36, "too many delayed / position-triggered IO commands pending")
    ctl.pending_io.append(item)


def write_tool_word(ctl: Controller, value: int) -> None:
    """Apply a 0x0A15 write: high byte = which outputs, low byte = their levels."""
    mask, level = (value >> 8) & 0xFF, value & 0xFF
    io = ctl.s.io
    io.tool_outputs = (io.tool_outputs & ~mask) | (level & mask)
    ctl.changed()


def set_tool_output(ctl: Controller, bit: int, level: int) -> None:
    write_tool_word(ctl, toolio.tool_output_word(bit, level))


def tool_inputs(ctl: Controller) -> int:
    """Tool input word as read at 0x0A14: the levels a test set, plus the vacuum sensor on TI0."""
    io = ctl.s.io
    word = io.tool_inputs
    if io.gripper == "open" and io.object_present:
        word |= 0x01
    return word


def contact_vacuum_sensor(ctl: Controller) -> int:
    """The contact-pin vacuum gripper's sensor bit in the 0x0A14 word: set with TO3 on, TO4 off
    (suction on) and an object under the cup, else 0 (toolio.VACUUM_OUTPUTS[2], VACUUM_SENSOR[2])."""
    io = ctl.s.io
    levels = tuple(1 if io.tool_outputs & toolio.TOOL_OUTPUT_BITS[p] else 0 for p in toolio.VACUUM_OUTPUTS[2])
    held = levels == toolio.GRIPPER_OUTPUTS["on"] and io.object_present
    return toolio.tool_input_bit(toolio.VACUUM_SENSOR[2]) if held else 0


def gripper_status(ctl: Controller) -> dict[str, object]:
    io = ctl.s.io
    held = bool(io.object_present) and io.gripper in ("open", "closed")
    return {"state": io.gripper, "object_held": held, "suction_sensor": tool_inputs(ctl) & 1}


def write_controller_output(ctl: Controller, io_index: int, level: int) -> None:
    bit = 1 << io_index
    out = ctl.s.io.controller_outputs
    ctl.s.io.controller_outputs = (out | bit) if level else (out & ~bit)
    ctl.changed()


def set_analog_out(ctl: Controller, channel: int, raw: int) -> None:
    ao = list(ctl.s.io.analog_out)
    ao[channel] = raw
    ctl.s.io.analog_out = tuple(ao)
    ctl.changed()


def _fire(ctl: Controller, item: PendingIO) -> None:
    if item.kind == "cgpio":
        write_controller_output(ctl, item.io, item.value)
    elif item.kind == "analog":
        set_analog_out(ctl, item.io, item.value)
    else:
        set_tool_output(ctl, toolio.TIMED_TOOL_BITS[item.io], item.value)


def tick(ctl: Controller) -> None:
    """Fire delayed IO whose time has come."""
    if not ctl.pending_io:
        return
    due = [p for p in ctl.pending_io if 0 <= p.fire_at <= ctl.now + 1e-9]
    for item in due:
        ctl.pending_io.remove(item)
        _fire(ctl, item)


def on_motion(ctl: Controller) -> None:
    """Fire position-triggered IO when the TCP passes within its radius."""
    triggers = [p for p in ctl.pending_io if p.xyz is not None]
    if not triggers:
        return
    x, y, z = ctl.tcp_pose()[:3]
    for item in triggers:
        if math.dist((x, y, z), item.xyz) <= item.radius:
            ctl.pending_io.remove(item)
            _fire(ctl, item)
            _triggered(ctl, item)


def _triggered(ctl: Controller, item: PendingIO) -> None:
    """The "non-motion task triggered" feedback (type 4) to the trigger's sender."""
    from . import motion

    task = motion.Task(item.origin)
    task.register = item.register
    ctl.feedback(task, motion.NON_MOTION_TRIGGERED, 0)


def on_stop(ctl: Controller) -> None:
    """Entering STOP: drop positional triggers; reset outputs where configured (146)."""
    ctl.pending_io = [p for p in ctl.pending_io if p.xyz is None]
    io = ctl.s.io
    if io.cgpio_reset_on_stop and io.controller_outputs:
        io.controller_outputs = 0
        ctl.changed()
    if io.tgpio_reset_on_stop and io.tool_outputs:
        io.tool_outputs = 0
        ctl.changed()
