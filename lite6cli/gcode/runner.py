"""Send a validated G-code program to an arm, and stop it safely when anything goes wrong.

Motion, dwells and IO "with the motion" join the controller's queue, which is
kept topped up (at most WINDOW commands ahead) so moves follow each other as
the controller plays them; IO "at once" is sent when its line is reached, as
the controller's own G-code port does; enabling, clearing, mode and state wait
for the queue to empty first, so they happen where the program puts them. On a
controller error, a lost connection or Ctrl-C/SIGTERM the arm is stopped (over
a fresh connection if needed), then the line is reported (docs/PROTOCOL.md §16).
"""

from __future__ import annotations

import time
from collections.abc import Callable

from ..app import signals
from ..app.stop import UNREACHED, stop_arm
from ..client.arm import Arm, describe_error
from ..client.gcode_port import GcodePort
from ..errors import ConnectionFailed, ControllerError, Interrupted, Lite6Error
from ..protocol import gcode as G
from ..protocol.units import DEFAULT_TCP_ACC
from .program import Program

WINDOW = 32  # queued commands ahead of the arm
SETTLE_BEFORE = frozenset(("enable", "clear_error", "clear_warning", "mode", "state"))
Progress = Callable[[int, int], None]  # (line just sent, commands queued)


class Sender:
    """Sends a program's actions in order; `send_line` is the G-code port's way (via_port)."""

    def __init__(self, arm: Arm, program: Program, *, acc: float = DEFAULT_TCP_ACC,
                 progress: Progress | None = None, reconnect: Callable[[], Arm] | None = None,
                 wait_timeout: float | None = None, waiter: Callable[[int], None] | None = None):
        self.arm, self.program, self.acc = arm, program, acc
        self.waiter = waiter  # a rehearsal's simulated time (recipe/simcheck.Rehearsal.wait), else the arm's
        self.progress = progress or (lambda line, queued: None)
        self.reconnect, self.wait_timeout = reconnect, wait_timeout
        self.line = 0  # the last line sent
        self.queued = 0  # what the sender believes is queued
        self.sent = 0

    # -- the run ---------------------------------------------------------------------------------
    def prepare(self) -> None:
        """Refuse an arm in error; otherwise position mode, motors on, ready (as `lite6 run`)."""
        err, _ = self.arm.codes()
        if err:
            message, _hint = describe_error(err, 0)
            raise ControllerError(f"the arm is not ready: {message}", hint="`lite6 recover` clears it", code=err)
        self.arm.set_mode(0, ready=False)
        self.arm.enable()

    def run(self, send: Callable[[], None] | None = None) -> float:
        """Prepare, send everything, wait for the queue to finish; the elapsed seconds."""
        t0 = time.monotonic()
        try:
            self.prepare()
            (send or self.send_actions)()
            self.wait(0)
        except (Lite6Error, KeyboardInterrupt) as exc:
            self.fail(exc)
        return time.monotonic() - t0

    def send_actions(self) -> None:
        sync_field = self.arm.io_sync_field()
        for action in self.program.actions:
            self.line = action.line
            if action.kind == "end":
                break
            if action.kind in SETTLE_BEFORE:
                self.wait(0)
            queued = action.kind in G.QUEUED or action.values.get("sync", False)
            for register, params in G.requests(action, self.acc, sync_field):
                if queued and self.queued >= WINDOW:
                    self.wait(WINDOW // 2)
                self.arm.call(register, params, motion=action.kind in G.QUEUED, timeout=10.0)
                self.sent += 1
                if queued:
                    self.queued += 1
            if action.kind == "enable" and action.values["on"]:
                self.arm.set_state(0)  # enabled motors wait for "ready" before they move
            self.progress(self.line, self.queued)

    def send_via_port(self, port: GcodePort) -> None:
        """The program's lines, cleaned, through the controller's G-code port (it interprets them)."""
        last = self.program.end_line or len(self.program.lines)
        for number, text in enumerate(self.program.lines[:last], 1):
            cleaned = G.clean(text)
            if not cleaned or cleaned.startswith("%"):
                continue
            self.line = number
            reply = port.send(cleaned)
            self.sent += 1
            if reply.code != 0 or reply.error:
                error = f", controller error {reply.error}" if reply.error else ""
                raise ControllerError(f"the G-code port answered {reply.code} ({reply.meaning()}){error}",
                                      code=reply.error or None)
            self.queued = reply.cmdnum
            self.progress(number, reply.cmdnum)
            if reply.cmdnum >= WINDOW:
                self.wait(WINDOW // 2)

    def wait(self, leave: int) -> None:
        """Until at most `leave` commands are queued; then the count is the controller's."""
        if self.waiter is not None:
            self.waiter(leave)
        else:
            self.arm.wait_motion(timeout=self.wait_timeout, leave=leave,
                                 on_poll=lambda arm, state: self.progress(self.line, self.queued))
        self.queued = self.arm.request("get_cmdnum").params["cmdnum"] if leave else 0

    # -- stopping safely -----------------------------------------------------------------------
    def fail(self, exc: BaseException) -> None:
        """Stop the arm first, then raise the same kind of error naming the line."""
        interrupted = isinstance(exc, KeyboardInterrupt)
        with signals.stopping():
            stopped, arm = stop_arm(self.arm, self.reconnect)
        if arm is not None:
            self.arm = arm
        reason = (signals.describe(exc) + (" (Ctrl-C)" if signals.signum_of(exc) == signals.SIGINT else "")
                  if interrupted else str(exc))
        text = self.program.lines[self.line - 1].strip() if 0 < self.line <= len(self.program.lines) else ""
        where = f"{self.program.name}:{self.line} ({text})" if self.line else self.program.name
        state = "the arm is stopped" if stopped else "the arm did NOT confirm the stop: check it now!"
        if isinstance(exc, ConnectionFailed) and exc.kind == "connection" and not stopped:
            state = UNREACHED  # the words every front end uses (app/stop.py)
        kind = Interrupted if interrupted else type(exc) if isinstance(exc, Lite6Error) else Lite6Error
        new = kind(f"{where}: {reason}; {state}", hint=getattr(exc, "hint", None) or "`lite6 enable` makes it ready again",
                   code=getattr(exc, "code", None))
        if interrupted:
            new.exit_code = signals.exit_code_of(exc)
        raise new from (None if interrupted else exc)
