"""UFACTORY G-code, the language of the controller's port 504 (docs/PROTOCOL.md §16): pure.

Three steps, shared by `lite6 gcode` (which translates a program itself) and the
simulator's G-code port (which answers it line by line):

- `lex(text)` splits one line into words (letter, number, column), dropping
  comments `( )` and `;`, and says where it cannot;
- `Interpreter.block(words)` applies a line to the modal state (units, distance
  modes, plane, motion mode, feed, the programmed position) and gives its
  actions, or the problems with their columns;
- `requests(action)` are the private-protocol requests that perform an action.

Positions are mm and degrees (X Y Z A B C, A B C = roll pitch yaw) until
`requests`, which gives wire units. Workspace checks are the caller's: the
front end refuses before sending, the simulator faults like the arm.
"""

from __future__ import annotations

import math

from ..records import Record
from . import codes, toolio
from .units import DEG, TCP_SPEED

TYPE_CHECKING = False
if TYPE_CHECKING:
    from collections.abc import Sequence

RAPID_SPEED = 240.0  # mm/s: G0 (the vendor's G-code reference)
INCH = 25.4
RADIUS_TOLERANCE = 0.01  # mm: how far an arc's end may be off its circle
AXES = "XYZABC"
_PARAM_LETTERS = "XYZABCFRIJKPQEN"
# G codes by modal group; a line may hold one of each group
_G_GROUPS = {0.0: "motion", 1.0: "motion", 2.0: "motion", 3.0: "motion", 4.0: "dwell",
             17.0: "plane", 18.0: "plane", 19.0: "plane", 20.0: "units", 21.0: "units",
             90.0: "distance", 91.0: "distance", 90.1: "arc distance", 91.1: "arc distance"}
M_CODES = (2, 30, 62, 63, 64, 65, 67, 68, 100, 101, 102, 103, 104, 115, 116)
# plane -> (first axis, second axis, normal axis); I J K are offsets along X Y Z
PLANES = {17: (0, 1, 2), 18: (2, 0, 1), 19: (1, 2, 0)}
_PLANE_NAMES = {17: "XY (G17)", 18: "ZX (G18)", 19: "YZ (G19)"}
_OFFSET = "IJK"
# M116 end effectors of a Lite 6: P -> (name, action for Q0, action for Q1)
END_EFFECTORS = {11: ("Lite 6 gripper", "close", "open"), 12: ("Lite 6 vacuum gripper", "off", "on")}
SET_STATES = (0, 3, 4)


class Problem(Record):
    """Something a line cannot do: where (1-based line and column) and why."""

    __slots__ = ("line", "col", "message")

    def __init__(self, line: int, col: int, message: str):
        self.line, self.col, self.message = line, col, message

    def __str__(self) -> str:
        return f"line {self.line}:{self.col}: {self.message}"


class Action(Record):
    """One thing a line does. kind: "line" (pose, speed), "arc" (start, via, end, percent, speed,
    center, normal), "dwell" (seconds), "digital" (io, level, sync), "analog" (io, volts, sync),
    "tool" (pin, level, sync), "effector" (device, action, sync), "enable" (on, servo), "clear_error",
    "clear_warning", "mode" (mode), "state" (state), "end"."""

    __slots__ = ("kind", "line", "col", "values")

    def __init__(self, kind: str, line: int, col: int, values: dict):
        self.kind, self.line, self.col, self.values = kind, line, col, values


# -- lexing -----------------------------------------------------------------------------------
_NUMBER_CHARS = frozenset("0123456789.+-")


def clean(text: str) -> str:
    """A line as the G-code port wants it: comments and blanks removed, upper-cased."""
    out = []
    i, n = 0, len(text)
    while i < n:
        ch = text[i]
        if ch == ";":
            break
        if ch == "(":
            end = text.find(")", i)
            if end < 0:
                break
            i = end + 1
            continue
        if not ch.isspace():
            out.append(ch)
        i += 1
    return "".join(out).upper()


def lex(text: str, line: int = 1) -> tuple[list[tuple[str, float, int]], list[Problem]]:
    """The words of one line as (letter, value, column); a '%' line has none."""
    words: list[tuple[str, float, int]] = []
    problems: list[Problem] = []
    stripped = text.lstrip()
    if stripped.startswith("%"):
        return words, problems
    i, n = 0, len(text)
    while i < n:
        ch = text[i]
        if ch in " \t\r\n\f\v":
            i += 1
            continue
        if ch == ";":
            break
        if ch == "(":
            end = text.find(")", i)
            if end < 0:
                problems.append(Problem(line, i + 1, "comment not closed: '(' without ')'"))
                break
            i = end + 1
            continue
        col = i + 1
        letter = ch.upper()
        if not ("A" <= letter <= "Z"):
            problems.append(Problem(line, col, f"unexpected character {ch!r}"))
            i += 1
            continue
        i += 1
        while i < n and text[i] in " \t":
            i += 1
        start = i
        while i < n and text[i] in _NUMBER_CHARS:
            i += 1
        number = text[start:i]
        if letter not in _PARAM_LETTERS and letter not in "GM":
            problems.append(Problem(line, col, f"unsupported word {letter}{number}"))
            continue
        try:
            value = float(number)
        except ValueError:
            problems.append(Problem(line, col, f"{letter} needs a number" if not number
                                    else f"{letter}{number}: {number!r} is not a number"))
            continue
        if not math.isfinite(value):
            problems.append(Problem(line, col, f"{letter}{number} is not a finite number"))
            continue
        words.append((letter, value, col))
    return words, problems


# -- the modal interpreter ----------------------------------------------------------------------
def _fmt(value: float) -> str:
    return f"{value:g}"


def _wrap_deg(angle: float) -> float:
    """An angle in (-180, 180], as the arm reports it."""
    wrapped = math.fmod(angle + 180.0, 360.0)
    if wrapped <= 0.0:
        wrapped += 360.0
    return wrapped - 180.0


class _Block:
    """One line's words sorted out: G codes by group, the M code, the parameters."""

    __slots__ = ("line", "groups", "m", "m_col", "params", "cols", "problems")

    def __init__(self, line: int, words: Sequence[tuple[str, float, int]]):
        self.line = line
        self.groups: dict[str, tuple[float, int]] = {}
        self.m: int | None = None
        self.m_col = 0
        self.params: dict[str, float] = {}
        self.cols: dict[str, int] = {}
        self.problems: list[Problem] = []
        for letter, value, col in words:
            if letter == "G":
                self._g(value, col)
            elif letter == "M" or (letter == "E" and value in (67.0, 68.0) and self.m is None
                                   and "E" not in self.params):
                self._m(letter, value, col)
            elif letter in self.params:
                self.bad(col, f"{letter} appears twice on the line (first at column {self.cols[letter]})")
            else:
                self.params[letter] = value
                self.cols[letter] = col

    def bad(self, col: int, message: str) -> None:
        self.problems.append(Problem(self.line, col, message))

    def _g(self, value: float, col: int) -> None:
        code = round(value, 1)
        group = _G_GROUPS.get(code)
        if group is None:
            self.bad(col, f"unsupported G code G{_fmt(value)} (supported: G0 G1 G2 G3 G4 G17 G18 G19 G20 G21 "
                          "G90 G91 G90.1 G91.1)")
        elif group in self.groups:
            self.bad(col, f"G{_fmt(value)} and G{_fmt(self.groups[group][0])} on one line: both set the "
                          f"{group} mode")
        else:
            self.groups[group] = (code, col)

    def _m(self, letter: str, value: float, col: int) -> None:
        code = int(value) if value == int(value) else -1
        if code not in M_CODES or (letter == "E" and code not in (67, 68)):
            self.bad(col, f"unsupported code {letter}{_fmt(value)} (supported: M2 M30 M62-M65 M67 M68 "
                          "E67 E68 M100-M104 M115 M116)")
        elif self.m is not None:
            self.bad(col, f"{letter}{code}: one M code per line (M{self.m} is at column {self.m_col})")
        else:
            self.m, self.m_col = code, col

    def take(self, letter: str) -> float | None:
        return self.params.pop(letter, None)

    def integer(self, letter: str, what: str, allowed: Sequence[int] | range, *, default: int | None = None,
                label: str | None = None) -> int | None:
        """An integer parameter from `allowed`; a problem (and None) when absent or not allowed."""
        col = self.cols.get(letter, self.m_col)
        value = self.take(letter)
        if value is None:
            if default is None:
                self.bad(self.m_col, f"{what} needs {letter} ({label or _allowed(allowed)})")
            return default
        if value != int(value) or int(value) not in allowed:
            self.bad(col, f"{letter}{_fmt(value)}: {label or _allowed(allowed)} expected")
            return None
        return int(value)


def _allowed(allowed: Sequence[int] | range) -> str:
    if isinstance(allowed, range):
        return f"an integer {allowed.start}-{allowed.stop - 1}"
    return "one of " + ", ".join(str(a) for a in allowed)


class Interpreter:
    """The modal state of a G-code program, from a start pose (mm, degrees)."""

    def __init__(self, start: Sequence[float]):
        self.position: list[float] = []
        self.place(start)
        self.scale = 1.0  # G21 mm; G20 inch = 25.4
        self.absolute = True  # G90 / G91
        self.arc_absolute = False  # G90.1 / G91.1 (incremental I J K by default)
        self.plane = 17
        self.motion: int | None = None
        self.feed: float | None = None  # mm/s, from F (units per minute)
        self.ended = False

    def place(self, pose: Sequence[float]) -> None:
        """The programmed position is `pose` (mm, degrees; angles as the arm reports them, fp32 and all)."""
        self.position = [float(v) for v in pose[:3]] + [_wrap_deg(float(v)) for v in pose[3:6]]

    def run(self, text: str, line: int) -> tuple[list[Action], list[Problem]]:
        """Lex and interpret one line."""
        words, problems = lex(text, line)
        if not problems:
            return self.block(words, line)
        saved = self._state()
        _, more = self.block(words, line)  # every problem of the line at once: the words it could read too
        self._restore(saved)
        return [], sorted(problems + more, key=lambda p: p.col)

    def _state(self) -> tuple:
        return (list(self.position), self.scale, self.absolute, self.arc_absolute, self.plane, self.motion,
                self.feed, self.ended)

    def _restore(self, saved: tuple) -> None:
        (self.position, self.scale, self.absolute, self.arc_absolute, self.plane, self.motion, self.feed,
         self.ended) = saved

    def block(self, words: Sequence[tuple[str, float, int]], line: int) -> tuple[list[Action], list[Problem]]:
        """The actions of one line, or its problems (then the modal state is as before the line)."""
        b = _Block(line, words)
        if b.problems:
            return [], b.problems
        saved = self._state()
        actions: list[Action] = []
        n = b.take("N")
        if n is not None and (n != int(n) or n < 0):
            b.bad(b.cols["N"], f"N{_fmt(n)}: a line number is a whole number")
        self._modes(b)
        feed = b.take("F")
        if feed is not None:
            speed = feed * self.scale / 60.0
            if not 0.0 < speed <= TCP_SPEED.high:
                b.bad(b.cols["F"], f"F{_fmt(feed)} is {speed:g} mm/s; the Lite 6 moves at above 0 and up to "
                                   f"{TCP_SPEED.high:g} mm/s (F{TCP_SPEED.high * 60 / self.scale:g})")
            else:
                self.feed = speed
        if b.m is not None and b.m not in (2, 30):
            self._m_code(b, actions)
        if "dwell" in b.groups:
            col = b.groups["dwell"][1]
            seconds = b.take("P")
            if seconds is None or seconds < 0:
                b.bad(col, "G4 needs P, the dwell in seconds (0 or more)" if seconds is None
                      else f"G4 P{_fmt(seconds)}: the dwell is 0 or more seconds")
            else:
                actions.append(Action("dwell", line, col, {"seconds": seconds}))
        self._motion(b, actions)
        if b.m in (2, 30):
            actions.append(Action("end", line, b.m_col, {}))
            self.ended = True
        for letter in b.params:
            b.bad(b.cols[letter], f"{letter}{_fmt(b.params[letter])} has no meaning on this line")
        if b.problems:
            self._restore(saved)
            return [], b.problems
        return actions, []

    def _modes(self, b: _Block) -> None:
        g = b.groups
        if "units" in g:
            self.scale = INCH if g["units"][0] == 20 else 1.0
        if "distance" in g:
            self.absolute = g["distance"][0] == 90
        if "arc distance" in g:
            self.arc_absolute = g["arc distance"][0] == 90.1
        if "plane" in g:
            self.plane = int(g["plane"][0])

    def _m_code(self, b: _Block, actions: list[Action]) -> None:
        m, col, line = b.m, b.m_col, b.line
        if m in (62, 63, 64, 65):
            io = b.integer("P", f"M{m}", range(toolio.CONTROLLER_OUTPUTS),
                           label="an output 0-15 (0-7 CO0-CO7, 8-15 DO0-DO7)")
            if io is not None:
                actions.append(Action("digital", line, col, {"io": io, "level": int(m in (62, 64)),
                                                             "sync": m in (62, 63)}))
        elif m in (67, 68):
            io = b.integer("E", f"M{m}", range(toolio.CONTROLLER_ANALOG_OUTPUTS), label="an analog output 0 or 1")
            qcol = b.cols.get("Q", col)
            volts = b.take("Q")
            if volts is None or not 0.0 <= volts <= toolio.CONTROLLER_ANALOG_FULL_SCALE:
                b.bad(qcol, f"M{m} needs Q, the voltage 0-10" if volts is None
                      else f"Q{_fmt(volts)}: the analog output takes 0-10 V")
            elif io is not None:
                actions.append(Action("analog", line, col, {"io": io, "volts": volts, "sync": m == 67}))
        elif m == 100:
            on = b.integer("P", "M100", (0, 1), label="P1 (enable) or P0 (disable)")
            servo = b.integer("Q", "M100", (1, 2, 3, 4, 5, 6, 8), default=8, label="a joint 1-6, or 8 for all")
            if on is not None and servo is not None:
                actions.append(Action("enable", line, col, {"on": on, "servo": servo}))
        elif m in (101, 102):
            actions.append(Action("clear_error" if m == 101 else "clear_warning", line, col, {}))
        elif m == 103:
            mode = b.integer("P", "M103", tuple(codes.MODES), label="a mode " + ", ".join(map(str, codes.MODES)))
            if mode is not None:
                actions.append(Action("mode", line, col, {"mode": mode}))
        elif m == 104:
            state = b.integer("P", "M104", SET_STATES, label="a state 0 (ready), 3 (pause) or 4 (stop)")
            if state is not None:
                actions.append(Action("state", line, col, {"state": state}))
        elif m == 115:
            pin = b.integer("P", "M115", range(toolio.TOOL_OUTPUTS), label="a tool output 0 or 1 (the Lite 6 has "
                                                                           "TO0 and TO1)")
            q = b.integer("Q", "M115", (0, 1, 10, 11), label="Q0/Q1 (with the motion) or Q10/Q11 (at once)")
            if pin is not None and q is not None:
                actions.append(Action("tool", line, col, {"pin": pin, "level": q % 10, "sync": q < 10}))
        elif m == 116:
            pcol = b.cols.get("P", col)
            device = b.take("P")
            q = b.integer("Q", "M116", (0, 1, 10, 11), label="Q0/Q1 (with the motion) or Q10/Q11 (at once)")
            if device is None or device not in END_EFFECTORS:
                b.bad(pcol, "M116 needs P11 (Lite 6 gripper) or P12 (Lite 6 vacuum gripper)" if device is None
                      else f"M116 P{_fmt(device)}: not an end effector of a Lite 6 (P11 gripper, P12 vacuum)")
            elif q is not None:
                name, q0, q1 = END_EFFECTORS[int(device)]
                actions.append(Action("effector", line, col, {"device": name, "action": q1 if q % 10 else q0,
                                                              "sync": q < 10}))

    # -- motion -------------------------------------------------------------------------------
    def _motion(self, b: _Block, actions: list[Action]) -> None:
        axes = [a for a in AXES if a in b.params]
        if "motion" in b.groups:
            self.motion = int(b.groups["motion"][0])
            col = b.groups["motion"][1]
        elif axes:
            col = b.cols[axes[0]]
            if "dwell" in b.groups:
                b.bad(col, "axis words with G4: a dwell does not move")
                return
            if self.motion is None:
                b.bad(col, "axis words but no motion mode: start with G0, G1, G2 or G3")
                return
        else:
            return
        if "dwell" in b.groups:
            b.bad(col, "G4 and a motion code on one line")
            return
        target = list(self.position)
        for a in axes:
            i = AXES.index(a)
            value: float = b.params.pop(a)  # given on this line (axes come from b.params)
            if i < 3:
                value *= self.scale
            target[i] = value if self.absolute else target[i] + value
            if i >= 3:
                target[i] = _wrap_deg(target[i])
        if self.motion in (0, 1):
            speed = RAPID_SPEED if self.motion == 0 else (self.feed if self.feed is not None else _default_feed())
            if axes:
                actions.append(Action("line", b.line, col, {"pose": target, "speed": speed,
                                                            "axes": {a: b.cols[a] for a in axes}}))
            self.position = target
            return
        self._arc(b, col, target, axes, actions)

    def _arc(self, b: _Block, col: int, target: list[float], axes: list[str], actions: list[Action]) -> None:
        g = self.motion
        first, second, normal = PLANES[self.plane]
        start = self.position
        turns_col = b.cols.get("P", col)
        turns = b.take("P")
        radius = b.take("R")
        given = {k: b.take(letter) for k, letter in enumerate(_OFFSET)}
        for a in axes:
            i = AXES.index(a)
            if i >= 3 and abs(target[i] - start[i]) > 1e-9:
                b.bad(b.cols[a], f"{a} on an arc: the tool keeps its orientation along G{g} (move it with G0/G1)")
                return
            if i == normal and abs(target[i] - start[i]) > 1e-9:
                b.bad(b.cols[a], f"{a} changes along the arc's axis: helical arcs are not supported "
                                 f"(the arc is in the {_PLANE_NAMES[self.plane]} plane)")
                return
        if turns is None:
            turns = 1.0
        if turns != int(turns) or turns < 1:
            b.bad(turns_col, f"P{_fmt(turns)}: the number of turns is a whole number, 1 or more")
            return
        offsets = {}
        for k, letter in enumerate(_OFFSET):
            value = given[k]
            if value is None:
                continue
            if k == normal:
                b.bad(b.cols[letter], f"{letter} is not an offset in the {_PLANE_NAMES[self.plane]} plane")
                return
            offsets[k] = value * self.scale
        s = (start[first], start[second])
        e = (target[first], target[second])
        if radius is not None:
            if offsets:
                b.bad(b.cols["R"], "R and I/J/K on one arc: give the radius or the centre")
                return
            center = self._center_from_radius(b, s, e, radius * self.scale, g == 2)
        elif offsets:
            if self.arc_absolute:
                center = (offsets.get(first, start[first]), offsets.get(second, start[second]))
            else:
                center = (s[0] + offsets.get(first, 0.0), s[1] + offsets.get(second, 0.0))
        else:
            b.bad(col, f"G{g} needs R (the radius) or the centre offsets "
                       f"{_OFFSET[first]}/{_OFFSET[second]}")
            return
        if center is None:
            return
        r0 = math.dist(s, center)
        r1 = math.dist(e, center)
        if r0 < 1e-6:
            b.bad(col, "the arc's centre is at its start point")
            return
        if abs(r0 - r1) > RADIUS_TOLERANCE:
            b.bad(col, f"the end point is not on the arc: {r1:.3f} mm from the centre, the start {r0:.3f} mm")
            return
        a0 = math.atan2(s[1] - center[1], s[0] - center[0])
        a1 = math.atan2(e[1] - center[1], e[0] - center[0])
        direction = -1.0 if g == 2 else 1.0
        sweep = ((a1 - a0) * direction) % (2 * math.pi)
        if sweep < 1e-9 or math.dist(s, e) < 1e-6:
            sweep = 2 * math.pi
        total = sweep + (turns - 1) * 2 * math.pi
        speed = self.feed if self.feed is not None else _default_feed()

        def at(angle: float) -> list[float]:
            p = list(start)
            p[first] = center[0] + r0 * math.cos(a0 + direction * angle)
            p[second] = center[1] + r0 * math.sin(a0 + direction * angle)
            return p

        if sweep >= 2 * math.pi - 1e-9:
            via, end = at(2 * math.pi / 3), at(4 * math.pi / 3)
        else:
            via, end = at(sweep / 2), list(target)
        center3 = list(start[:3])
        center3[first], center3[second] = center
        actions.append(Action("arc", b.line, col, {
            "start": list(start), "via": via, "end": end, "target": list(target), "center": center3,
            "radius": r0, "sweep": total, "percent": total / (2 * math.pi) * 100.0, "speed": speed,
            "clockwise": g == 2, "plane": self.plane, "axes": {a: b.cols[a] for a in axes}}))
        self.position = list(target)

    @staticmethod
    def _center_from_radius(b: _Block, s, e, radius: float, clockwise: bool):
        d = math.dist(s, e)
        if d < 1e-9:
            b.bad(b.cols["R"], "a full circle cannot be given by R: use I/J/K for the centre")
            return None
        half = d / 2
        if abs(radius) < half - RADIUS_TOLERANCE:
            b.bad(b.cols["R"], f"R{_fmt(radius)}: the end point is {d:.3f} mm away, more than the diameter")
            return None
        h = math.sqrt(max(0.0, radius * radius - half * half))
        ux, uy = (e[0] - s[0]) / d, (e[1] - s[1]) / d
        left = (-uy, ux)
        # counter-clockwise with a positive R (at most half a circle): the centre is left of the chord
        sign = (1.0 if not clockwise else -1.0) * (1.0 if radius > 0 else -1.0)
        return (s[0] + ux * half + sign * h * left[0], s[1] + uy * half + sign * h * left[1])


def _default_feed() -> float:
    from .units import DEFAULT_TCP_SPEED

    return DEFAULT_TCP_SPEED


def arc_points(action: Action, step_deg: float = 5.0) -> list[list[float]]:
    """Points along an arc action (at most `step_deg` apart, and its ends), for workspace checks."""
    v = action.values
    first, second, _ = PLANES[v["plane"]]
    c, r, start = v["center"], v["radius"], v["start"]
    a0 = math.atan2(start[second] - c[second], start[first] - c[first])
    direction = -1.0 if v["clockwise"] else 1.0
    extent = min(v["sweep"], 2 * math.pi)
    n = max(2, int(math.degrees(extent) / step_deg) + 1)
    points = []
    for k in range(n + 1):
        angle = a0 + direction * extent * k / n
        p = list(start)
        p[first] = c[first] + r * math.cos(angle)
        p[second] = c[second] + r * math.sin(angle)
        points.append(p)
    return points


# -- protocol requests ------------------------------------------------------------------------------
def _pose(p: Sequence[float]) -> tuple[float, ...]:
    return (p[0], p[1], p[2], p[3] * DEG, p[4] * DEG, p[5] * DEG)


def requests(action: Action, acc: float, sync_field: bool = True) -> list[tuple[str, dict]]:
    """The (register, params) that perform `action`, in wire units (docs/PROTOCOL.md §16).

    `sync_field` is False for firmware before 2.4.101, whose IO writes have no sync byte
    (they then always wait for the motion)."""
    v, kind = action.values, action.kind
    sync = (lambda on: {"sync": 1 if on else 0}) if sync_field else (lambda on: {})
    if kind == "line":
        return [("move_line", {"pose": _pose(v["pose"]), "speed": v["speed"], "acc": acc, "mvtime": 0.0,
                               "radius": -1.0, "coord": 0, "is_axis_angle": 0, "only_check_type": 0})]
    if kind == "arc":
        return [("move_circle", {"pose1": _pose(v["via"]), "pose2": _pose(v["end"]), "speed": v["speed"],
                                 "acc": acc, "mvtime": 0.0, "percent": v["percent"], "coord": 0,
                                 "is_axis_angle": 0, "only_check_type": 0})]
    if kind == "dwell":
        return [("sleep_instt", {"seconds": v["seconds"]})]
    if kind == "digital":
        return [("cgpio_set_digit", {**toolio.controller_output_words(v["io"], v["level"]), **sync(v["sync"])})]
    if kind == "analog":
        register = "cgpio_set_analog1" if v["io"] == 0 else "cgpio_set_analog2"
        return [(register, {"raw": toolio.analog_to_raw(v["volts"]), **sync(v["sync"])})]
    if kind in ("tool", "effector"):
        pins: tuple[tuple[int, int], ...]
        if kind == "tool":
            pins = ((v["pin"], v["level"]),)
        else:
            pins = tuple(enumerate(toolio.GRIPPER_OUTPUTS[v["action"]]))
        return [("tgpio_w16b", {"host_id": toolio.TOOL_HOST, "addr": toolio.TOOL_OUT_ADDR,
                                "value": float(toolio.tool_output_word(toolio.TOOL_OUTPUT_BITS[pin], level)),
                                **sync(v["sync"])}) for pin, level in pins]
    if kind == "enable":
        return [("motion_en", {"servo_id": v["servo"], "enable": v["on"]})]
    if kind == "clear_error":
        return [("clean_err", {})]
    if kind == "clear_warning":
        return [("clean_war", {})]
    if kind == "mode":
        return [("set_mode", {"mode": v["mode"], "detection": 0})]
    if kind == "state":
        return [("set_state", {"state": v["state"]})]
    return []  # "end"


QUEUED = frozenset(("line", "arc", "dwell"))  # actions that join the motion queue
