"""Fault injection: what tests and `lite6 sim fault` use to rehearse failures."""

from __future__ import annotations

from dataclasses import dataclass, field

KINDS = ("estop", "collision", "servo", "drop", "delay", "silence", "lose-reply", "clear")
# How the reply to one request is lost while the request itself is carried out (a controller
# that moved but whose answer never reached the client): none at all, bytes that make no frame,
# a frame with another transaction id, or a length field that promises more than comes.
LOSSES = ("silence", "garbage", "tid", "length")


@dataclass
class Faults:
    """Injected faults that change how the controller answers."""

    reply_delay: float = 0.0  # real seconds added before every reply
    silent: bool = False  # no replies at all (a hung controller)
    drop_requested: bool = False  # the server closes every client connection once
    lose: dict[int, str] = field(default_factory=dict)  # register -> how its next reply is lost

    def before_reply(self, register: int) -> float | None:
        """Seconds to wait before replying, or None to stay silent."""
        return None if self.silent else self.reply_delay

    def mangle(self, register: int, reply: bytes) -> bytes | None:
        """The reply as sent: itself, or lost the way a `lose-reply` fault asked (once)."""
        how = self.lose.pop(register, None) if self.lose else None
        if how is None:
            return reply
        if how == "silence":
            return None
        if how == "garbage":
            return b"\xde\xad" * 8  # a length field of 0xdead: no frame ever completes
        if how == "tid":
            tid = ((reply[0] << 8) | reply[1]) ^ 0x8000
            return bytes((tid >> 8, tid & 0xFF)) + reply[2:]
        length = ((reply[4] << 8) | reply[5]) + 64  # "length": 64 bytes promised that never come
        return reply[:4] + bytes((length >> 8, length & 0xFF)) + reply[6:]

    def clear(self) -> None:
        self.reply_delay = 0.0
        self.silent = False
        self.drop_requested = False
        self.lose.clear()


def _collision(ctl, joint: int, excess: float | None) -> str:
    """Error 31 on `joint`, its details the model's expected torque and one `excess` N*m above
    it (default 8), as GET_COMMON_INFO 101 gives them (docs/PROTOCOL.md §6.12)."""
    from ..protocol import errorinfo
    from .reports import gravity_torques

    if not 1 <= joint <= 6:
        raise ValueError("joint must be 1..6")
    expected = gravity_torques(ctl)[joint - 1]
    actual = expected + (excess if excess else 8.0)
    ctl.fault(31, (101, errorinfo.encode(101, joint, expected, actual)))
    return f"collision detected on joint {joint} (error 31)"


def _lose_reply(ctl, register: object, how: object) -> str:
    from ..protocol.registers import lookup

    if how is None:
        how = "silence"
    if how not in LOSSES:
        raise ValueError(f"how must be one of {', '.join(LOSSES)}")
    if isinstance(register, bool) or not isinstance(register, (int, str)):
        raise ValueError("lose-reply needs the register (a name or number) whose next reply is lost")
    try:
        spec = lookup(register)
    except (KeyError, ValueError, LookupError):
        raise ValueError(f"no register {register!r}") from None
    ctl.faults.lose[spec.number] = str(how)
    return f"the next reply to {spec.name} ({spec.number}) will be lost ({how}); the request is still carried out"


def _number(value, what: str, low: float, high: float) -> float | None:
    """`value` (None: the fault's default) as a finite number in low..high, else ValueError."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not low <= value <= high:
        raise ValueError(f"{what} must be a number from {low:g} to {high:g}")
    return float(value)


def _joint(joint) -> int | None:
    if joint is not None and (isinstance(joint, bool) or not isinstance(joint, int)):
        raise ValueError("joint must be 1..6")
    return joint


def inject(ctl, kind: str, value: float | None = None, joint: int | None = None,
           register: object = None, how: object = None) -> str:
    """Apply a fault to a controller; returns a one-line description of what happened.
    Values are checked first (an admin request is any JSON): a bad one is a ValueError."""
    f = ctl.faults
    if kind == "lose-reply":
        return _lose_reply(ctl, register, how)
    joint = _joint(joint)
    value = _number(value, {"collision": "the torque excess (N*m)", "servo": "the servo code",
                            "delay": "the delay (s)"}.get(kind, "value"),
                    *{"collision": (0, 1000), "servo": (0, 255), "delay": (0, 3600)}.get(kind, (-1e9, 1e9)))
    if kind == "estop":
        ctl.s.estop_pressed = 1  # held until `clear` releases it (docs/PROTOCOL.md §9.1)
        ctl.fault(1)
        return "emergency stop pressed (error 1; `sim fault clear` releases it)"
    if kind == "collision":
        return _collision(ctl, joint or 2, value)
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
