"""What a validated recipe is: marks into the source, problems, and the flat list of steps.

Validation expands every repeat and call into `Op`s with concrete values in
wire units (mm, rad), so the runner, the checker and the estimator only ever
see plain data, and "step n of N" counts these.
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
