"""Validate a whole recipe (and everything it calls) before anything runs, into a `Plan`.

Validation is expansion: every repeat is unrolled and every call inlined,
with expressions evaluated over `vars` and loop variables, so each concrete
value is range-checked and the runner gets a flat list of steps. Control
flow that depends on the arm compiles around the steps (recipe/control.py,
recipe/program.py); every branch, handler and procedure is still read and
checked. Every problem is collected; `RecipeInvalid` carries them all, and
`format_problems` shows each as `file:line:column: message` with the line
and a caret.
"""

from __future__ import annotations

import hashlib
import math
import os
import stat
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from ..app.values import DEGREES, RADIANS, Units
from ..errors import BadInput
from . import (
    control,
    vocab,  # noqa: F401  (registers every action)
)
from . import fields as F
from .expr import Number
from .loader import Map, Node, Scalar, Seq, kind_of, load
from .model import Mark, Op, Plan, RecipeInvalid
from .program import Dyn
from .steps import settings
from .targets import Defaults, PoseTable, speed_checks
from .vocabulary import ACTIONS

TOP_KEYS = ("version", "name", "description", "robot", "units", "defaults", "setup", "poses", "vars",
            "procedures", "on_error", "finally", "on", "stop_when", "unattended", "max_resumes", "scene", "steps")
STRUCTURE = ("repeat", "call", *control.CONSTRUCTS)
MAX_STEPS = 1_000_000
MAX_CALL_DEPTH = 16
MAX_WORK = 2_000_000  # steps read, repeat rounds and calls while expanding, empty ones too
CALL_WORK = 100  # a call reads the callee's vars, poses and setup again: it counts as this many steps
MAX_FILE_BYTES = 1 << 20  # one recipe file
MAX_TOTAL_BYTES = 8 << 20  # every file a recipe reads, together


class _TooLarge(Exception):
    pass


class Scope(dict):
    """Names to numbers; `broken` names had a bad value (already reported): uses stay quiet.

    A run-time variable is a `Dyn` here and reads as the value it starts with."""

    def __init__(self, *args, broken: frozenset[str] = frozenset()):
        super().__init__(*args)
        self.broken = broken
        self.dynamic = any(type(v) is Dyn for v in self.values())

    def __getitem__(self, name: str) -> Number:
        v = dict.__getitem__(self, name)
        return v.initial if type(v) is Dyn else v

    def get(self, name: str, default=None):
        return self[name] if name in self else default

    def with_name(self, name: str, value: Number | Dyn) -> Scope:
        out = Scope(self, broken=self.broken)
        dict.__setitem__(out, name, value)
        out.dynamic = self.dynamic or type(value) is Dyn
        return out


@dataclass
class RecipeFile:
    path: Path
    display: str
    root: Map
    name: str
    robot: str | None
    units: Units
    defaults: Defaults
    var_names: dict[str, Scalar] = field(default_factory=dict)
    procedures: dict[str, tuple[Scalar, Node]] = field(default_factory=dict)
    assigned: dict[str, Scalar] = field(default_factory=dict)  # names some step sets: run-time variables
    scene: Any = None  # its own keep-out volumes (recipe/scene.py), the top file's only


@dataclass
class Frame:
    """A recipe file being expanded: its names in scope and how we got here."""

    file: RecipeFile
    scope: Scope
    poses: PoseTable
    calls: tuple[Mark, ...] = ()
    stack: tuple[Path, ...] = ()

    @property
    def units(self) -> Units:
        return self.file.units

    @property
    def defaults(self) -> Defaults:
        return self.file.defaults


def display_path(path: Path) -> str:
    """Relative to the working directory when the file is below it, else absolute."""
    try:
        rel = os.path.relpath(path)
    except ValueError:
        return str(path)
    return rel if not rel.startswith("..") else str(path)


class Expander:
    def __init__(self) -> None:
        self.problems = F.Problems()
        self.sources: dict[str, str] = {}
        self.files: dict[Path, RecipeFile | None] = {}
        self.data: dict[Path, str] = {}  # data files steps read (read_data)
        self.digest = hashlib.sha256()
        self.count = 0
        self.out: list = []  # the code being compiled: Ops and program.py's instructions
        self.too_large: Mark | None = None
        self.initial: dict[str, Number] = {}  # run-time variables' store keys and first values
        self.loops: list[control.LoopContext] = []  # the loops `break` and `continue` may leave
        self.loop_depth = 0  # loops around here, across calls (0: the next loop is outermost)
        self.handler: str | None = None  # on_error / finally / on while one is compiled
        self.procs: tuple[str, ...] = ()  # the procedures being expanded (a cycle is refused)
        self.parts: tuple = ()  # how we got here, for checkpoint paths (program.describe_path)
        self.trail: tuple = ()
        self.runtime_loops: list = []
        self.top: RecipeFile | None = None
        self.names: dict[int, frozenset[str]] = {}  # the names each step node uses (control.uses_dyn)
        self.too_large_why = f"the recipe expands to more than {MAX_STEPS:,} steps"
        self.work = 0
        self.bytes_read = 0

    # -- files --------------------------------------------------------------------------
    def read(self, path: Path, at: Mark | None) -> RecipeFile | None:
        if path in self.files:
            return self.files[path]
        display = display_path(path)
        text = self._text_or_problem(path, at)
        if text is None:
            self.files[path] = None
            return None
        self.sources[display] = text
        self.digest.update(f"{path.name}\0{len(text)}\0".encode() + text.encode())
        root, problems = load(text, display)
        self.problems.extend(problems)
        self.files[path] = rf = self._header(path, display, root) if root is not None else None
        return rf

    def read_data(self, path: Path, at: Mark) -> str | None:
        """A data file a step reads (a CSV of servo targets): bounded like a recipe file, and part
        of the digest, so a changed one cannot be resumed; None after a problem at `at`."""
        if path in self.data:
            return self.data[path]
        text = self._text_or_problem(path, at)
        if text is None:
            return None
        self.digest.update(f"{path.name}\0{len(text)}\0".encode() + text.encode())
        self.data[path] = text
        return text

    def _text_or_problem(self, path: Path, at: Mark | None) -> str | None:
        """The file's text, or None after a problem at `at` (BadInput without one: the top file)."""
        try:
            return self._read_text(path)
        except (OSError, UnicodeDecodeError, ValueError) as exc:
            reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
            if at is None:
                raise BadInput(f"cannot read {display_path(path)}: {reason}") from None
            self.problems.add(at, f"cannot read {display_path(path)}: {reason}")
            return None

    def _read_text(self, path: Path) -> str:
        """A regular file of at most MAX_FILE_BYTES (a FIFO would block, /dev/zero never end)."""
        info = os.stat(path)
        if not stat.S_ISREG(info.st_mode):
            raise ValueError("not a regular file")
        with open(path, "rb") as f:
            data = f.read(MAX_FILE_BYTES + 1)
        if len(data) > MAX_FILE_BYTES:
            raise ValueError(f"larger than {MAX_FILE_BYTES // 1024} KiB")
        self.bytes_read += len(data)
        if self.bytes_read > MAX_TOTAL_BYTES:
            raise ValueError(f"the files read come to more than {MAX_TOTAL_BYTES >> 20} MiB")
        return data.decode("utf-8")

    def spend(self, mark: Mark, units: int = 1) -> None:
        """Units of expansion work; too much of it ends validation (empty repeats count too)."""
        self.work += units
        if self.work > MAX_WORK:
            self.too_large = mark
            self.too_large_why = (f"the recipe takes more than {MAX_WORK:,} steps, repeat rounds and calls "
                                  "to expand (empty ones count too)")
            raise _TooLarge

    def afford(self, mark: Mark, times: int, body: Node | None) -> None:
        """Refuse a repeat before expanding it when `times` rounds of at least what its body
        costs (least_work) pass MAX_WORK: `times: 1e15` is refused at once, in no memory."""
        need = times * (1 + least_work(body))
        if self.work + need > MAX_WORK:
            self.too_large = mark
            self.too_large_why = (f"repeat: {times:,} rounds, each taking at least {need // times:,} steps and "
                                  "repeat rounds to expand (empty ones count too): more than the "
                                  f"{MAX_WORK:,} a recipe may take; refused before expanding")
            raise _TooLarge

    def _header(self, path: Path, display: str, root: Node) -> RecipeFile | None:
        p = self.problems
        m = F.mapping(p, root, "a recipe", ("version", "steps"), TOP_KEYS[1:-1])
        if m is None:
            return None
        version = m.get("version")
        if version is not None and not (isinstance(version, Scalar) and version.value == 1
                                        and not isinstance(version.value, bool)):
            p.add(version.mark, f"version: this lite6 reads recipe version 1, got {kind_of(version)}")
        name = F.text(p, m.get("name"), "name") if m.get("name") is not None else None
        robot = F.text(p, m.get("robot"), "robot") if m.get("robot") is not None else None
        if m.get("description") is not None:
            F.text(p, m.get("description"), "description")
        units = self._units(m.get("units"))
        rf = RecipeFile(path, display, m, name or path.stem, robot, units, self._defaults(m.get("defaults"), units))
        if self.top is None:  # the recipe run, not a file it calls
            from . import scene

            rf.scene = scene.read(p, m.get("scene"), path)
        rf.procedures = control.procedures(self, m.get("procedures"))
        rf.assigned = control.assigned_names(m)
        vars_node = m.get("vars")
        if vars_node is not None and F.mapping(p, vars_node, "vars") is not None:
            assert isinstance(vars_node, Map)
            rf.var_names = {name: key for name, (key, _) in vars_node.entries.items()}
        return rf

    def _units(self, node: Node | None) -> Units:
        if node is None:
            return DEGREES
        m = F.mapping(self.problems, node, "units", (), ("angles",))
        angles = F.choice(self.problems, m.get("angles"), "angles", ("deg", "rad")) \
            if m is not None and m.get("angles") is not None else "deg"
        return RADIANS if angles == "rad" else DEGREES

    def _defaults(self, node: Node | None, units: Units) -> Defaults:
        out = Defaults()
        if node is None:
            return out
        keys = ("speed", "acc", "joint_speed", "joint_acc", "radius")
        m = F.mapping(self.problems, node, "defaults", (), keys)
        if m is None:
            return out
        joint_speed, joint_acc = speed_checks(units, joint=True)
        tcp_speed, tcp_acc = speed_checks(units, joint=False)
        from ..app import values as A

        checks = {"speed": tcp_speed, "acc": tcp_acc, "joint_speed": joint_speed, "joint_acc": joint_acc,
                  "radius": A.radius}
        for name, (_, value) in m.entries.items():
            if name not in checks:
                continue
            v = F.number(self.problems, value, {}, name)
            wire = F.checked(self.problems, value.mark, checks[name], v, name) if v is not None else None
            if wire is not None:
                setattr(out, name, wire)
        return out

    def scope_of(self, rf: RecipeFile, overrides: dict[str, Number]) -> Scope:
        """The file's vars, in order, each a number or an expression over the ones before it."""
        scope, broken = Scope(), set()
        node = rf.root.get("vars")
        for name, (key, value) in (node.entries.items() if isinstance(node, Map) else ()):
            if not name.isidentifier():
                self.problems.add(key.mark, f"var name '{name}' is not a name (letters, digits and _)")
                continue
            if name in overrides:
                scope[name] = overrides[name]
                continue
            v = F.number(self.problems, value, Scope(scope, broken=frozenset(broken)), f"var '{name}'")
            if v is None:
                broken.add(name)
            else:
                scope[name] = v
        return self.dynamic_vars(rf, scope, broken, rf.assigned)

    def dynamic_vars(self, rf: RecipeFile, scope: dict, broken: set, names: dict, tag: str = "") -> Scope:
        """The names some step sets become run-time variables, starting from their vars: value (or 0)."""
        for name in names:
            if name in broken:
                continue
            key = f"{rf.path.name}{tag}:{name}"
            first = scope[name] if name in scope and not isinstance(scope[name], Dyn) else 0
            scope[name] = Dyn(key, first)
            self.initial[key] = first
        return Scope(scope, broken=frozenset(broken))

    # -- expansion ------------------------------------------------------------------------
    def emit(self, frame: Frame, op: Op) -> None:
        if frame.calls:
            op.calls = frame.calls
        op.trail = self.trail
        self.out.append(op)
        self.count += 1
        if self.count > MAX_STEPS:
            self.too_large = op.mark
            raise _TooLarge

    def control(self, instruction):
        """Append a control instruction; its index (for jumps to patch)."""
        self.out.append(instruction)
        return len(self.out) - 1

    def enter(self, part: object | None, context: str | None = None) -> tuple:
        """Push a path part (and a new innermost name); the state `leave` restores."""
        saved = self.parts, self.trail
        if part is not None:
            self.parts = self.parts + (part,)
        name = context if context is not None else (self.trail[-1] if self.trail else "?")
        self.trail = self.parts + (name,)
        return saved

    def leave(self, saved: tuple) -> None:
        self.parts, self.trail = saved

    def frame_for(self, rf: RecipeFile, overrides: dict[str, Number], calls: tuple[Mark, ...],
                  stack: tuple[Path, ...]) -> Frame:
        scope = self.scope_of(rf, overrides)
        return Frame(rf, scope, PoseTable(self.problems, rf.root.get("poses"), scope, rf.units), calls,
                     stack + (rf.path,))

    def setup(self, frame: Frame) -> Op | None:
        node = frame.file.root.get("setup")
        if node is None:
            return None
        built = settings(self, frame, node, "setup")
        if not built:
            return None
        mark = frame.file.root.entries["setup"][0].mark
        return Op("set", {"settings": built}, mark, "setup " + ", ".join(s[0] for s in built), frame.calls)

    def steps(self, frame: Frame, node: Node | None) -> None:
        if node is None:
            return
        if not isinstance(node, Seq):
            self.problems.add(node.mark, f"steps: expected a list of steps, got {kind_of(node)}")
            return
        for item in node.items:
            self.step(frame, item)

    def step(self, frame: Frame, node: Node) -> None:
        p = self.problems
        self.spend(node.mark)
        if isinstance(node, Scalar) and isinstance(node.value, str) and node.value in control.BARE:
            node = Map(node.mark, {node.value: (node, Scalar(node.mark, None, ""))})  # `- break`
        if not isinstance(node, Map) or not node.entries:
            p.add(node.mark, f"a step is a mapping with one action (e.g. `- wait: 1`), got {kind_of(node)}")
            return
        entries = list(node.entries.values())
        key, value = entries[0]
        if len(entries) > 1:
            extra = entries[1][0]
            p.add(extra.mark, f"a step has exactly one action; '{key.text}' and '{extra.text}' are two "
                  f"(options go inside the action, e.g. {key.text}: {{to: ..., speed: ...}})")
        if key.text == "repeat":
            self.repeat(frame, value, key)
        elif key.text == "call":
            self.call(frame, value, key)
        elif key.text in control.CONSTRUCTS:
            control.CONSTRUCTS[key.text](self, frame, value, key)
        elif key.text in ACTIONS:
            before = len(self.out)
            ACTIONS[key.text].read(self, frame, value, key)
            if frame.scope.dynamic and len(self.out) > before and control.uses_dyn(value, frame.scope, self.names):
                self.out[-1].reread = (ACTIONS[key.text].read, frame, value, key)  # its values: at run time
        else:
            known = [*ACTIONS, *STRUCTURE]
            hint = F.suggest(key.text, known) or f" (one of: {', '.join(known)})"
            p.add(key.mark, f"unknown action '{key.text}'{hint}")

    def repeat(self, frame: Frame, node: Node, key: Scalar) -> None:
        p = self.problems
        if isinstance(node, Map) and ("until" in node.entries or "max" in node.entries
                                      or (node.get("times") is not None and control.uses_dyn(node.get("times"),
                                                                                             frame.scope))):
            control.repeat_at_run_time(self, frame, node, key)
            return
        m = F.mapping(p, node, "repeat", ("times", "steps"), ("as", "until", "max"))
        if m is None:
            return
        times = F.integer(p, m.get("times"), frame.scope, "times", 0) if "times" in m.entries else None
        var = None
        as_node = m.get("as")
        if as_node is not None:
            var = F.text(p, as_node, "as")
            if var is not None and not var.isidentifier():
                p.add(as_node.mark, f"as: '{var}' is not a name (letters, digits and _)")
                var = None
            elif var is not None and var in frame.scope:
                p.add(as_node.mark, f"as: '{var}' is already a var or an outer loop variable")
                var = None
        body = m.get("steps")
        if isinstance(body, Seq) and not body.items:
            times = 0  # nothing to repeat: one pass finds any problem
        if times:
            self.afford(key.mark, times, body)
        ctx = control.LoopContext()
        outermost = self.loop_depth == 0 and self.handler is None
        self.loops.append(ctx)
        self.loop_depth += 1
        site = f"{self.trail[-1] if self.trail else '?'}:{key.mark.line}"
        try:
            if times is None or times == 0:  # still check the body once, keeping nothing
                kept, self.out = self.out, []
                self.steps(replace(frame, scope=frame.scope.with_name(var, 0)) if var else frame, body)
                self.count -= sum(1 for op in self.out if type(op) is Op)
                self.out = kept
                return
            after = []
            for i in range(times):
                self.spend(m.mark)
                saved = self.enter(site)
                self.enter(f"repeat {i + 1} of {times}")
                self.steps(replace(frame, scope=frame.scope.with_name(var, i)) if var else frame, body)
                self.leave(saved)
                ctx.close_iteration(self.out)
                if outermost:
                    self.control(control.CycleEnd())
            after = ctx.breaks
            for jump in after:
                jump.target = len(self.out)
        finally:
            self.loops.pop()
            self.loop_depth -= 1

    def call(self, frame: Frame, node: Node, key: Scalar) -> None:
        p = self.problems
        overrides_node: Map | None = None
        if (isinstance(node, Map) and "procedure" in node.entries) or (
                isinstance(node, Scalar) and isinstance(node.value, str) and node.value in frame.file.procedures):
            control.call_procedure(self, frame, node, key)
            return
        if isinstance(node, Map):
            m = F.mapping(p, node, "call", ("file",), ("vars",))
            if m is None or m.get("file") is None:
                return
            file_node = m.get("file")
            vars_node = m.get("vars")
            if vars_node is not None:
                overrides_node = F.mapping(p, vars_node, "call vars")
        else:
            file_node = node
        name = F.text(p, file_node, "call")
        if name is None:
            return
        if "\0" in name:
            p.add(file_node.mark, "call: a file name cannot hold a NUL character")
            return
        self.spend(file_node.mark, CALL_WORK)
        path = (frame.file.path.parent / name).resolve()
        if file_node is node and frame.file.procedures and not path.exists():
            hint = F.suggest(name, frame.file.procedures)  # `call: pik` meant the procedure pick
            if hint:
                p.add(file_node.mark, f"call: no procedure '{name}' in {frame.file.display} and no file of "
                      f"that name{hint}")
                return
        if path in frame.stack:
            chain = " -> ".join(display_path(s) for s in (*frame.stack, path))
            p.add(file_node.mark, f"include cycle: {chain}")
            return
        if len(frame.stack) >= MAX_CALL_DEPTH:
            p.add(file_node.mark, f"calls nest deeper than {MAX_CALL_DEPTH} files")
            return
        rf = self.read(path, file_node.mark)
        if rf is None:
            return
        overrides: dict[str, Number] = {}
        for var, (vkey, value) in (overrides_node.entries.items() if overrides_node else ()):
            if var not in rf.var_names:
                p.add(vkey.mark, f"{rf.display} has no var '{var}'{F.suggest(var, rf.var_names)}")
                continue
            v = F.number(p, value, frame.scope, f"var '{var}'")
            if v is not None:
                overrides[var] = v
        outer, p.context = p.context, f" (called from {key.mark.where})"
        loops, self.loops = self.loops, []  # break and continue do not leave a called file
        saved = self.enter(f"{self.trail[-1] if self.trail else '?'}:{key.mark.line}", rf.path.stem)
        try:
            callee = self.frame_for(rf, overrides, frame.calls + (key.mark,), frame.stack)
            control.only_at_the_top(self, rf)
            op = self.setup(callee)
            if op is not None:
                self.emit(callee, op)
            self.steps(callee, rf.root.get("steps"))
        finally:
            p.context = outer
            self.loops = loops
            self.leave(saved)


def least_work(node: Node | None, depth: int = 0) -> int:
    """The least expansion work (Expander.spend) a list of steps takes, read from its text: one per
    step, a repeat whose `times` is written as a number that many rounds of its body, a call
    CALL_WORK. A lower bound (what cannot be read counts as nothing), so refusing on it is safe."""
    if not isinstance(node, Seq) or depth > 64:
        return 0
    total = 0
    for item in node.items:
        total += 1
        entries = list(item.entries.values()) if isinstance(item, Map) else []
        if not entries:
            continue
        key, value = entries[0]
        if key.text == "call":
            total += CALL_WORK
        elif key.text == "repeat" and isinstance(value, Map) and "until" not in value.entries:
            times = value.get("times")
            n = times.value if isinstance(times, Scalar) else None
            body = value.get("steps")
            if (isinstance(n, (int, float)) and not isinstance(n, bool) and math.isfinite(n) and n >= 1
                    and isinstance(body, Seq) and body.items):  # an empty body is not repeated
                total += int(n) * (1 + least_work(body, depth + 1))
        if total > MAX_WORK:
            return total  # enough to refuse: the rest need not be read
    return total


def validate(path: str | Path) -> Plan:
    """The recipe at `path` as a Plan, or RecipeInvalid with every problem (BadInput if unreadable)."""
    top = Path(path).resolve()
    x = Expander()
    rf = x.read(top, None)
    setup: list[Op] = []
    extra: dict = {}
    if rf is not None:
        x.top = rf
        x.enter(None, rf.path.stem)
        frame = x.frame_for(rf, {}, (), ())
        try:
            op = x.setup(frame)
            if op is not None:
                setup.append(op)
            x.steps(frame, rf.root.get("steps"))
            extra = control.top_level(x, frame)
        except _TooLarge:
            assert x.too_large is not None
            x.problems.add(x.too_large, x.too_large_why)
    if x.problems.items or rf is None:
        order = {name: i for i, name in enumerate(x.sources)}
        problems = sorted(x.problems.items, key=lambda q: (order.get(q.mark.file, 0), q.mark.line, q.mark.column))
        raise RecipeInvalid(problems, x.sources)
    code = x.out
    steps = [op for op in code if type(op) is Op]
    return Plan(top, rf.name, rf.robot, setup, steps, x.digest.hexdigest(), list(x.sources), code=code,
                initial=x.initial, loops=x.runtime_loops, scene=rf.scene, **extra)


def format_problems(exc: RecipeInvalid) -> str:
    """Each problem as `file:line:column: message`, the line itself, and a caret under the column."""
    lines = []
    for problem in exc.problems:
        m = problem.mark
        lines.append(f"{m}: {problem.message}")
        source = exc.sources.get(m.file, "").splitlines()
        if 0 < m.line <= len(source):
            text = source[m.line - 1]
            lines.append(f"  {text}")
            lines.append("  " + " " * min(m.column - 1, len(text)) + "^")
    return "\n".join(lines)


def load_plan(path: str | Path) -> Plan:
    """validate(), with every problem in one BadInput (exit 2) for the commands."""
    try:
        return validate(path)
    except RecipeInvalid as exc:
        n = len(exc.problems)
        raise BadInput(f"{display_path(Path(path).resolve())} is not a valid recipe "
                       f"({n} problem{'s' if n != 1 else ''}):\n{format_problems(exc)}",
                       details=[{"file": p.mark.file, "line": p.mark.line, "column": p.mark.column,
                                 "message": p.message} for p in exc.problems]) from None
