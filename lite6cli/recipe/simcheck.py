"""`recipe check`'s simulated run: the plan on a throwaway controller model, in simulated time.

The controller model is the simulator's own (sim/controller.py), on a
ManualClock that moves only when the checker advances it, one control tick
at a time, so a minute of motion takes as long as computing it and every
step's duration is exact. Reach, joint limits, speed limits, the safety
boundary: whatever the simulator refuses, the check reports, with the step.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from ..client.arm import Arm, describe_error
from ..client.connection import Connection
from ..client.transport import EmbeddedTransport
from ..errors import ControllerError, Lite6Error
from ..protocol import codes
from ..sim.clock import ManualClock
from ..sim.controller import TICK, Controller, Session
from ..sim.reports import encode as encode_report
from ..sim.store import SimState
from .model import Op, Plan
from .runner import Events, Options, Runner

MAX_SIM_SECONDS = 24 * 3600.0  # a step that has not finished after a simulated day never will


class ThrowawaySim:
    """A freshly powered-on simulated arm in memory; speaks bytes like the embedded target."""

    name = "check"

    def __init__(self, joints: Sequence[float] | None = None):
        state = SimState()
        if joints is not None:
            state.joints = tuple(float(q) for q in joints)
        self.clock = ManualClock()
        self.controller = Controller(state, self.clock)
        self.pushed: list[bytes] = []
        self.session = Session(send=self.pushed.append)

    def request(self, frame: bytes) -> bytes | None:
        return self.controller.handle_frame(frame, self.session)

    def report(self, stream: str = "rich") -> bytes:
        return encode_report(self.controller, stream)

    def close(self) -> None:
        pass

    def arm(self) -> Arm:
        return Arm(Connection(EmbeddedTransport(self), 3.0)).connect()

    def wait(self, on_poll: Callable[[Arm, int], None], arm: Arm) -> None:
        """Advance simulated time tick by tick until the queue is done; errors as wait_motion raises them."""
        ctl = self.controller
        deadline = self.clock.now() + MAX_SIM_SECONDS
        count = ctl.cmdnum
        while True:
            if ctl.s.error_code:
                message, hint = describe_error(ctl.s.error_code, 0)
                raise ControllerError(f"motion stopped: {message}", hint=hint, code=ctl.s.error_code)
            if ctl.s.state in (4, 5):
                raise ControllerError(f"motion stopped: the arm is {codes.STATES[ctl.s.state].name}")
            if not (ctl.cmdnum or ctl.s.state == 1):
                return
            if ctl.cmdnum != count:
                count = ctl.cmdnum
                on_poll(arm, ctl.s.state)
            if self.clock.now() > deadline:
                raise ControllerError("a step did not finish within a simulated day")
            self.clock.advance(TICK)
            ctl.advance()


@dataclass
class CheckResult:
    durations: dict[int, float] = field(default_factory=dict)  # step index -> simulated seconds
    failure: Lite6Error | None = None
    failed_step: int | None = None
    total: float = 0.0


class _Collect(Events):
    def __init__(self, result: CheckResult):
        self.result = result

    def finished(self, index: int, op: Op, duration: float) -> None:
        self.result.durations[index] = duration

    def stopped(self, index: int, op: Op, reason: str, arm_stopped: bool) -> None:
        self.result.failed_step = index


def check(plan: Plan, scale: float = 1.0, joints: Sequence[float] | None = None) -> CheckResult:
    """Run every step on a throwaway simulator; the durations, and the first failure if any."""
    sim = ThrowawaySim(joints)
    arm = sim.arm()
    result = CheckResult()
    runner = Runner(arm, plan, _Collect(result), Options(scale=scale, simulated=True),
                    wait=lambda on_poll: sim.wait(on_poll, arm), clock=sim.clock.now)
    try:
        result.total = runner.run()
    except Lite6Error as exc:
        result.failure = exc
    return result
