"""The `{...}` evaluator: arithmetic over names, and nothing else."""

from __future__ import annotations

import operator

import pytest
from hypothesis import given
from hypothesis import strategies as st

from lite6cli.recipe.expr import ExprError, compile_expr, evaluate

SCOPE = {"i": 2, "pitch": 50, "rows": 3, "x0": 200.5}


@pytest.mark.parametrize("text,value", [
    ("1 + 2 * 3", 7), ("(1 + 2) * 3", 9), ("7 // 2", 3), ("-7 // 2", -4), ("7 % 3", 1), ("7 / 2", 3.5),
    ("2 ** 3 ** 2", 512), ("-2 ** 2", -4), ("2 ** -1", 0.5), ("-(-3)", 3), ("+4", 4), (".5 + 1", 1.5),
    ("1e3 / 4", 250.0), ("i * pitch", 100), ("x0 + i * pitch - rows", 297.5), ("  rows  ", 3),
    ("((((i))))", 2), ("10 - 4 - 3", 3), ("2 * 3 % 4", 2),
])
def test_arithmetic(text, value):
    result = evaluate(text, SCOPE)
    assert result == value and type(result) is type(value)


@pytest.mark.parametrize("text,message,offset", [
    ("i.real", "attribute access ('.') is not allowed", 1),
    ("pitch.__class__", "attribute access ('.') is not allowed", 5),
    ("abs(i)", "calls are not allowed (abs(...))", 0),
    ("__import__('os')", "calls are not allowed (__import__(...))", 0),
    ("i(1)", "calls are not allowed (i(...))", 0),
    ("rows[0]", "indexing is not allowed", 4),
    ("'a' * 3", "text is not allowed in an expression", 0),
    ("lambda: 1", "unexpected character ':'", 6),
    ("i if 1 else 2", "unexpected 'if'", 2),
    ("i < 2", "unexpected character '<'", 2),
    ("i == 2", "unexpected character '='", 2),
    ("i; 2", "unexpected character ';'", 1),
    ("", "empty expression", 0),
    ("1 +", "the expression ends too early", 3),
    ("(1 + 2", "missing ')'", 6),
    ("1 2", "unexpected '2'", 2),
    ("nope + 1", "unknown name 'nope'", 0),
    ("1 / (i - 2)", "division by zero", 2),
    ("5 % 0", "division by zero", 2),
    ("9 ** 9 ** 9", "the exponent 3.8742e+08 is too large", 2),
    ("10 ** 16", "the result is too large", 3),
    ("(-8) ** 0.5", "a negative number to a fractional power", 5),
    ("0 ** -1", "zero to a negative power", 2),
])
def test_everything_else_is_refused_with_its_offset(text, message, offset):
    with pytest.raises(ExprError) as info:
        evaluate(text, SCOPE)
    assert (str(info.value), info.value.offset) == (message, offset)


def test_names_are_listed_with_offsets():
    assert compile_expr("i * pitch + i").names == (("i", 0), ("pitch", 4), ("i", 12))


OPS = {"+": operator.add, "-": operator.sub, "*": operator.mul}
leaves = st.integers(-50, 50).map(lambda n: (str(n) if n >= 0 else f"({n})", n))


def combine(children):
    return st.tuples(children, st.sampled_from(sorted(OPS)), children).map(
        lambda t: (f"({t[0][0]} {t[1]} {t[2][0]})", OPS[t[1]](t[0][1], t[2][1])))


@given(st.recursive(leaves, combine, max_leaves=12))
def test_matches_integer_arithmetic(case):
    text, value = case
    if abs(value) <= 1e15:
        assert evaluate(text, {}) == value
