"""YAML to plain data that remembers where every value came from.

The recipe is read as YAML events, not constructed by a YAML loader, so that:
every node carries its line and column; duplicate keys are errors; tags,
anchors and aliases (which make objects, or shared ones) are refused; and
scalars are typed by a small, predictable rule (YAML 1.2 core: `true`,
`false`, `null`, numbers; everything else is text). The YAML 1.1 words `on`,
`off`, `yes`, `no` therefore stay text, and `flag()` accepts them exactly where
a yes/no value is expected, so `vacuum: on` works and `name: no` is "no".
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any

import yaml

from .model import Mark, Problem

try:
    _Parser = yaml.CSafeLoader
except AttributeError:  # pyyaml built without libyaml
    _Parser = yaml.SafeLoader  # type: ignore[misc]

STR_TAG = "tag:yaml.org,2002:str"
FLAG_WORDS = {"true": True, "false": False, "on": True, "off": False, "yes": True, "no": False}

_INT = re.compile(r"[-+]?(0|[1-9][0-9]*)$")
_HEX = re.compile(r"0x[0-9a-fA-F]+$")
_FLOAT = re.compile(r"[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?$")
MAX_NUMBER_TEXT = 100
_SPECIAL = {".inf": math.inf, "+.inf": math.inf, "-.inf": -math.inf, ".nan": math.nan}


@dataclass(slots=True)
class Scalar:
    mark: Mark
    value: Any  # str, int, float, bool or None
    text: str  # as written
    quoted: bool = False


@dataclass(slots=True)
class Seq:
    mark: Mark
    items: list[Node]


@dataclass(slots=True)
class Map:
    mark: Mark
    entries: dict[str, tuple[Scalar, Node]]  # key text -> (key node, value node), in file order

    def get(self, key: str) -> Node | None:
        entry = self.entries.get(key)
        return entry[1] if entry else None


Node = Scalar | Seq | Map


def resolve(text: str) -> Any:
    """The value of a plain (unquoted) scalar."""
    low = text.lower()
    if low in ("", "~", "null"):
        return None
    if low in ("true", "false"):
        return low == "true"
    if _INT.match(text):
        return int(text)
    if _HEX.match(text):
        return int(text, 16)
    if _FLOAT.match(text):
        return float(text)
    if low in _SPECIAL:
        return _SPECIAL[low]
    return text


def flag(node: Node) -> bool | None:
    """A yes/no value: true/false, on/off, yes/no (any case); None when it is none of them."""
    if not isinstance(node, Scalar):
        return None
    if isinstance(node.value, bool):
        return node.value
    if isinstance(node.value, str):
        return FLAG_WORDS.get(node.value.strip().lower())
    return None


def kind_of(node: Node) -> str:
    """How a node reads in an error message: 'a list', 'a mapping', 'the number 3'..."""
    if isinstance(node, Seq):
        return "a list"
    if isinstance(node, Map):
        return "a mapping"
    v = node.value
    if v is None:
        return "nothing (null)"
    if isinstance(v, bool):
        return f"the boolean {node.text}"
    if isinstance(v, (int, float)):
        return f"the number {node.text}"
    return f"the text {node.text!r}"


def to_data(node: Node) -> Any:
    """Plain Python data (for tests and for values passed through as they are)."""
    if isinstance(node, Scalar):
        return node.value
    if isinstance(node, Seq):
        return [to_data(n) for n in node.items]
    return {k: to_data(v) for k, (_, v) in node.entries.items()}


class _Builder:
    def __init__(self, file: str):
        self.file = file
        self.problems: list[Problem] = []

    def mark(self, event: Any) -> Mark:
        m = event.start_mark
        return Mark(self.file, m.line + 1, m.column + 1)

    def refuse_decoration(self, event: Any) -> bool:
        """Anchors and tags are not plain data; True when the node must be dropped."""
        tag = getattr(event, "tag", None)
        if getattr(event, "anchor", None):
            self.problems.append(Problem(self.mark(event), f"anchors (&{event.anchor}) are not supported: "
                                         "name poses under poses: and numbers under vars:"))
        elif tag not in (None, "!", STR_TAG) or (tag == STR_TAG and not isinstance(event, yaml.ScalarEvent)):
            self.problems.append(Problem(self.mark(event), f"tag {_short(tag)} is not supported: "
                                         "a recipe holds plain data only"))
            return True
        return False

    def scalar(self, event: Any) -> Scalar:
        quoted = event.style not in (None, "")
        text = event.value
        plain = not quoted and event.tag is None
        if plain and len(text) > MAX_NUMBER_TEXT and (_INT.match(text) or _HEX.match(text) or _FLOAT.match(text)):
            # int() of 4,300+ digits raises, and no value of the arm needs more than a few
            self.problems.append(Problem(self.mark(event), f"a number written with {len(text)} characters "
                                         f"is too long (at most {MAX_NUMBER_TEXT})"))
            return Scalar(self.mark(event), None, text, quoted)
        return Scalar(self.mark(event), resolve(text) if plain else text, text, quoted)

    def build(self, parser: Any) -> Node | None:
        """The document's root node, built without recursion (deep nesting is no crash)."""
        stack: list[tuple[Seq | Map, Scalar | None]] = []
        while True:
            event = parser.get_event()
            if isinstance(event, (yaml.SequenceEndEvent, yaml.MappingEndEvent)):
                node, _ = stack.pop()
                if not stack:
                    return node
                self._attach(stack, node)
                continue
            if isinstance(event, yaml.AliasEvent):
                self.problems.append(Problem(self.mark(event), f"aliases (*{event.anchor}) are not supported: "
                                             "name poses under poses: and numbers under vars:"))
                node = Scalar(self.mark(event), None, "", False)
            elif isinstance(event, yaml.ScalarEvent):
                dropped = self.refuse_decoration(event)
                node = Scalar(self.mark(event), None, event.value) if dropped else self.scalar(event)
            elif isinstance(event, yaml.SequenceStartEvent):
                self.refuse_decoration(event)
                stack.append((Seq(self.mark(event), []), None))
                continue
            elif isinstance(event, yaml.MappingStartEvent):
                self.refuse_decoration(event)
                stack.append((Map(self.mark(event), {}), None))
                continue
            else:  # pragma: no cover - the parser sends nothing else inside a document
                raise AssertionError(f"unexpected YAML event {event}")
            if not stack:
                return node
            self._attach(stack, node)

    def _attach(self, stack: list[tuple[Seq | Map, Scalar | None]], node: Node) -> None:
        parent, key = stack[-1]
        if isinstance(parent, Seq):
            parent.items.append(node)
            return
        if key is None:  # this node is a key
            if not isinstance(node, Scalar):
                self.problems.append(Problem(node.mark, "a key must be a plain name, not a list or mapping"))
                node = Scalar(node.mark, "", "")
            if node.text == "<<" and not node.quoted:
                self.problems.append(Problem(node.mark, "merge keys (<<) are not supported"))
            stack[-1] = (parent, node)
            return
        stack[-1] = (parent, None)
        name = key.text
        if name in parent.entries:
            first = parent.entries[name][0].mark
            self.problems.append(Problem(key.mark, f"duplicate key '{name}' (first given at line {first.line})"))
            return
        parent.entries[name] = (key, node)


def _short(tag: str | None) -> str:
    return "!!" + tag[len("tag:yaml.org,2002:"):] if tag and tag.startswith("tag:yaml.org,2002:") else str(tag)


def load(text: str, file: str) -> tuple[Node | None, list[Problem]]:
    """The root node of a one-document YAML text, and every problem found while reading it."""
    builder = _Builder(file)
    parser = _Parser(text)
    root: Node | None = None
    try:
        parser.get_event()  # stream start
        if parser.check_event(yaml.StreamEndEvent):
            return None, [Problem(Mark(file, 1, 1), "the file is empty: a recipe needs version: and steps:")]
        parser.get_event()  # document start
        root = builder.build(parser)
        parser.get_event()  # document end
        if not parser.check_event(yaml.StreamEndEvent):
            event = parser.peek_event()
            builder.problems.append(Problem(builder.mark(event), "a recipe file holds one YAML document, "
                                            "found a second one"))
    except yaml.MarkedYAMLError as exc:
        m = exc.problem_mark or exc.context_mark
        mark = Mark(file, m.line + 1, m.column + 1) if m else Mark(file, 1, 1)
        problem = exc.problem or exc.context or "syntax error"
        builder.problems.append(Problem(mark, f"YAML syntax error: {problem}"))
        return None, builder.problems
    except yaml.YAMLError as exc:
        builder.problems.append(Problem(Mark(file, 1, 1), f"YAML error: {exc}"))
        return None, builder.problems
    finally:
        parser.dispose()
    return root, builder.problems
