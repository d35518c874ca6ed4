"""Reading typed values out of marked YAML nodes, collecting every problem instead of stopping.

Each reader returns the value, or None after recording a problem at the
node's mark; callers carry on, so one validation pass reports everything.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any, TypeVar

from ..errors import BadInput
from .expr import MAX_MAGNITUDE, Expr, ExprError, Number, compile_cond, compile_expr
from .loader import Map, Node, Scalar, Seq, flag, kind_of
from .model import Mark, Problem

T = TypeVar("T")


class Problems:
    """Every problem found, at most one per place (a repeated step is reported once)."""

    def __init__(self) -> None:
        self.items: list[Problem] = []
        self._marks: set[Mark] = set()
        self.context = ""  # e.g. " (called from main.yaml:12)" while a called file is expanded

    def add(self, mark: Mark, message: str) -> None:
        if mark not in self._marks:
            self._marks.add(mark)
            self.items.append(Problem(mark, message + self.context))

    def extend(self, problems: Iterable[Problem]) -> None:
        for p in problems:
            self.add(p.mark, p.message)

    def __len__(self) -> int:
        return len(self.items)


def suggest(word: str, choices: Iterable[str]) -> str:
    """' (did you mean 'x'?)' or '' ."""
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


def checked(problems: Problems, mark: Mark, fn: Callable[..., T], *args: Any) -> T | None:
    """Run one of app/values.py's checks; its BadInput becomes a problem at `mark`."""
    try:
        return fn(*args)
    except BadInput as exc:
        problems.add(mark, str(exc).replace("--", ""))
        return None


def mapping(problems: Problems, node: Node, what: str, required: Sequence[str] = (),
            optional: Sequence[str] | None = None) -> Map | None:
    """A mapping with every required key and, unless `optional` is None (any key), only known ones."""
    if not isinstance(node, Map):
        problems.add(node.mark, f"{what}: expected a mapping, got {kind_of(node)}")
        return None
    known = (*required, *(optional or ()))
    for name, (key, _) in node.entries.items() if optional is not None else ():
        if name not in known:
            hint = suggest(name, known) or f" (expected {', '.join(known)})"
            problems.add(key.mark, f"unknown key '{name}' in {what}{hint}")
    for name in required:
        if name not in node.entries:
            problems.add(node.mark, f"{what} needs '{name}'")
    return node


def _expression(node: Scalar) -> tuple[str, int] | None:
    """The text inside a "{...}" string and its offset from the node's mark."""
    text = node.value
    stripped = text.strip()
    if not (stripped.startswith("{") and stripped.endswith("}")):
        return None
    start = text.index("{") + 1
    return text[start:text.rindex("}")], start + (1 if node.quoted else 0)


def expression_problem(problems: Problems, node: Scalar, offset: int, exc: ExprError) -> None:
    one_line = "\n" not in node.text
    problems.add(node.mark.shifted(offset + exc.offset) if one_line else node.mark, f"bad expression: {exc}")


def _sane(problems: Problems, node: Scalar, v: Number, what: str) -> Number | None:
    """A finite number of a sane size (`.inf`, `.nan` and 1e400 are YAML numbers too)."""
    if isinstance(v, float) and not math.isfinite(v):
        problems.add(node.mark, f"{what}: expected a finite number, got {node.text.strip()}")
        return None
    if abs(v) > MAX_MAGNITUDE:
        problems.add(node.mark, f"{what} = {float(v):g} is too large (at most {MAX_MAGNITUDE:g})")
        return None
    return v


def number(problems: Problems, node: Node, scope: Mapping[str, Number], what: str) -> float | None:
    """A number, or a "{expression}" over the names in scope."""
    if isinstance(node, Scalar):
        v = node.value
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            return _sane(problems, node, v, what)
        if isinstance(v, str):
            found = _expression(node)
            if found is not None:
                inner, offset = found
                try:
                    expr = compile_expr(inner)
                    broken = getattr(scope, "broken", ())
                    if broken and any(name in broken for name, _ in expr.names):
                        return None  # a var with a bad value, already reported
                    return _sane(problems, node, expr.evaluate(scope), what)
                except ExprError as exc:
                    if str(exc).startswith("unknown name"):
                        name = str(exc).split("'")[1]
                        exc = ExprError(f"{exc}{suggest(name, scope)}", exc.offset)
                    expression_problem(problems, node, offset, exc)
                    return None
            hint = f" (an expression is written \"{{{v}}}\")" if v.isidentifier() and v in scope else ""
            problems.add(node.mark, f"{what}: expected a number, got {kind_of(node)}{hint}")
            return None
    hint = ""
    only = next(iter(node.entries.values()))[1] if isinstance(node, Map) and len(node.entries) == 1 else None
    if isinstance(only, Scalar) and only.value is None:
        hint = f" (quote an expression: \"{{{next(iter(node.entries))}}}\")"
    problems.add(node.mark, f"{what}: expected a number, got {kind_of(node)}{hint}")
    return None


def integer(problems: Problems, node: Node, scope: Mapping[str, Number], what: str,
            low: int | None = None, high: int | None = None) -> int | None:
    v = number(problems, node, scope, what)
    if v is None:
        return None
    if v != int(v):
        problems.add(node.mark, f"{what}: expected a whole number, got {v:g}")
        return None
    if (low is not None and v < low) or (high is not None and v > high):
        if high is None:
            problems.add(node.mark, f"{what} = {int(v)} must be at least {low}")
        else:
            problems.add(node.mark, f"{what} = {int(v)} is outside the allowed range {low} .. {high}")
        return None
    return int(v)


def numbers(problems: Problems, node: Node, scope: Mapping[str, Number], what: str,
            counts: Sequence[int]) -> tuple[list[float], list[Mark]] | None:
    """A list of numbers whose length is one of `counts`, and each element's mark."""
    want = " or ".join(map(str, counts))
    if not isinstance(node, Seq):
        problems.add(node.mark, f"{what}: expected a list of {want} numbers, got {kind_of(node)}")
        return None
    if len(node.items) not in counts:
        problems.add(node.mark, f"{what}: expected {want} numbers, got {len(node.items)}")
        return None
    values = [number(problems, item, scope, what) for item in node.items]
    if any(v is None for v in values):
        return None
    return [float(v) for v in values if v is not None], [item.mark for item in node.items]


def switch(problems: Problems, node: Node, what: str) -> bool | None:
    """A yes/no value: true/false, on/off, yes/no, or 1/0."""
    value = flag(node)
    if value is None and isinstance(node, Scalar) and node.value in (0, 1) and not isinstance(node.value, bool):
        value = bool(node.value)
    if value is None:
        problems.add(node.mark, f"{what}: expected on or off (true/false), got {kind_of(node)}")
    return value


def text(problems: Problems, node: Node, what: str) -> str | None:
    if isinstance(node, Scalar) and node.value is not None and not isinstance(node.value, bool):
        return node.text
    problems.add(node.mark, f"{what}: expected text, got {kind_of(node)}")
    return None


def choice(problems: Problems, node: Node, what: str, choices: Sequence[str]) -> str | None:
    word = node.value.lower() if isinstance(node, Scalar) and isinstance(node.value, str) else None
    if word in choices:
        return word
    shown = node.text if isinstance(node, Scalar) and node.value is not None else kind_of(node)
    problems.add(node.mark, f"{what}: expected {' | '.join(choices)}, got {shown}"
                 f"{suggest(word, choices) if word else ''}")
    return None


def _no_reads(name: str, args: list, offset: int) -> Number:
    return 0  # validation: a read is checked for its form; its value comes at run time


def template(problems: Problems, node: Scalar, scope: Mapping[str, Number],
             reads: bool = False, check: Callable[[Expr, int], bool] | None = None) -> list | None:
    """Text with {expression} parts ({{ and }} for braces): a list of text and, with `reads`, of
    (Expr, scope) for parts that read the arm (`{pose(3)}`), evaluated when the step runs."""
    raw = node.text
    out: list = []
    i, base = 0, 1 if node.quoted else 0
    while i < len(raw):
        ch = raw[i]
        if raw.startswith("{{", i) or raw.startswith("}}", i):
            out.append(ch)
            i += 2
            continue
        if ch != "{":
            out.append(ch)
            i += 1
            continue
        end = raw.find("}", i)
        if end < 0:
            problems.add(node.mark.shifted(base + i), "bad expression: missing '}'")
            return None
        try:
            expr = compile_cond(raw[i + 1:end]) if reads else compile_expr(raw[i + 1:end])
            if reads and expr.calls:
                if check is not None and not check(expr, base + i + 1):  # its reads' arguments
                    return None
                expr.evaluate(scope, _no_reads)  # every name known, the arithmetic sound
                out.append((expr, scope))
            else:
                out.append(show(expr.evaluate(scope)))
        except ExprError as exc:
            expression_problem(problems, node, base + i + 1, exc)
            return None
        i = end + 1
    return out


def show(value: Number) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


def interpolate(problems: Problems, node: Scalar, scope: Mapping[str, Number]) -> str | None:
    """Text with {expression} parts replaced by their values ({{ and }} for braces)."""
    parts = template(problems, node, scope)
    return None if parts is None else "".join(parts)
