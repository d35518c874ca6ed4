"""What a validated recipe is: marks into the source, problems, and the flat list of steps.

Validation expands every repeat and call into `Op`s with concrete values in
wire units (mm, rad), so the runner, the checker and the estimator only ever
see plain data, and "step n of N" counts these. Control flow that depends on
the arm (`if`, `while`, variables a step sets) is compiled around them into
`Plan.code` (recipe/program.py); a straight-line recipe's code is its steps.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any


@dataclass(frozen=True, slots=True)
class Mark:
    """A place in a recipe file; line and column count from 1."""

    file: str
    line: int
    column: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"

    @property
    def where(self) -> str:
        return f"{self.file}:{self.line}"

    def shifted(self, columns: int) -> Mark:
        return Mark(self.file, self.line, self.column + columns)


@dataclass(frozen=True, slots=True)
class Problem:
    mark: Mark
    message: str


class RecipeInvalid(Exception):
    """The recipe did not validate; `problems` holds every error found, in file order."""

    def __init__(self, problems: list[Problem], sources: dict[str, str]):
        super().__init__(f"{len(problems)} problem(s)")
        self.problems = problems
        self.sources = sources


@dataclass(slots=True)
class Op:
    """One step to run: an action and its concrete arguments (wire units)."""

    action: str
    args: dict[str, Any]
    mark: Mark
    label: str
    calls: tuple[Mark, ...] = ()  # the `call:` steps that led here, outermost first
    blend: bool = False  # a move with a blend radius: the next move is queued behind it
    index: int = -1  # its place in Plan.steps (-1 in a handler)
    pc: int = -1  # its place in the code it belongs to
    trail: tuple = ()  # the loops and calls around it, outermost first (program.describe_path)
    reread: Any = None  # (reader, frame, node, key) when its values depend on run-time variables

    @property
    def where(self) -> str:
        return self.mark.where

    def describe(self) -> dict[str, Any]:
        out: dict[str, Any] = {"action": self.action, "label": self.label, "file": self.mark.file,
                               "line": self.mark.line}
        if self.calls:
            out["called_from"] = [m.where for m in self.calls]
        return out


@dataclass
class Plan:
    """A validated recipe: settings to apply first, then the steps, and what it was made from."""

    path: Path
    name: str
    robot: str | None
    setup: list[Op]
    steps: list[Op]
    digest: str  # sha256 over every file the recipe reads: a changed recipe cannot be resumed
    files: list[str] = field(default_factory=list)
    code: list[Any] = field(default_factory=list)  # steps and control instructions (program.py)
    initial: dict[str, Any] = field(default_factory=dict)  # run-time variables and their first values
    handlers: dict[str, list[Any]] = field(default_factory=dict)  # on_error / finally code
    events: list[Any] = field(default_factory=list)  # program.Event: input events between steps
    stop_input: Any = None  # program.Watch: a controller input that asks for a stop at cycle end
    unattended: bool = False
    max_resumes: int = 3  # on_error's resumes at one step in a row (control.DEFAULT_MAX_RESUMES)
    units: Any = None  # the recipe's angle unit (app.values.Units): what pose() and joint() read in
    loops: list[Any] = field(default_factory=list)  # program.LoopInfo of every run-time loop
    scene: Any = None  # the recipe's own keep-out volumes (kinematics.keepout.Scene), recipe/scene.py

    def __post_init__(self) -> None:
        if not self.code:
            self.code = list(self.steps)
        for i, op in enumerate(self.steps):
            op.index = i
        for code in (self.code, *self.handlers.values(), *(e.code for e in self.events)):
            for pc, op in enumerate(code):
                if type(op) is Op:
                    op.pc = pc
