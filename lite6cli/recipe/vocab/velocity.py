"""velocity: joint speeds (mode 4) or a TCP velocity (mode 5) for a duration (as `lite6 velocity`).

`{joints: [v1..v6], duration: S}` (deg/s, rad/s in a radians recipe) or `{line: [vx, vy, vz,
wx, wy, wz], duration: S, tool: true}` (mm/s and deg/s; `tool:` in the tool frame). The
controller stops by itself after the duration (app/velocity.py builds the same command); then
the velocity is zeroed and the arm is in position mode again. The duration is required: a
recipe step ends.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from ...app import velocity as V
from ...client.arm import describe_error
from ...errors import ControllerError
from .. import fields as F
from ..actions import Context
from ..loader import Node, Scalar
from ..model import Op
from ..steps import flag_option, seconds
from ..vocabulary import NOT_RECORDABLE, Action, register

if TYPE_CHECKING:
    from ..estimate import Predictor
    from ..validate import Expander, Frame

CHECK_EVERY = 0.1  # s between looks at the arm while it moves at a velocity


def read_velocity(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    p = x.problems
    m = F.mapping(p, node, "velocity", ("duration",), ("joints", "line", "tool"))
    if m is None or "duration" not in m.entries:
        return
    kinds = [k for k in ("joints", "line") if k in m.entries]
    if len(kinds) != 1:
        p.add(m.mark, "velocity takes joints: [six speeds] or line: [vx, vy, vz, wx, wy, wz]")
        return
    kind = kinds[0]
    if "tool" in m.entries and kind == "joints":
        p.add(m.entries["tool"][0].mark, "tool belongs to line: (a TCP velocity)")
        return
    tool = flag_option(x, m, "tool")
    duration = seconds(x, frame, m.get("duration"), "duration", None, positive=True, high=V.MAX_DURATION)
    node = m.get(kind)
    assert node is not None  # `kinds` holds only keys the mapping has
    got = F.numbers(p, node, frame.scope, f"velocity {kind}", (6,))
    if got is None or duration is None:
        return
    speeds = got[0]
    if kind == "joints":
        built = F.checked(p, node.mark, V.joint, frame.units, speeds, duration)
    else:
        built = F.checked(p, node.mark, V.cartesian, frame.units, speeds, tool, duration)
    if built is None:
        return
    register_name, params = built
    mode = V.JOINT_MODE if kind == "joints" else V.CARTESIAN_MODE
    shown = ", ".join(f"{v:g}" for v in speeds)
    x.emit(frame, Op("velocity", {"mode": mode, "register": register_name, "params": params,
                                  "duration": duration}, key.mark,
                     f"velocity {kind} [{shown}]{' (tool)' if tool else ''} for {duration:g} s"))


def velocity(ctx: Context, op: Op) -> None:
    a, arm = op.args, ctx.arm
    arm.set_mode(a["mode"])
    arm.move(a["register"], a["params"])
    end, slept = ctx.clock() + a["duration"], 0.0
    while not arm.dry_run and ctx.clock() < end and slept < a["duration"]:  # it stops by itself at the end
        step = min(CHECK_EVERY, end - ctx.clock())
        ctx.sleep(step)
        slept += step  # bounded even on a clock that does not move with sleep
        err, _ = arm.codes()
        if err:
            message, hint = describe_error(err, 0)
            raise ControllerError(f"velocity stopped: {message}", hint=hint, code=err)
    arm.move(*V.zero(a["mode"]))
    arm.set_mode(0)
    ctx.planned = None


def estimate_velocity(m: Predictor, op: Op, scale: float) -> float:
    """The duration; the model follows where the velocity takes the arm."""
    a, d = op.args, op.args["duration"]
    if a["mode"] == V.JOINT_MODE:
        m.q = [q + v * d for q, v in zip(m.q, a["params"]["joint_speeds"])]
    elif not a["params"]["coord"]:
        pose = m.pose()
        goal = [p + v * d for p, v in zip(pose[:3], a["params"]["speeds"][:3])] + pose[3:]
        m.q = m.ik(goal) or m.q
    return d if math.isfinite(d) else 0.0


register(Action("velocity", read_velocity, velocity, estimate_velocity, queued=False, motion=False,
                write=NOT_RECORDABLE))
