"""`arm.io` and `arm.gripper`: digital IO and the Lite 6 gripper, pins checked before sending
against the pin ranges the command line and recipes use (app/pins.py)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..app.pins import pin_range
from .errors import UsageError, translated

if TYPE_CHECKING:
    from .arm import Arm


def _pin(io: str, pin: object, inputs: bool = False) -> int:
    pins = pin_range(io, inputs)
    if isinstance(pin, bool) or not isinstance(pin, int) or pin not in pins:
        what = f"{io} {'input' if inputs else 'output'}"
        raise UsageError(f"{what} {pin!r} does not exist: the pins are {pins.start}..{pins.stop - 1}; nothing was sent")
    return pin


def _level(level: object) -> int:
    if level in (0, 1) and isinstance(level, (int, bool)):
        return int(level)
    raise UsageError(f"an output level is 0 or 1 (or a bool), not {level!r}; nothing was sent")


class Outputs:
    """`arm.io.controller[3] = 1` sets an output (with the motion: after queued moves end, as
    the controller does by default); `arm.io.controller[3]` reads it back."""

    def __init__(self, arm: Arm, io: str) -> None:
        self._arm, self._io = arm, io

    def __setitem__(self, pin: int, level: int | bool) -> None:
        self.set(pin, level)

    def set(self, pin: int, level: int | bool, now: bool = False) -> None:
        """Set output `pin`; `now`: at once, even mid-move (firmware 2.4.101 and later)."""
        with translated():
            p, v = _pin(self._io, pin), _level(level)
            c = self._arm._client
            if self._io == "tool":
                c.set_tool_output(p, v, now)
            else:
                c.set_controller_output(p, v, now)

    def __getitem__(self, pin: int) -> int:
        with translated():
            p = _pin(self._io, pin)
            c = self._arm._client
            outputs = c.tool_io()["outputs"] if self._io == "tool" else c.controller_io()["outputs"]
            return int(outputs[p])

    def __len__(self) -> int:
        return len(pin_range(self._io))


class IO:
    """Digital IO: `controller` and `tool` outputs, and the inputs read fresh each time."""

    def __init__(self, arm: Arm) -> None:
        self._arm = arm
        self.controller = Outputs(arm, "controller")
        self.tool = Outputs(arm, "tool")

    def controller_input(self, pin: int) -> int:
        """The level of controller input CI<pin> / DI<pin> now."""
        with translated():
            return self._arm._client.digital_input("controller", _pin("controller", pin, inputs=True))

    def tool_input(self, pin: int) -> int:
        """The level of tool input TI<pin> now."""
        with translated():
            return self._arm._client.digital_input("tool", _pin("tool", pin, inputs=True))


class Gripper:
    """The Lite 6 gripper (or vacuum gripper) on TO0/TO1 (docs/PROTOCOL.md §11)."""

    def __init__(self, arm: Arm) -> None:
        self._arm = arm

    def _do(self, action: str, now: bool) -> None:
        with translated():
            self._arm._client.gripper(action, now=now)

    def open(self, now: bool = False) -> None:
        self._do("open", now)

    def close(self, now: bool = False) -> None:
        self._do("close", now)

    def stop(self, now: bool = False) -> None:
        """Neither open nor close: the gripper holds where it is (both outputs off)."""
        self._do("stop", now)

    @property
    def state(self) -> str:
        """What TO0/TO1 ask of the gripper now ("open", "closed", "stopped", ...)."""
        with translated():
            return str(self._arm._client.tool_io()["gripper"])
