"""`:record FILE` ... `:record stop`: the motion typed meanwhile, written as a recipe (recipes/README.md).

Each motion line that succeeded becomes one step; its absolute targets
become named poses, so the file reads like a hand-written recipe and
`lite6 run` repeats it. Angles are always written in degrees
(`units: {angles: deg}`), whatever the session's units were. Relative and
tool-frame moves keep their offsets (`relative: true`, `tool: true`); an
axis-angle move is written as the roll/pitch/yaw pose it reached.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import BadInput
from .paths import write_atomically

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

    # -- building --------------------------------------------------------------------------
    def pose_name(self, kind: str, values: list[float], preferred: str | None = None,
                  reserved: frozenset[str] = frozenset()) -> str:
        """The pose's name in the recipe: `preferred` (a saved pose's) or p1, p2...; same values, same name."""
        values = [_round(v) for v in values]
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

    def add(self, action: str, value: Any) -> None:
        self.steps.append((action, value))

    def note(self, session: ShellSession, env: LineEnvironment) -> None:
        """A line succeeded: record it if it is motion, gripper, IO or a motion setting."""
        if env.invoked is None:
            return
        path, params = env.invoked
        handler = HANDLERS.get(path.removeprefix("lite6 "))
        if handler is not None:
            handler(self, session, params, env.radians)

    def go(self, name: str, kind: str, values: list[float], options: dict[str, float]) -> None:
        """`:pose go NAME`: a step to the saved pose, by its name."""
        pose = self.pose_name(kind, values, preferred=name)
        self.add("move_joint" if kind == "joints" else "move_line", _target(pose, options))

    # -- writing ---------------------------------------------------------------------------
    def text(self, saved: dict[str, tuple[list[float], list[float]]]) -> str:
        """The recipe; `saved` adds the session's saved poses that no step used."""
        poses = dict(self.poses)
        for name, (joints, _pose) in sorted(saved.items()):
            if not any(n == name or n.startswith(name + "_") for n in poses):
                poses[name] = ("joints", [_round(v) for v in joints])
        lines = [f"# Recorded by `lite6 shell` from {self.started} to {time.strftime('%H:%M:%S')}.",
                 "# Check it with `lite6 recipe check FILE`, run it with `lite6 run FILE`.",
                 "version: 1", f"name: {_quote(self.path.stem)}", "units: {angles: deg}"]
        if poses:
            lines.append("poses:")
            lines += [f"  {name}: {{{kind}: {_flow(values)}}}" for name, (kind, values) in poses.items()]
        lines.append("steps:" if self.steps else "steps: []")
        lines += [f"  - {action}: {_flow(value)}" for action, value in self.steps]
        return "\n".join(lines) + "\n"

    def write(self, saved: dict[str, tuple[list[float], list[float]]]) -> int:
        write_atomically(self.path, self.text(saved))
        return len(self.steps)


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


def _target(name: str, options: dict[str, float]) -> Any:
    return {"to": name, **options} if options else name


def _reached(session: ShellSession, params: dict[str, Any], what: str) -> list[float] | None:
    if not params.get("wait", True):
        session.say(f"not recorded: {what} with --no-wait (where it ends is not known yet)")
        return None
    from .poses import _wrap

    pose = session.where()[1]
    return [*pose[:3], *(_wrap(v) for v in pose[3:])]


def _move_joint(rec: Recorder, session: ShellSession, p: dict[str, Any], radians: bool) -> None:
    options = _options(p, radians, True)
    if p.get("relative"):
        rec.add("move_joint", {"to": [_round(v) for v in _deg(p["joints"], radians)], "relative": True, **options})
        return
    name = rec.pose_name("joints", _deg(p["joints"], radians), reserved=_saved(session))
    rec.add("move_joint", _target(name, options))


def _move_line(rec: Recorder, session: ShellSession, p: dict[str, Any], radians: bool) -> None:
    options = _options(p, radians, False)
    if p.get("axis_angle"):  # recipes have no axis-angle form: the pose it reached, in roll/pitch/yaw
        pose = _reached(session, p, "move line --axis-angle")
        if pose is None:
            return
    elif p.get("relative") or p.get("tool"):
        frame = "relative" if p.get("relative") else "tool"
        rec.add("move_line", {"to": [_round(v) for v in _pose_deg(p["pose"], radians)], frame: True, **options})
        return
    else:
        pose = _pose_deg(p["pose"], radians)
    rec.add("move_line", _target(rec.pose_name("pose", pose, reserved=_saved(session)), options))


def _move_home(rec: Recorder, session: ShellSession, p: dict[str, Any], radians: bool) -> None:
    rec.add("move_home", _options(p, radians, True))


def _move_arc(rec: Recorder, session: ShellSession, p: dict[str, Any], radians: bool) -> None:
    names = [rec.pose_name("pose", _pose_deg(p[k], radians), reserved=_saved(session)) for k in ("via", "end")]
    rec.add("move_arc", {"via": names[0], "to": names[1], **_options(p, radians, False)})


def _move_circle(rec: Recorder, session: ShellSession, p: dict[str, Any], radians: bool) -> None:
    names = [rec.pose_name("pose", _pose_deg(p[k], radians), reserved=_saved(session)) for k in ("pose1", "pose2")]
    rec.add("move_circle", {"pose1": names[0], "pose2": names[1], "percent": p["percent"],
                            **_options(p, radians, False)})


def _simple(action: str, value: Any) -> Callable[..., None]:
    def handler(rec: Recorder, session: ShellSession, p: dict[str, Any], radians: bool) -> None:
        rec.add(action, value)

    return handler


def _gpio(which: str) -> Callable[..., None]:
    def handler(rec: Recorder, session: ShellSession, p: dict[str, Any], radians: bool) -> None:
        rec.add("gpio", {which: p["pin"], "value": p["value"]})

    return handler


def _pause(rec: Recorder, session: ShellSession, p: dict[str, Any], radians: bool) -> None:
    rec.add("wait", p["seconds"])


def _set(rec: Recorder, session: ShellSession, p: dict[str, Any], radians: bool) -> None:
    values = [float(v) for v in p.get("values", ())]
    if p["what"] == "tcp-offset":
        rec.add("set", {"tcp_offset": _pose_deg(values, radians)})
    elif p["what"] == "tcp-load":
        rec.add("set", {"tcp_load": {"mass": values[0], "center": values[1:4]}})


HANDLERS: dict[str, Callable[..., None]] = {
    "move joint": _move_joint,
    "move line": _move_line,
    "move home": _move_home,
    "move circle": _move_circle,
    "move arc": _move_arc,
    "gripper open": _simple("gripper", "open"),
    "gripper close": _simple("gripper", "close"),
    "gripper stop": _simple("gripper", "stop"),
    "vacuum on": _simple("vacuum", "on"),
    "vacuum off": _simple("vacuum", "off"),
    "gpio tool set": _gpio("tool"),
    "gpio controller set": _gpio("controller"),
    "pause-for": _pause,
    "set": _set,
}


# -- a small YAML emitter: flow style, plain data only ----------------------------------------
def _round(v: float) -> float:
    r = round(float(v), 6)
    return 0.0 if r == 0 else r


def _number(v: float | int) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    r = _round(v)
    return str(int(r)) if r == int(r) and abs(r) < 1e15 else repr(r)


def _quote(s: str) -> str:
    import json

    return json.dumps(s)  # a JSON string is a YAML string


def _flow(value: Any) -> str:
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {_flow(v)}" for k, v in value.items()) + "}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_flow(v) for v in value) + "]"
    if isinstance(value, (int, float)):
        return _number(value)
    if isinstance(value, str) and value.replace("_", "a").replace("-", "a").replace(".", "a").isalnum():
        return value
    return _quote(str(value))
