"""What a condition may read from the arm: the functions in expr.READS, answered over the protocol.

Digital levels are 0/1, analog inputs volts, `pose(1..6)` x y z (mm) and
roll pitch yaw, `joint(1..6)` in the recipe's angle unit, the codes as the
controller reports them. Each read is one request, made when the condition
is evaluated (the queue is empty then).
"""

from __future__ import annotations

from collections.abc import Callable

from ..app import values as A
from ..app.pins import pin_range
from ..client.arm import Arm
from ..protocol import toolio
from ..protocol.units import JOINT_LIMITS_DEG
from .expr import ExprError, Number

JOINTS = len(JOINT_LIMITS_DEG)  # pose() has as many values: x y z roll pitch yaw


def arg_range(name: str) -> range | None:
    """The numbers a read takes as its argument, or None for a read without one. The one table
    validation (recipe/control.py) and the run share, from the protocol's pin and joint counts."""
    if name in ("controller_input", "tool_input", "controller_output", "tool_output"):
        io, what = name.split("_")
        return pin_range(io, what == "input")
    if name == "analog_input":
        return range(toolio.CONTROLLER_ANALOG_INPUTS)
    if name == "tool_analog":
        return range(toolio.TOOL_ANALOG_INPUTS)
    if name in ("pose", "joint"):
        return range(1, JOINTS + 1)
    return None


class ArmReads:
    def __init__(self, arm: Callable[[], Arm], units: A.Units = A.DEGREES):
        self.arm, self.units = arm, units

    def __call__(self, name: str, args: list, offset: int) -> Number:
        arm = self.arm()
        if name in ("controller_input", "tool_input", "controller_output", "tool_output"):
            io, what = name.split("_")
            n = self._index(args[0], arg_range(name), name, offset)
            if what == "input":
                return arm.digital_input(io, n)
            return (arm.controller_io() if io == "controller" else arm.tool_io())["outputs"][n]
        if name == "object_detected":
            return arm.digital_input("tool", 0)
        if name == "analog_input":
            n = self._index(args[0], arg_range(name), name, offset)
            return round(toolio.raw_to_analog(arm.call(f"cgpio_get_analog{n + 1}")["raw"]), 4)
        if name == "tool_analog":
            n = self._index(args[0], arg_range(name), name, offset)
            return arm.tool_io()["analog_volts"][n]
        if name in ("pose", "joint"):
            n = self._index(args[0], arg_range(name), name, offset)
            if name == "joint":
                return A.joints_from_wire(self.units, arm.joints())[n - 1]
            return A.pose_from_wire(self.units, arm.pose())[n - 1]
        if name == "error_code":
            return arm.codes()[0]
        if name == "warning_code":
            return arm.codes()[1]
        raise ExprError(f"no read {name}()", offset)  # pragma: no cover - the parser knows READS

    @staticmethod
    def _index(value: Number, allowed, name: str, offset: int) -> int:
        if isinstance(value, bool) or value != int(value) or int(value) not in allowed:
            raise ExprError(f"{name}({value:g}): expected one of {', '.join(map(str, allowed))}", offset)
        return int(value)
