"""`:record FILE` ... `:record stop`: the motion typed meanwhile, written as a recipe (recipes/README.md).

Each motion line that succeeded becomes one step; its absolute targets
become named poses, so the file reads like a hand-written recipe and
`lite6 run` repeats it. Angles are always written in degrees
(`units: {angles: deg}`), whatever the session's units were. Relative and
tool-frame moves keep their offsets (`relative: true`, `tool: true`); an
axis-angle move is written as the roll/pitch/yaw pose it reached. The TCP
offset and payload in force when the recording started (read from the arm)
become the recipe's `setup:`, so that a replay moves the same tool.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import BadInput, Lite6Error
from ..paths import write_atomically
from ..recipe import vocab, vocabulary  # noqa: F401  (importing vocab registers every action)
from ..recipe.vocabulary import flow, quote, rounded

if TYPE_CHECKING:
    from .lineenv import LineEnvironment
    from .session import ShellSession

Step = tuple[str, Any]


class Recorder:
    def __init__(self, path: Path):
        self.path = path
        self.steps: list[Step] = []
        self.poses: dict[str, tuple[str, list[float]]] = {}  # name -> ("joints"|"pose", values)
        self.saved_names: set[str] = set()  # poses saved (`:pose save`) while recording
        self.started = time.strftime("%Y-%m-%d %H:%M:%S")
        self.setup: dict[str, Any] | None = None  # the tool in force at the start (tool_in_force)

    # -- building --------------------------------------------------------------------------
    def pose_name(self, kind: str, values: list[float], preferred: str | None = None,
                  reserved: frozenset[str] = frozenset()) -> str:
        """The pose's name in the recipe: `preferred` (a saved pose's) or p1, p2...; same values, same name."""
        values = [rounded(v) for v in values]
        if preferred:
            names = [preferred, f"{preferred}_{kind}", *(f"{preferred}_{kind}{n}" for n in range(2, 10000))]
        else:
            names = [f"p{n}" for n in range(1, 100000) if f"p{n}" not in reserved]
        for name in names:
            known = self.poses.get(name)
            if known is None:
                self.poses[name] = (kind, values)
                return name
            if known == (kind, values):
                return name
        raise BadInput("too many poses in one recording")

    def add(self, action: str, *values: Any, **options: Any) -> None:
        """A step, as the action's own writer puts it (recipe/vocab/); values in mm and degrees."""
        write = vocabulary.get(action).write
        if write is None:
            raise BadInput(f"a recording cannot hold {action} steps")
        self.steps.append((action, write(*values, **options)))

    def note(self, session: ShellSession, env: LineEnvironment) -> None:
        """A line succeeded: record it if it is motion, gripper, IO or a motion setting."""
        if env.invoked is None:
            return
        path, params = env.invoked
        if params.get("check_only") or params.get("check_from") or params.get("check"):
            return  # the controller (or the arm's settings) was asked; nothing moved or changed
        handler = HANDLERS.get(path.removeprefix("lite6 "))
        if handler is not None:
            handler.write(self, session, Params(params, handler.reads), env.radians)

    def go(self, name: str, kind: str, values: list[float], options: dict[str, float]) -> None:
        """`:pose go NAME`: a step to the saved pose, by its name."""
        pose = self.pose_name(kind, values, preferred=name)
        self.add("move_joint" if kind == "joints" else "move_line", pose, **options)

    # -- writing ---------------------------------------------------------------------------
    def text(self, saved: dict[str, tuple[list[float], list[float]]]) -> str:
        """The recipe; `saved` adds the session's saved poses that no step used."""
        poses = dict(self.poses)
        for name, (joints, _pose) in sorted(saved.items()):
            if not any(n == name or n.startswith(name + "_") for n in poses):
                poses[name] = ("joints", [rounded(v) for v in joints])
        lines = [f"# Recorded by `lite6 shell` from {self.started} to {time.strftime('%H:%M:%S')}.",
                 "# Check it with `lite6 recipe check FILE`, run it with `lite6 run FILE`.",
                 "version: 1", f"name: {quote(self.path.stem)}", "units: {angles: deg}"]
        if self.setup:
            lines.append(f"setup: {flow(self.setup)}")
        if poses:
            lines.append("poses:")
            lines += [f"  {name}: {{{kind}: {flow(values)}}}" for name, (kind, values) in poses.items()]
        lines.append("steps:" if self.steps else "steps: []")
        lines += [vocabulary.get(action).step_text(value) for action, value in self.steps]
        return "\n".join(lines) + "\n"

    def write(self, saved: dict[str, tuple[list[float], list[float]]]) -> int:
        write_atomically(self.path, self.text(saved))
        return len(self.steps)


def tool_in_force(session: ShellSession) -> dict[str, Any] | None:
    """The TCP offset (mm, deg) and payload (kg, mm) the arm reports, as `setup:` settings (the same
    reading as a `set` step); None, said, when the arm cannot tell (not connected, a dry run)."""
    try:
        arm = session.link.arm()
        status = None if arm.dry_run else arm.status()
    except Lite6Error as exc:
        session.say(f"the recipe gets no setup: (the TCP offset and payload could not be read: {exc})")
        return None
    if status is None or status["tcp_offset"] is None or status["tcp_load"] is None:
        return None

    def near(v: float) -> float:  # the report's float32, without its last digits
        return rounded(round(v, 4))

    offset, load = status["tcp_offset"], status["tcp_load"]
    return vocabulary.get("set").write(
        tcp_offset=[near(v) for v in (*offset[:3], *(math.degrees(a) for a in offset[3:6]))],
        tcp_load={"mass": near(load[0]), "center": [near(v) for v in load[1:4]]})


def finish_recording(session: ShellSession, reason: str = "") -> int:
    """Write the file and stop recording; the number of steps written."""
    rec = session.recorder
    if rec is None:
        raise BadInput("not recording", hint="`:record FILE` starts a recording")
    session.recorder = None
    saved = {n: (p.joints, p.pose) for n, p in session.poses.poses.items() if n in rec.saved_names}
    try:
        n = rec.write(saved)
    except OSError as exc:
        session.recorder = rec  # keep it: the user can retry after fixing the path
        raise BadInput(f"cannot write {rec.path}: {exc.strerror or exc}") from None
    why = f" ({reason})" if reason else ""
    session.say(f"recorded {n} step{'s' if n != 1 else ''} to {rec.path}{why}; run it: lite6 run {rec.path}")
    return n


# -- one handler per recordable command ------------------------------------------------------------
# A handler turns a command's Click parameters into the values of one step and hands them to the
# action's writer. It sees only the parameters it declares (`reads`); `ignores` names the command's
# other parameters, which do not change the step. tests/repl/test_recorder.py checks both against
# the Click tree, so a renamed option fails a test instead of vanishing from recordings.
class Params(dict):
    """The Click parameters a handler declared; any other is a bug in the handler, not a None."""

    def __init__(self, params: dict[str, Any], names: tuple[str, ...]):
        super().__init__((n, params[n]) for n in names if n in params)

    def __missing__(self, name: str) -> Any:
        raise KeyError(f"the recorder reads Click parameter {name!r} without declaring it")


@dataclass(frozen=True)
class Handler:
    write: Callable[[Recorder, ShellSession, Params, bool], None]
    reads: tuple[str, ...] = ()
    ignores: tuple[str, ...] = ()


def _deg(values, radians: bool) -> list[float]:
    return [math.degrees(v) for v in values] if radians else list(values)


def _pose_deg(values, radians: bool) -> list[float]:
    return list(values[:3]) + _deg(values[3:], radians)


def _options(params: dict[str, Any], radians: bool, angular: bool) -> dict[str, float]:
    out = {}
    for key in ("speed", "acc"):
        if params.get(key) is not None:
            v = params[key]
            out[key] = math.degrees(v) if angular and radians else v
    if params.get("radius") is not None:
        out["radius"] = params["radius"]
    return out


def _saved(session: ShellSession) -> frozenset[str]:
    return frozenset(session.poses.poses)


def _reached(session: ShellSession, params: Params, what: str) -> list[float] | None:
    if not params["wait"]:
        session.say(f"not recorded: {what} with --no-wait (where it ends is not known yet)")
        return None
    from .poses import _wrap

    pose = session.where()[1]
    return [*pose[:3], *(_wrap(v) for v in pose[3:])]


def _move_joint(rec: Recorder, session: ShellSession, p: Params, radians: bool) -> None:
    options = _options(p, radians, True)
    joints = _deg(p["joints"], radians)
    if p["only"] is not None:  # --joint N: one angle; a recipe step names all six
        if p["relative"]:
            joints = [joints[0] if n == p["only"] else 0.0 for n in range(1, 7)]
        elif not p["wait"]:
            session.say("not recorded: move joint --joint with --no-wait (where the others are is not known yet)")
            return
        else:
            joints = session.where()[0]  # where the move ended: that joint moved, the others as they were
    if p["relative"]:
        rec.add("move_joint", [rounded(v) for v in joints], relative=True, **options)
        return
    name = rec.pose_name("joints", joints, reserved=_saved(session))
    rec.add("move_joint", name, **options)


def _move_line(rec: Recorder, session: ShellSession, p: Params, radians: bool) -> None:
    if p["motion_type"] != "linear":  # a recipe's line step is straight: replayed, it would take another path
        raise BadInput(f"a recording cannot hold a --motion-type {p['motion_type']} move (recipe lines are straight)")
    options = _options(p, radians, False)
    if p["axis_angle"]:  # recipes have no axis-angle form: the pose it reached, in roll/pitch/yaw
        pose = _reached(session, p, "move line --axis-angle")
        if pose is None:
            return
    elif p["relative"] or p["tool"]:
        offset = [rounded(v) for v in _pose_deg(p["pose"], radians)]
        rec.add("move_line", offset, relative=p["relative"], tool=p["tool"], **options)
        return
    else:
        pose = _pose_deg(p["pose"], radians)
    rec.add("move_line", rec.pose_name("pose", pose, reserved=_saved(session)), **options)


def _move_home(rec: Recorder, session: ShellSession, p: Params, radians: bool) -> None:
    rec.add("move_home", **_options(p, radians, True))


def _move_arc(rec: Recorder, session: ShellSession, p: Params, radians: bool) -> None:
    names = [rec.pose_name("pose", _pose_deg(p[k], radians), reserved=_saved(session)) for k in ("via", "end")]
    rec.add("move_arc", *names, **_options(p, radians, False))


def _move_circle(rec: Recorder, session: ShellSession, p: Params, radians: bool) -> None:
    if p["tool"] or p["axis_angle"]:  # a recipe's circle has base-frame points in roll/pitch/yaw
        raise BadInput("a recording cannot hold a circle given in the tool frame or with axis-angle points")
    names = [rec.pose_name("pose", _pose_deg(p[k], radians), reserved=_saved(session)) for k in ("pose1", "pose2")]
    rec.add("move_circle", *names, p["percent"], **_options(p, radians, False))


def _gripper(action: str) -> Handler:
    # --now only changes when it switches, as the vacuum's: the step is the same
    # --check changes nothing: such a line is not recorded
    return Handler(lambda rec, session, p, radians: rec.add("gripper", action), ignores=("now", "check"))


def _vacuum(on: bool) -> Handler:
    def write(rec: Recorder, session: ShellSession, p: Params, radians: bool) -> None:
        if p["delay"]:  # a recipe's step switches when it runs: a later switch would change the timing
            session.say("not recorded: a recording cannot hold `vacuum --delay` (record it without "
                        "--delay, or add a wait step to the recipe)")
            return
        rec.add("vacuum", on, wait=p["wait"], timeout=p["wait_timeout"], hardware_version=p["hardware_version"])

    # --now: a recipe waits for each step, so its outputs switch when the step runs anyway
    return Handler(write, reads=("wait", "wait_timeout", "delay", "hardware_version"), ignores=("now", "check"))


def _gpio(io: str) -> Handler:
    def write(rec: Recorder, session: ShellSession, p: Params, radians: bool) -> None:
        rec.add("gpio", io, p["pin"], p["value"])

    return Handler(write, reads=("pin", "value"), ignores=("now", "check"))  # --check changes nothing: not recorded


def _pause(rec: Recorder, session: ShellSession, p: Params, radians: bool) -> None:
    rec.add("wait", p["seconds"])


def _set(rec: Recorder, session: ShellSession, p: Params, radians: bool) -> None:
    """The settings that change where the arm goes; the others are not motion and not recorded."""
    if p["what"] not in ("tcp-offset", "tcp-load"):  # their values may be words (on, off): not numbers
        return
    values = [float(v) for v in p["values"]]
    if p["what"] == "tcp-offset":
        rec.add("set", tcp_offset=_pose_deg(values, radians))
    else:
        rec.add("set", tcp_load={"mass": values[0], "center": values[1:4]})


# a recipe always waits for each step: --no-wait does not change it; a check-only move is not
# recorded at all (Recorder.note)
QUEUE = ("wait", "wait_timeout")
MOVE = (*QUEUE, "check_only", "check_from")
HANDLERS: dict[str, Handler] = {
    "move joint": Handler(_move_joint, ("joints", "only", "speed", "acc", "radius", "relative", "wait"),
                          ("wait_timeout", "check_only", "check_from")),
    "move line": Handler(_move_line, ("pose", "speed", "acc", "radius", "relative", "tool", "axis_angle", "wait",
                                      "motion_type"),
                         ("wait_timeout", "check_only", "check_from", "yes")),
    "move home": Handler(_move_home, ("speed", "acc"), MOVE),
    "move circle": Handler(_move_circle, ("pose1", "pose2", "percent", "speed", "acc", "tool", "axis_angle"),
                           (*MOVE, "yes")),
    "move arc": Handler(_move_arc, ("via", "end", "speed", "acc"), (*MOVE, "yes")),
    "gripper open": _gripper("open"),
    "gripper close": _gripper("close"),
    "gripper stop": _gripper("stop"),
    "vacuum on": _vacuum(True),
    "vacuum off": _vacuum(False),
    "gpio tool set": _gpio("tool"),
    "gpio controller set": _gpio("controller"),
    "pause-for": Handler(_pause, ("seconds",), QUEUE),
    "set": Handler(_set, ("what", "values"), ("tilt", "rotation", "yes", "check", "diff")),
}
