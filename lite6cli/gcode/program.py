"""A G-code program read and validated completely before anything moves (docs/PROTOCOL.md §16).

Every line goes through the shared interpreter (protocol/gcode.py); every resolved
target, and the points along every arc, pass the same workspace checks as
`lite6 move` (app/values.py). All problems are collected, each with its line and
column, so one run of the checker shows all of them.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from ..app import values
from ..errors import BadInput
from ..protocol import gcode as G
from ..protocol import units
from ..records import Record

MAX_SHOWN = 20  # problems printed for people (--json carries all of them)
_AXIS_OF = {"X": "X", "Y": "Y", "Z": "Z", "ROLL": "A", "PITCH": "B", "YAW": "C"}


class Program(Record):
    """The actions of a program, its problems, and its lines (the text, for progress)."""

    __slots__ = ("name", "actions", "problems", "lines", "end_line")

    def __init__(self, name: str, actions: list[G.Action], problems: list[G.Problem], lines: list[str],
                 end_line: int | None):
        self.name, self.actions, self.problems, self.lines = name, actions, problems, lines
        self.end_line = end_line  # the M2/M30 line, if the program has one

    def moves(self) -> int:
        return sum(1 for a in self.actions if a.kind in G.QUEUED)


def compile_program(name: str, lines: Iterable[str], start: Sequence[float] | None) -> Program:
    """Interpret every line from `start` (mm, degrees); with `start` None, the language only
    (no workspace checks: the arm's position is not known yet)."""
    interp = G.Interpreter(start if start is not None else (0.0,) * 6)
    actions: list[G.Action] = []
    problems: list[G.Problem] = []
    text: list[str] = []
    end_line = None
    for number, line in enumerate(lines, 1):
        line = line.rstrip("\r\n")
        text.append(line)
        if end_line is not None:
            continue  # the program has ended: the rest is not G-code to the controller either
        found, bad = interp.run(line, number)
        if bad:
            problems.extend(bad)
            continue
        for action in found:
            problems.extend(_pause(action))
            if start is not None:
                problems.extend(_workspace(action))
            if action.kind == "end":
                end_line = number
            actions.append(action)
    return Program(name, actions, problems, text, end_line)


def _pause(action: G.Action) -> list[G.Problem]:
    """A dwell no longer than `pause-for` and a recipe's `wait:` take (units.MAX_PAUSE). The
    controller's own language has no cap, so the shared interpreter keeps none: this is lite6's."""
    if action.kind == "dwell" and action.values["seconds"] > units.MAX_PAUSE:
        return [G.Problem(action.line, action.col, f"G4 P{action.values['seconds']:g}: a dwell is at most "
                          f"{units.MAX_PAUSE:g} s, as `lite6 pause-for` takes")]
    return []


def _workspace(action: G.Action) -> list[G.Problem]:
    """The motion's target (and an arc's path) inside the Lite 6 workspace, as `move` checks it."""
    if action.kind == "line":
        return [] if _inside(action.values["pose"]) else _check(action, action.values["pose"], "the target")
    if action.kind != "arc":
        return []
    if not _inside(action.values["target"]):
        return _check(action, action.values["target"], "the target")
    for p in G.arc_points(action):  # the path keeps the target's orientation
        if not _inside(p):
            found = _check(action, p, "the arc")
            if found:
                return found
    return []


def _inside(p: Sequence[float]) -> bool:
    """The quick form of values.pose_to_wire's checks (10,000 lines validate in well under a
    second); a pose it doubts gets the full check, which words the problem."""
    xy, z, rot = units.WORKSPACE_XY, units.WORKSPACE_Z, units.ORIENTATION_DEG
    tiny = values.TINY_MM  # a target typed in metres: the full check refuses it
    return (not (abs(p[0]) < tiny and abs(p[1]) < tiny and abs(p[2]) < tiny) and xy.low <= p[0] <= xy.high and xy.low <= p[1] <= xy.high and z.low <= p[2] <= z.high
            and p[0] * p[0] + p[1] * p[1] <= units.REACH_MM * units.REACH_MM
            and rot.low <= p[3] <= rot.high and rot.low <= p[4] <= rot.high and rot.low <= p[5] <= rot.high)


def _check(action: G.Action, pose: Sequence[float], what: str) -> list[G.Problem]:
    try:
        values.pose_to_wire(values.DEGREES, pose)
    except BadInput as exc:
        message = str(exc)
        name = message.split(" ", 1)[0].rstrip(",")
        letter = _AXIS_OF.get(name)
        on_path = what == "the arc"  # a point of the path, not a word of the line: the motion code's column
        col = action.values["axes"].get(letter, action.col) if letter and not on_path else action.col
        where = ", ".join(f"{v:.3f}".rstrip("0").rstrip(".") for v in pose[:3])
        why = "" if isinstance(exc, values.TooSmall) else " is outside the workspace"
        return [G.Problem(action.line, col, f"{what} ({where}){why}: {message}")]
    return []


def refuse(program: Program) -> None:
    """BadInput (exit 2) listing every problem with line and column; nothing has been sent."""
    if not program.problems:
        return
    n = len(program.problems)
    shown = "\n".join(f"  {program.name}:{p.line}:{p.col}: {p.message}" for p in program.problems[:MAX_SHOWN])
    more = f"\n  ... and {n - MAX_SHOWN} more" if n > MAX_SHOWN else ""
    raise BadInput(f"{program.name} is not a program the Lite 6 can run ({n} problem{'s' if n != 1 else ''}); "
                   f"nothing was sent:\n{shown}{more}",
                   details=[{"file": program.name, "line": p.line, "column": p.col, "message": p.message}
                            for p in program.problems])
