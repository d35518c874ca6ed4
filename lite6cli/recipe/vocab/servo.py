"""servo_stream: servo-mode targets from a CSV file, at a steady rate (as `lite6 servo stream`).

The file's path is relative to the recipe; every row is read and checked against the joint
limits or the workspace when the recipe is validated (app/servocsv.py), so a bad row is a
`file:line:column` problem before anything is sent. At run time the stream must start where
the arm is (a servo target is followed at once: a far first row would be a jump); the arm is
in servo mode (1) while it streams and in position mode again after it.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from ...app import values as A
from ...app.servocsv import parse_targets
from ...client.streaming import Pacer, stream_targets
from ...errors import BadInput, ControllerError
from ...protocol import units
from .. import fields as F
from ..actions import Context
from ..loader import Map, Node, Scalar
from ..model import Op
from ..vocabulary import NOT_RECORDABLE, Action, register

if TYPE_CHECKING:
    from ..estimate import Predictor
    from ..validate import Expander, Frame

RATE = units.Range(1.0, 1000.0, "Hz")  # as `lite6 servo stream --rate`
DEFAULT_RATE = 100.0
SERVO_MODE = 1
START_RAD, START_MM = math.radians(2.0), 5.0  # the first row this close to where the arm is


def read_servo_stream(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """servo_stream: path.csv, or {file: path.csv, rate: 100}."""
    p = x.problems
    if isinstance(node, Map):
        m = F.mapping(p, node, "servo_stream", ("file",), ("rate",))
        if m is None or "file" not in m.entries:
            return
        file_node, rate_node = m.get("file"), m.get("rate")
    else:
        file_node, rate_node = node, None
    name = F.text(p, file_node, "servo_stream file")
    rate = DEFAULT_RATE
    if rate_node is not None:
        r = F.number(p, rate_node, frame.scope, "rate")
        rate = F.checked(p, rate_node.mark, A.check, RATE, "rate", r) if r is not None else None
    if name is None or rate is None:
        return
    path = frame.file.path.parent / name
    text = x.read_data(path, file_node.mark)
    if text is None:
        return
    try:
        kind, targets = parse_targets(text, name, frame.units)
    except BadInput as exc:
        p.add(file_node.mark, str(exc))
        return
    x.emit(frame, Op("servo_stream", {"kind": kind, "targets": targets, "rate": float(rate)}, key.mark,
                     f"servo_stream {name} ({len(targets)} {'joint' if kind == 'joints' else 'pose'} targets at {rate:g} Hz)"))


class SimulatedPacer(Pacer):
    """A Pacer on the run's clock: in a rehearsal, each period runs the simulator on."""

    def __init__(self, ctx: Context, period: float):
        super().__init__(period)
        self.ctx = ctx

    def wait(self) -> float:
        if self.ticks:
            self.ctx.sleep(self.period)
        now = self.ctx.clock()
        self.ticks.append(now)
        return now


def _check_start(ctx: Context, kind: str, first: list[float]) -> None:
    arm = ctx.arm
    if kind == "joints":
        here = arm.joints()
        far = max(abs(a - b) for a, b in zip(here, first))
        if far > START_RAD:
            raise ControllerError(f"the stream's first row is {math.degrees(far):.1f} deg from where the arm is: "
                                  "servo mode would jump there", hint="move_joint to the first row before it")
    else:
        here = arm.pose()
        far = math.dist(here[:3], first[:3])
        if far > START_MM:
            raise ControllerError(f"the stream's first row is {far:.1f} mm from where the arm is: "
                                  "servo mode would jump there", hint="move_line to the first row before it")


def servo_stream(ctx: Context, op: Op) -> None:
    a, arm = op.args, ctx.arm
    if not arm.dry_run:
        _check_start(ctx, a["kind"], a["targets"][0])
    arm.set_mode(SERVO_MODE)
    pacer = SimulatedPacer(ctx, 1.0 / a["rate"]) if ctx.simulated else Pacer(1.0 / a["rate"])
    stream_targets(arm, a["kind"], a["targets"], a["rate"], pacer=pacer)
    if not arm.dry_run:
        pacer.wait()  # the last target's period: the arm gets there before the mode changes
    arm.set_mode(0)
    ctx.planned = None


def estimate_servo_stream(m: Predictor, op: Op, scale: float) -> float:
    """One period per target (the rate is the rate: --speed-scale does not slow a stream)."""
    a = op.args
    last = a["targets"][-1]
    m.q = list(last) if a["kind"] == "joints" else (m.ik(last) or m.q)
    return len(a["targets"]) / a["rate"]


register(Action("servo_stream", read_servo_stream, servo_stream, estimate_servo_stream, queued=False,
                motion=False, write=NOT_RECORDABLE))
