"""Python values as the checks in app/values.py take them: real numbers, so many of them, or
UsageError before anything is sent (the command line's parser does this for the CLI)."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from .errors import UsageError


def _numbers(name: str, values: Iterable[Any], count: int) -> list[float]:
    """Real numbers (not bools, not text), `count` of them, or UsageError: nothing is sent."""
    try:
        items = list(values)
    except TypeError:
        raise UsageError(f"{name} must be {count} numbers, got {values!r}") from None
    if len(items) != count:
        raise UsageError(f"{name} must be {count} numbers, got {len(items)}")
    out = []
    for v in items:
        if isinstance(v, bool) or not isinstance(v, (int, float)) and not hasattr(v, "__float__"):
            raise UsageError(f"{name}: {v!r} is not a number")
        out.append(float(v))
    return out


def _number(name: str, value: Any) -> float | None:
    if value is None:
        return None
    return _numbers(name, [value], 1)[0]
