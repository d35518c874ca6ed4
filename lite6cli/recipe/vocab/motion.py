"""move_joint, move_line, move_home, move_arc, move_circle: the actions that queue motion."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ...app import values as A
from ...app.motion_checks import check_point, check_relative_joints, circle_end, relative_end
from ...protocol import units
from .. import fields as F
from ..actions import Context, Planned, joints_of, pose_of, resolved, start_joints, start_pose
from ..loader import Map, Node, Scalar
from ..model import Op
from ..steps import flag_option
from ..targets import FORMS, motion_values, read_offset, read_target, to_wire
from ..vocabulary import Action, register

if TYPE_CHECKING:
    from ..estimate import Predictor
    from ..validate import Expander, Frame

PERCENT = units.Range(0.1, 1000.0, "%")
MOVE_OPTIONS = {"move_joint": ("offset", "speed", "acc", "radius", "relative"),
                "move_line": ("offset", "speed", "acc", "radius", "relative", "tool")}


# -- reading ---------------------------------------------------------------------------------------
def _options_form(node: Node) -> bool:
    """`{to: ..., speed: ...}` rather than an inline `{joints: [...]}` / `{pose: [...]}` target."""
    return isinstance(node, Map) and not (node.entries and set(node.entries) <= set(FORMS))


def read_move(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """move_joint / move_line: a target, or {to:, offset:, speed:, acc:, radius:, relative:, tool:}."""
    action, p = key.text, x.problems
    joint = action == "move_joint"
    m = F.mapping(p, node, action, ("to",), MOVE_OPTIONS[action]) if _options_form(node) else None
    to = m.get("to") if m is not None else (None if _options_form(node) else node)
    relative, tool = flag_option(x, m, "relative"), flag_option(x, m, "tool")
    if relative and tool and m is not None:
        p.add(m.entries["tool"][0].mark, "relative and tool are two different frames: choose one")
        return
    motion = motion_values(p, m, frame.scope, frame.units, frame.defaults, joint)
    if to is None or motion is None:
        return
    args: dict[str, Any]
    if relative or tool:
        if m is not None and "offset" in m.entries:
            p.add(m.entries["offset"][0].mark, "offset applies to a target, not to a relative or tool move")
            return
        got = F.numbers(p, to, frame.scope, f"{action} to", (6,))
        if got is None:
            return
        convert = ((lambda v: A.joints_to_wire(frame.units, v, relative=True)) if joint
                   else (lambda v: A.pose_to_wire(frame.units, v, absolute=False)))
        delta = F.checked(p, to.mark, convert, got[0])
        if delta is None:
            return
        args = {"delta": delta, "relative": relative, "tool": tool}
        label = f"{'by' if relative else 'tool'} [{', '.join(f'{v:g}' for v in got[0])}]"
    else:
        target = read_target(p, to, frame.scope, frame.poses, f"{action} to", "joints" if joint else "pose")
        offset_node = m.get("offset") if m is not None else None
        offset = read_offset(p, offset_node, frame.scope)
        if target is None or (offset_node is not None and offset is None):
            return
        wire = to_wire(p, target, offset, offset_node.mark if offset_node else None, frame.units, to.mark)
        if wire is None:
            return
        args = dict(wire)
        shown = offset[:3] if offset and not any(offset[3:]) else offset
        label = target.label + (f" + [{', '.join(f'{v:g}' for v in shown)}]" if shown else "")
    speed, acc, radius = motion
    args.update(speed=speed, acc=acc, radius=radius)
    x.emit(frame, Op(action, args, key.mark, f"{action} {label}", blend=radius >= 0))


def read_home(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    m = None
    if not (isinstance(node, Scalar) and node.value is None):
        m = F.mapping(x.problems, node, "move_home", (), ("speed", "acc"))
        if m is None:
            return
    motion = motion_values(x.problems, m, frame.scope, frame.units, frame.defaults, joint=True)
    if motion is not None:
        x.emit(frame, Op("move_home", {"speed": motion[0], "acc": motion[1]}, key.mark, "move_home"))


def read_arc(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """move_arc {via:, to:} (from here through via to to) or move_circle {pose1:, pose2:, percent:}."""
    action, p = key.text, x.problems
    names = ("via", "to") if action == "move_arc" else ("pose1", "pose2")
    optional = ("speed", "acc") + (("percent",) if action == "move_circle" else ())
    m = F.mapping(p, node, action, names, optional)
    if m is None or any(n not in m.entries for n in names):
        return
    points = []
    for name in names:
        sub = m.get(name)
        target = read_target(p, sub, frame.scope, frame.poses, f"{action} {name}", "pose")
        wire = to_wire(p, target, None, None, frame.units, sub.mark) if target is not None else None
        points.append((wire, target.label if target else ""))
    args: dict[str, Any] = {}
    if "percent" in m.entries:
        pct = F.number(p, m.entries["percent"][1], frame.scope, "percent")
        pct = F.checked(p, m.entries["percent"][1].mark, A.check, PERCENT, "percent", pct) if pct is not None else None
        if pct is None:
            return
        args["percent"] = pct
    elif action == "move_circle":
        args["percent"] = 100.0
    motion = motion_values(p, m, frame.scope, frame.units, frame.defaults, joint=False)
    if motion is None or any(w is None for w, _ in points):
        return
    args.update({names[0]: points[0][0], names[1]: points[1][0], "speed": motion[0], "acc": motion[1]})
    label = f"{action} {names[0]} {points[0][1]} {names[1]} {points[1][1]}"
    x.emit(frame, Op(action, args, key.mark, label))


# -- resolving and running -------------------------------------------------------------------------
# Each step is resolved once, when it is queued (actions.resolved): the absolute end it leads to,
# from where the motion queued before it ends or from the arm. A step given as an offset or
# through-points is checked there, before anything is sent (app/motion_checks.py); the executor
# sends it and leaves the record as the queue's new end. A resumed run finishes the step the
# recipe meant instead of running its offset again from wherever the arm stopped (docs/DESIGN.md §3).
def resolve_move(ctx: Context, op: Op, start: Planned | None) -> Planned:
    """Where move_joint, move_line or move_home ends ({"joints"} or {"pose"}, wire units)."""
    a = op.args
    if op.action == "move_home":
        return Planned({"joints": [0.0] * 6})
    if a.get("relative") and op.action == "move_joint":
        here = start_joints(ctx, start)
        return Planned({"joints": check_relative_joints(here, a["delta"])}, {"joints": here})
    if a.get("relative") or a.get("tool"):
        here = start_pose(ctx, start)
        end = relative_end(here, a["delta"], tool=bool(a.get("tool")))
        check_point(end, "the move ends")
        return Planned({"pose": end}, {"pose": here})
    if "pose" in a or "offset" in a:
        return Planned({"pose": pose_of(ctx.arm, a)})
    return Planned({"joints": list(a["joints"])})


def _points(ctx: Context, op: Op) -> tuple[list[float], list[float]]:
    a = op.args
    first, second = (a["pose1"], a["pose2"]) if op.action == "move_circle" else (a["via"], a["to"])
    return pose_of(ctx.arm, first), pose_of(ctx.arm, second)


def resolve_arc(ctx: Context, op: Op, start: Planned | None) -> Planned:
    """An arc is drawn from where it starts; every point along it is checked."""
    here = start_pose(ctx, start)
    p1, p2 = _points(ctx, op)
    return Planned({"pose": circle_end(here, p1, p2, op.args.get("percent"))}, {"pose": here}, arc=True)


def arc_arrives(ctx: Context, op: Op) -> list[float] | None:
    """move_arc ends at `to` wherever it began (a circle's end depends on its start)."""
    return pose_of(ctx.arm, op.args["to"]) if op.action == "move_arc" else None


def _queued(ctx: Context, record: Planned | None) -> None:
    ctx.planned, ctx.step = record, None  # the queue now ends where this step does (None: a dry run)


def move_joint(ctx: Context, op: Op) -> None:
    a, record = op.args, resolved(ctx, op)
    if a.get("relative"):
        ctx.arm.move_relative(list(a["delta"]), a["speed"] * ctx.scale, a["acc"], a["radius"], joint=True)
    else:
        ctx.arm.move_joint(joints_of(ctx.arm, a), a["speed"] * ctx.scale, a["acc"], a["radius"])
    _queued(ctx, record)


def move_line(ctx: Context, op: Op) -> None:
    a, record = op.args, resolved(ctx, op)
    speed = a["speed"] * ctx.scale
    if a.get("relative"):
        ctx.arm.move_relative(list(a["delta"]), speed, a["acc"], a["radius"], joint=False)
    elif a.get("tool"):
        ctx.arm.move_line(list(a["delta"]), speed, a["acc"], a["radius"], tool=True)
    else:
        pose = record.end["pose"] if record is not None and "pose" in record.end else pose_of(ctx.arm, a)
        ctx.arm.move_line(list(pose), speed, a["acc"], a["radius"], tool=False)
    _queued(ctx, record)


def move_home(ctx: Context, op: Op) -> None:
    record = resolved(ctx, op)
    ctx.arm.move_home(op.args["speed"] * ctx.scale, op.args["acc"])
    _queued(ctx, record)


def move_circle(ctx: Context, op: Op) -> None:
    """move_circle: through pose1 and pose2, `percent` of the circle; move_arc: from here via `via` to `to`."""
    a, arm, record = op.args, ctx.arm, resolved(ctx, op)
    p1, p2 = _points(ctx, op)
    percent = a.get("percent")
    if percent is None:
        percent = arm.arc_percent(p1, p2)
    arm.move_circle(p1, p2, a["speed"] * ctx.scale, a["acc"], percent)
    _queued(ctx, record)


def resume_move(op: Op, target: dict[str, Any]) -> Op:
    """The step as an absolute move to its resolved target (a relative or tool step); else as it is."""
    a = op.args
    if not (a.get("relative") or a.get("tool")):
        return op
    args = {k: v for k, v in a.items() if k not in ("delta", "relative", "tool")}
    args.update(target)
    shown = ", ".join(f"{v:.1f}" for v in target.get("pose", [])[:3])
    to = f"[{shown}] mm" if shown else "the joints it was going to"
    return Op(op.action, args, op.mark, f"{op.label}, finishing at {to}", op.calls, op.blend)


# -- estimating ------------------------------------------------------------------------------------
def estimate_home(m: Predictor, op: Op, scale: float) -> float:
    return m.joint_move([0.0] * 6, op.args["speed"] * scale, op.args["acc"])


def estimate_joint(m: Predictor, op: Op, scale: float) -> float:
    a = op.args
    if a.get("relative"):
        return m.joint_move([q + d for q, d in zip(m.q, a["delta"])], a["speed"] * scale, a["acc"])
    goal = a["joints"] if "joints" in a and "offset" not in a else m.ik(m.target_pose(a))
    return m.joint_move(goal, a["speed"] * scale, a["acc"])


def estimate_line(m: Predictor, op: Op, scale: float) -> float:
    a = op.args
    if a.get("relative") or a.get("tool"):  # the end the check and the record compute
        goal = relative_end(m.pose(), a["delta"], tool=bool(a.get("tool")))
    else:
        goal = m.target_pose(a)
    return m.line(goal, a["speed"] * scale, a["acc"])


def estimate_arc(m: Predictor, op: Op, scale: float) -> float:
    a = op.args
    first, second = (a["via"], a["to"]) if op.action == "move_arc" else (a["pose1"], a["pose2"])
    return m.arc(m.target_pose(first), m.target_pose(second), a.get("percent"), a["speed"] * scale, a["acc"])


# -- recording (values in the recipe's units: mm, deg) ---------------------------------------------
def _options(speed: float | None, acc: float | None, radius: float | None = None) -> dict[str, float]:
    return {k: v for k, v in (("speed", speed), ("acc", acc), ("radius", radius)) if v is not None}


def write_move(to: Any, *, relative: bool = False, tool: bool = False, speed: float | None = None,
               acc: float | None = None, radius: float | None = None) -> Any:
    """A target (a pose name or six numbers); relative/tool: `to` is the offset."""
    options = _options(speed, acc, radius)
    if relative or tool:
        return {"to": to, "relative" if relative else "tool": True, **options}
    return {"to": to, **options} if options else to


def write_home(*, speed: float | None = None, acc: float | None = None) -> dict[str, float]:
    return _options(speed, acc)


def write_arc(via: Any, to: Any, *, speed: float | None = None, acc: float | None = None) -> dict[str, Any]:
    return {"via": via, "to": to, **_options(speed, acc)}


def write_circle(pose1: Any, pose2: Any, percent: float, *, speed: float | None = None,
                 acc: float | None = None) -> dict[str, Any]:
    return {"pose1": pose1, "pose2": pose2, "percent": percent, **_options(speed, acc)}


register(
    Action("move_joint", read_move, move_joint, estimate_joint, queued=True, motion=True, write=write_move,
           resolve=resolve_move, resume=resume_move),
    Action("move_line", read_move, move_line, estimate_line, queued=True, motion=True, write=write_move,
           resolve=resolve_move, resume=resume_move),
    Action("move_home", read_home, move_home, estimate_home, queued=True, motion=True, write=write_home,
           resolve=resolve_move, resume=resume_move),
    Action("move_arc", read_arc, move_circle, estimate_arc, queued=True, motion=True, write=write_arc,
           resolve=resolve_arc, arrives=arc_arrives, follows_blend=False),
    Action("move_circle", read_arc, move_circle, estimate_arc, queued=True, motion=True, write=write_circle,
           resolve=resolve_arc),
)
