"""Fault injection: what tests and `lite6 sim fault` use to rehearse failures."""

from __future__ import annotations

from dataclasses import dataclass

KINDS = ("estop", "collision", "servo", "drop", "delay", "silence", "clear")


@dataclass
class Faults:
    """Injected faults that change how the controller answers."""

    reply_delay: float = 0.0  # real seconds added before every reply
    silent: bool = False  # no replies at all (a hung controller)
    drop_requested: bool = False  # the server closes every client connection once

    def before_reply(self, register: int) -> float | None:
        """Seconds to wait before replying, or None to stay silent."""
        return None if self.silent else self.reply_delay

    def clear(self) -> None:
        self.reply_delay = 0.0
        self.silent = False
        self.drop_requested = False


def inject(ctl, kind: str, value: float | None = None, joint: int | None = None) -> str:
    """Apply a fault to a controller; returns a one-line description of what happened."""
    f = ctl.faults
    if kind == "estop":
        ctl.s.estop_pressed = 1  # held until `clear` releases it (docs/PROTOCOL.md §9.1)
        ctl.fault(1)
        return "emergency stop pressed (error 1; `sim fault clear` releases it)"
    if kind == "collision":
        ctl.fault(31)
        return "collision detected (error 31)"
    if kind == "servo":
        j = joint or 1
        if not 1 <= j <= 6:
            raise ValueError("joint must be 1..6")
        code = int(value) if value else 23
        ctl.s.servo_codes = tuple(code if i == j - 1 else c for i, c in enumerate(ctl.s.servo_codes))
        ctl.fault(10 + j)  # the servo code stays with the arm's state until clean-error, as the error does
        return f"servo error {code} on joint {j} (error {10 + j})"
    if kind == "drop":
        f.drop_requested = True
        return "client connections dropped"
    if kind == "delay":
        f.reply_delay = float(value or 0.5)
        return f"replies delayed by {f.reply_delay:g} s"
    if kind == "silence":
        f.silent = True
        return "controller silent (no replies)"
    if kind == "clear":
        f.clear()
        released = ctl.s.estop_pressed
        ctl.s.estop_pressed = 0
        ctl.changed()
        return ("emergency stop released; " if released else "") + \
            "injected faults cleared (an error the arm is in stays: `lite6 recover` clears it)"
    raise ValueError(f"unknown fault {kind!r}; one of {', '.join(KINDS)}")
