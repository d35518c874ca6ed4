"""The YAML loader: marks on every node, duplicate keys, plain data only, the `on` rule."""

from __future__ import annotations

import pytest

from lite6cli.recipe.loader import Map, Scalar, Seq, flag, load, to_data
from lite6cli.recipe.model import Mark


def messages(text: str) -> list[str]:
    return [f"{p.mark}: {p.message}" for p in load(text, "f.yaml")[1]]


def test_every_node_has_its_line_and_column():
    root, problems = load("a: 1\nb:\n  - x\n  - {c: [2, 3]}\n", "f.yaml")
    assert problems == []
    assert isinstance(root, Map) and root.mark == Mark("f.yaml", 1, 1)
    key, value = root.entries["a"]
    assert key.mark == Mark("f.yaml", 1, 1) and value.mark == Mark("f.yaml", 1, 4)
    seq = root.get("b")
    assert isinstance(seq, Seq) and seq.mark == Mark("f.yaml", 3, 3)
    assert seq.items[0].mark == Mark("f.yaml", 3, 5)
    inner = seq.items[1].get("c")
    assert inner.mark == Mark("f.yaml", 4, 9)
    assert [i.mark.column for i in inner.items] == [10, 13]


def test_scalars_are_typed_by_the_core_rule():
    root, _ = load("i: 3\nf: -2.5e1\nh: 0x1F\nt: true\nn: null\ne:\ns: '3'\nw: hello\n", "f.yaml")
    assert to_data(root) == {"i": 3, "f": -25.0, "h": 31, "t": True, "n": None, "e": None, "s": "3",
                             "w": "hello"}


def test_duplicate_keys_are_errors_at_the_second_key():
    assert messages("a: 1\nb: 2\na: 3\n") == ["f.yaml:3:1: duplicate key 'a' (first given at line 1)"]
    assert messages("m: {x: 1, x: 2}\n") == ["f.yaml:1:11: duplicate key 'x' (first given at line 1)"]


def test_yaml_1_1_booleans_stay_words_until_a_flag_is_expected():
    root, _ = load("vacuum: on\nname: no\nrelative: yes\nk: off\nquoted: 'on'\n", "f.yaml")
    assert to_data(root) == {"vacuum": "on", "name": "no", "relative": "yes", "k": "off", "quoted": "on"}
    assert [flag(root.get(k)) for k in ("vacuum", "name", "relative", "k", "quoted")] == [True, False, True,
                                                                                      False, True]
    assert flag(Scalar(Mark("f", 1, 1), "maybe", "maybe")) is None
    assert flag(Scalar(Mark("f", 1, 1), 1, "1")) is None  # a number is not a flag word


def test_keys_like_on_or_y_are_text():
    root, _ = load("on: 1\ny: 2\n", "f.yaml")
    assert list(root.entries) == ["on", "y"]


@pytest.mark.parametrize("text,expected", [
    ("a: !!python/object:os.system x\n", "f.yaml:1:4: tag !!python/object:os.system is not supported: "
                                        "a recipe holds plain data only"),
    ("a: !!binary aGk=\n", "f.yaml:1:4: tag !!binary is not supported: a recipe holds plain data only"),
    ("a: !mine 3\n", "f.yaml:1:4: tag !mine is not supported: a recipe holds plain data only"),
    ("a: !!set {x}\n", "f.yaml:1:4: tag !!set is not supported: a recipe holds plain data only"),
    ("a: &p [1, 2]\n", "f.yaml:1:4: anchors (&p) are not supported: name poses under poses: and numbers "
                       "under vars:"),
    ("a: 1\nb: *p\n", "f.yaml:2:4: aliases (*p) are not supported: name poses under poses: and numbers "
                    "under vars:"),
    ("a: [1, 2\nb: 3\n", "f.yaml:2:2: YAML syntax error: did not find expected ',' or ']'"),
    ("a: 1\n---\nb: 2\n", "f.yaml:2:1: a recipe file holds one YAML document, found a second one"),
    ("", "f.yaml:1:1: the file is empty: a recipe needs version: and steps:"),
    ("<<: {a: 1}\n", "f.yaml:1:1: merge keys (<<) are not supported"),
    ("? [1, 2]\n: x\n", "f.yaml:1:3: a key must be a plain name, not a list or mapping"),
])
def test_only_plain_data(text, expected):
    assert messages(text)[:1] == [expected]


def test_alias_of_a_defined_anchor_is_refused_too():
    assert messages("a: &p 1\nb: *p\n") == [
        "f.yaml:1:4: anchors (&p) are not supported: name poses under poses: and numbers under vars:",
        "f.yaml:2:4: aliases (*p) are not supported: name poses under poses: and numbers under vars:"]


def test_explicit_str_tag_is_plain_text():
    root, problems = load("a: !!str 5\n", "f.yaml")
    assert problems == [] and to_data(root) == {"a": "5"}


def test_deep_nesting_is_a_problem_not_a_crash():
    deep = "a: " + "[" * 900 + "]" * 900 + "\n"
    root, problems = load(deep, "f.yaml")
    assert problems == [] and isinstance(root, Map)
    too_deep = "a: " + "[" * 3000 + "]" * 3000 + "\n"
    found = messages(too_deep)  # libyaml stops at depth 1000; the pure-Python parser does not
    assert found in ([], ["f.yaml:1:1003: YAML syntax error: exceeded maximum nesting depth"])
