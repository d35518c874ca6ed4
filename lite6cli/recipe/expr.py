"""`{...}` arithmetic in recipes: numbers, names, + - * / // % **, parentheses. Never eval.

A tiny tokenizer and recursive-descent parser build a tree of tuples that
`evaluate` walks over a mapping of names to numbers. Anything else (calls,
attribute access, indexing, strings, comparisons) is a syntax error with
the offset of the offending character, so validation can point at it.

Conditions (`compile_cond`: `if:`, `while:`, `set_var:`) add comparisons,
`and`/`or`/`not`, `true`/`false` and calls of the fixed reads in `READS`
(`controller_input(3)`, `pose(3)`...), answered at run time by a `reads`
function the runner passes in; nothing else can be called.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import lru_cache

Number = int | float
Reads = Callable[[str, list, int], Number]  # (read name, arguments, offset) -> its value

_TOKEN = re.compile(r"""
    (?P<space>\s+)
  | (?P<number>(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][-+]?[0-9]+)?)
  | (?P<name>[A-Za-z_][A-Za-z0-9_]*)
  | (?P<op>\*\*|//|[-+*/%()])
""", re.X)
_LOGIC_TOKEN = re.compile(r"""
    (?P<space>\s+)
  | (?P<number>(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][-+]?[0-9]+)?)
  | (?P<name>[A-Za-z_][A-Za-z0-9_]*)
  | (?P<op>\*\*|//|==|!=|<=|>=|[-+*/%()<>,])
""", re.X)
COMPARISONS = ("==", "!=", "<", "<=", ">", ">=")
KEYWORDS = ("and", "or", "not", "true", "false")
# the reads a condition may call: name -> (arguments, what it gives: "bool" or "number")
READS = {
    "controller_input": (1, "bool"), "tool_input": (1, "bool"),
    "controller_output": (1, "bool"), "tool_output": (1, "bool"),
    "analog_input": (1, "number"), "tool_analog": (1, "number"),
    "object_detected": (0, "bool"), "pose": (1, "number"), "joint": (1, "number"),
    "error_code": (0, "number"), "warning_code": (0, "number"),
}

MAX_EXPONENT = 1000
MAX_MAGNITUDE = 1e15
MAX_LENGTH = 500  # characters: bounds the digits of a number and the depth of the tree
MAX_DEPTH = 64  # nested parentheses, signs and powers (the parser recurses on them)


class ExprError(ValueError):
    """A bad expression; `offset` is where in the expression text the problem is."""

    def __init__(self, message: str, offset: int = 0):
        super().__init__(message)
        self.offset = offset


@dataclass(frozen=True, slots=True)
class Expr:
    source: str
    tree: tuple
    names: tuple[tuple[str, int], ...]  # every name used, with its offset

    calls: tuple[tuple[str, int], ...] = ()  # every read called, with its offset

    def evaluate(self, scope: Mapping[str, Number], reads: Reads | None = None) -> Number:
        return _eval(self.tree, scope, reads)

    @property
    def kind(self) -> str:
        """"bool", "number" or "any" (a name): a condition must not be a "number"."""
        return _kind(self.tree)


def _bad_character(ch: str) -> str:
    if ch == ".":
        return "attribute access ('.') is not allowed"
    if ch in "[]":
        return "indexing is not allowed"
    if ch in "'\"":
        return "text is not allowed in an expression"
    return f"unexpected character {ch!r}"


def _tokens(text: str, logic: bool = False) -> list[tuple[str, str, int]]:
    """The tokens; a character that starts none becomes an error token, raised when parsing reaches it."""
    out, pos = [], 0
    pattern = _LOGIC_TOKEN if logic else _TOKEN
    while pos < len(text):
        m = pattern.match(text, pos)
        if m is None:
            out.append(("error", _bad_character(text[pos]), pos))
            return out
        kind = m.lastgroup or ""
        if kind != "space":
            out.append((kind, m.group(), pos))
        pos = m.end()
    out.append(("end", "", len(text)))
    return out


class _Parser:
    def __init__(self, text: str, logic: bool = False):
        self.toks = _tokens(text, logic)
        self.i = 0
        self.logic = logic
        self.names: list[tuple[str, int]] = []
        self.calls: list[tuple[str, int]] = []
        self.depth = 0

    def peek(self) -> tuple[str, str, int]:
        tok = self.toks[self.i]
        if tok[0] == "error":
            raise ExprError(tok[1], tok[2])
        return tok

    def take(self) -> tuple[str, str, int]:
        tok = self.peek()
        self.i += 1
        return tok

    def parse(self) -> tuple:
        if self.peek()[0] == "end":
            raise ExprError("empty expression", 0)
        tree = self.either() if self.logic else self.sum()
        kind, text, pos = self.peek()
        if kind != "end":
            raise ExprError(f"unexpected {text!r}", pos)
        return tree

    def _word(self, word: str) -> bool:
        kind, text, _ = self.peek()
        return kind == "name" and text == word

    def either(self) -> tuple:
        left = self.both()
        while self._word("or"):
            pos = self.take()[2]
            left = ("or", left, self.both(), pos)
        return left

    def both(self) -> tuple:
        left = self.negation()
        while self._word("and"):
            pos = self.take()[2]
            left = ("and", left, self.negation(), pos)
        return left

    def negation(self) -> tuple:
        if self._word("not"):
            pos = self.take()[2]
            self.depth += 1  # `not not ...` recurses like a sign: the same bound
            try:
                if self.depth > MAX_DEPTH:
                    raise ExprError(f"the expression nests deeper than {MAX_DEPTH} levels", pos)
                return ("not", self.negation(), pos)
            finally:
                self.depth -= 1
        return self.comparison()

    def comparison(self) -> tuple:
        left = self.sum()
        kind, text, pos = self.peek()
        if kind == "op" and text in COMPARISONS:
            self.take()
            left = (text, left, self.sum(), pos)
            k, t, p = self.peek()
            if k == "op" and t in COMPARISONS:
                raise ExprError("comparisons do not chain: write a < b and b < c", p)
        return left

    def sum(self) -> tuple:
        left = self.product()
        while self.peek()[1] in ("+", "-") and self.peek()[0] == "op":
            _, op, pos = self.take()
            left = (op, left, self.product(), pos)
        return left

    def product(self) -> tuple:
        left = self.unary()
        while self.peek()[0] == "op" and self.peek()[1] in ("*", "/", "//", "%"):
            _, op, pos = self.take()
            left = (op, left, self.unary(), pos)
        return left

    def unary(self) -> tuple:
        kind, text, pos = self.peek()
        self.depth += 1
        try:
            if self.depth > MAX_DEPTH:
                raise ExprError(f"the expression nests deeper than {MAX_DEPTH} levels", pos)
            return self._unary(kind, text, pos)
        finally:
            self.depth -= 1

    def _unary(self, kind: str, text: str, pos: int) -> tuple:
        if kind == "op" and text in ("+", "-"):
            self.take()
            return ("neg" if text == "-" else "pos", self.unary(), pos)
        return self.power()

    def power(self) -> tuple:
        base = self.atom()
        kind, text, pos = self.peek()
        if kind == "op" and text == "**":
            self.take()
            return ("**", base, self.unary(), pos)
        return base

    def atom(self) -> tuple:
        kind, text, pos = self.take()
        if kind == "number":
            value = float(text) if any(c in text for c in ".eE") else int(text)
            return ("num", value)
        if kind == "name":
            if self.logic and text in ("true", "false"):
                return ("num", text == "true")
            if self.logic and text in KEYWORDS:
                raise ExprError(f"unexpected '{text}'", pos)
            if self.peek()[1] == "(":
                if self.logic and text in READS:
                    return self.call(text, pos)
                known = f" (a condition can call {', '.join(READS)})" if self.logic else ""
                raise ExprError(f"calls are not allowed ({text}(...)){known}", pos)
            self.names.append((text, pos))
            return ("name", text, pos)
        if kind == "op" and text == "(":
            inner = self.either() if self.logic else self.sum()
            k, t, p = self.take()
            if t != ")":
                raise ExprError("missing ')'" if k == "end" else f"expected ')', found {t!r}", p)
            return inner
        if kind == "end":
            raise ExprError("the expression ends too early", pos)
        raise ExprError(f"unexpected {text!r}", pos)


    def call(self, name: str, pos: int) -> tuple:
        self.take()  # "("
        args: list[tuple] = []
        while self.peek()[1] != ")":
            args.append(self.sum())
            if self.peek()[1] == ",":
                self.take()
            elif self.peek()[1] != ")":
                k, t, p = self.peek()
                raise ExprError("missing ')'" if k == "end" else f"expected ')', found {t!r}", p)
        self.take()
        want = READS[name][0]
        if len(args) != want:
            raise ExprError(f"{name}() takes {want} argument{'s' if want != 1 else ''}, got {len(args)}", pos)
        self.calls.append((name, pos))
        return ("call", name, tuple(args), pos)


@lru_cache(maxsize=4096)
def compile_expr(text: str) -> Expr:
    """Parse once (cached); ExprError on anything but arithmetic over names and numbers."""
    if len(text) > MAX_LENGTH:
        raise ExprError(f"the expression is longer than {MAX_LENGTH} characters", MAX_LENGTH)
    p = _Parser(text)
    tree = p.parse()
    return Expr(text, tree, tuple(p.names))


@lru_cache(maxsize=4096)
def compile_cond(text: str) -> Expr:
    """A condition or value: arithmetic plus comparisons, and/or/not, true/false and `READS`."""
    if len(text) > MAX_LENGTH:
        raise ExprError(f"the expression is longer than {MAX_LENGTH} characters", MAX_LENGTH)
    p = _Parser(text, logic=True)
    tree = p.parse()
    return Expr(text, tree, tuple(p.names), tuple(p.calls))


def _kind(node: tuple) -> str:
    op = node[0]
    if op == "num":
        return "bool" if isinstance(node[1], bool) else "number"
    if op == "name":
        return "any"
    if op == "call":
        return READS[node[1]][1]
    if op in ("and", "or", "not") or op in COMPARISONS:
        return "bool"
    return "number"


def _check(value: Number, pos: int) -> Number:
    if isinstance(value, float) and not math.isfinite(value) or abs(value) > MAX_MAGNITUDE:
        raise ExprError("the result is too large", pos)
    return value


def _eval(node: tuple, scope: Mapping[str, Number], reads: Reads | None = None) -> Number:
    op = node[0]
    if op == "num":
        return node[1]
    if op == "name":
        try:
            return scope[node[1]]
        except KeyError:
            raise ExprError(f"unknown name '{node[1]}'", node[2]) from None
    if op == "neg":
        return -_eval(node[1], scope, reads)
    if op == "pos":
        return +_eval(node[1], scope, reads)
    if op == "not":
        return not _eval(node[1], scope, reads)
    if op == "call":
        if reads is None:
            raise ExprError(f"{node[1]}() reads the arm: only a running recipe can", node[3])
        return reads(node[1], [_eval(a, scope, reads) for a in node[2]], node[3])
    if op == "and":
        return bool(_eval(node[1], scope, reads)) and bool(_eval(node[2], scope, reads))
    if op == "or":
        return bool(_eval(node[1], scope, reads)) or bool(_eval(node[2], scope, reads))
    a, b, pos = _eval(node[1], scope, reads), _eval(node[2], scope, reads), node[3]
    if op in COMPARISONS:
        return (a == b if op == "==" else a != b if op == "!=" else a < b if op == "<" else a <= b if op == "<="
                else a > b if op == ">" else a >= b)
    if op == "+":
        return _check(a + b, pos)
    if op == "-":
        return _check(a - b, pos)
    if op == "*":
        return _check(a * b, pos)
    if op in ("/", "//", "%"):
        if b == 0:
            raise ExprError("division by zero", pos)
        result = a / b if op == "/" else (a // b if op == "//" else a % b)
        return _check(result, pos)
    # "**"
    if abs(b) > MAX_EXPONENT:
        raise ExprError(f"the exponent {b:g} is too large", pos)
    if a == 0 and b < 0:
        raise ExprError("zero to a negative power", pos)
    try:
        result = a ** b
    except OverflowError:
        raise ExprError("the result is too large", pos) from None
    if isinstance(result, complex):
        raise ExprError("a negative number to a fractional power", pos)
    return _check(result, pos)


def evaluate(text: str, scope: Mapping[str, Number]) -> Number:
    return compile_expr(text).evaluate(scope)
