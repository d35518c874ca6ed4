"""The control instructions a recipe compiles to around its steps, and the run-time variables.

Validation turns `if`, `while`, `until`, `forever`, `repeat: {until:}`,
`break`, `continue`, `stop` and the steps that set variables into a flat
list: `Op`s (actions) with these between them, jumping by index. A
`repeat: {times: N}` over values known before the run is still unrolled, so
a straight-line recipe compiles to its steps and nothing else.

A variable some step sets (`set_var`, `count`, `read`, a loop's counter)
lives in the run's store under a key; in a validation `Scope` it is a `Dyn`
that reads as its first value, so every step is still checked, and a step
whose values use one is read again, with the store, when it runs.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

from .expr import Expr, Number
from .model import Mark


@dataclass(frozen=True, slots=True)
class Dyn:
    """A run-time variable in a validation scope: its store key and the value it starts with."""

    key: str
    initial: Number


class Bound(Mapping):
    """A validation scope seen at run time: each `Dyn` reads from the run's store."""

    __slots__ = ("static", "store", "broken")

    def __init__(self, static: dict, store: Mapping[str, Any]):
        self.static, self.store = static, store
        self.broken = getattr(static, "broken", frozenset())

    def __getitem__(self, name: str) -> Any:
        v = dict.__getitem__(self.static, name)
        return self.store[v.key] if type(v) is Dyn else v

    def __iter__(self) -> Iterator[str]:
        return iter(self.static)

    def __len__(self) -> int:
        return len(self.static)

    def __contains__(self, name: object) -> bool:
        return name in self.static


@dataclass(slots=True)
class LoopInfo:
    """A loop that runs a number of times known only at run time (for check and the estimate)."""

    kind: str  # while, until, forever, repeat
    mark: Mark
    key: str  # the store key of its iteration count
    max: int | None
    counted: bool = False  # repeat: {times:} over run-time values (it ends by itself)


@dataclass(slots=True)
class Jump:
    target: int = -1


@dataclass(slots=True)
class Branch:
    """Evaluate `cond`; jump to `target` when its truth equals `jump_if`, else carry on."""

    cond: Expr
    scope: dict
    mark: Mark
    target: int = -1
    jump_if: bool = False


@dataclass(slots=True)
class Assign:
    """set_var, count and read: the store key gets the value of `expr` (which may read the arm)."""

    key: str
    expr: Expr
    scope: dict
    mark: Mark
    label: str


@dataclass(slots=True)
class LoopStart:
    key: str


@dataclass(slots=True)
class LoopNext:
    """One more iteration: count it; past `info.max` the run fails (rehearsal leaves the loop at `end`)."""

    info: LoopInfo
    end: int = -1
    index_key: str | None = None  # repeat's `as:` variable (0, 1, ...)


@dataclass(slots=True)
class CycleEnd:
    """The end of one iteration of an outermost loop: where a stop at the end of the cycle stops."""


@dataclass(slots=True)
class Stop:
    message: str
    code: int
    mark: Mark
    text: Any = None  # the message's node when it names a run-time variable: read again when it runs
    scope: dict | None = None


@dataclass(slots=True)
class Resume:
    """In on_error: the error is handled; the main steps continue from the step that failed."""

    mark: Mark


@dataclass(slots=True)
class Event:
    """on: an input reaching a level runs `code` between two steps of the main sequence."""

    io: str
    pin: int
    value: int
    mark: Mark
    code: list = field(default_factory=list)


@dataclass(slots=True)
class Watch:
    """stop_when: a controller or tool input that asks for a stop at the end of the cycle."""

    io: str
    pin: int
    value: int
    mark: Mark


CONTROL = (Jump, Branch, Assign, LoopStart, LoopNext, CycleEnd, Stop, Resume)


def describe_path(trail: tuple, line: int, store: Mapping[str, Any]) -> str:
    """`main:12 > repeat 3 of 12 > pick:4`: the loops and calls around a step, and the step."""
    if not trail:
        return f"?:{line}"
    parts = []
    for item in trail[:-1]:
        if isinstance(item, tuple):  # (text with {} for the count, store key)
            parts.append(item[0].format(store.get(item[1], 0)))
        else:
            parts.append(item)
    parts.append(f"{trail[-1]}:{line}")
    return " > ".join(parts)
