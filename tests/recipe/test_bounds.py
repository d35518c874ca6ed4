"""Bounded work on any recipe file: hostile files are file:line:column problems (exit 2), quickly."""

from __future__ import annotations

import os
import re
import time

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from lite6cli.recipe.model import RecipeInvalid
from lite6cli.recipe.validate import MAX_FILE_BYTES, validate

LOCATION = re.compile(r"^\S+\.yaml:\d+:\d+: ", re.M)


@pytest.fixture(autouse=True)
def small_caps(monkeypatch):
    """The expansion cap a tenth of its size: the same code path, a fast test on a busy machine."""
    monkeypatch.setattr("lite6cli.recipe.validate.MAX_WORK", 200_000)


def problems_of(path) -> list[str]:
    start = time.monotonic()
    with pytest.raises(RecipeInvalid) as info:
        validate(path)
    assert time.monotonic() - start < 10
    return [f"{p.mark}: {p.message}" for p in info.value.problems]


@pytest.mark.parametrize("steps,needle", [
    ("  - repeat: {times: .inf, steps: [{wait: 1}]}", "expected a finite number, got .inf"),
    ("  - repeat: {times: .nan, steps: [{wait: 1}]}", "expected a finite number"),
    ("  - repeat: {times: 1000000000000, steps: [{repeat: {times: 1000000000000, steps: []}}]}",
     "to expand (empty ones count too)"),
    ("  - repeat: {times: 1000000000000, steps: [{repeat: {times: 0, steps: []}}]}", "empty ones count too"),
    ("  - gpio: {tool: .nan, value: 1}", "expected a finite number"),
    ("  - wait: .inf", "expected a finite number, got .inf"),
    ("  - wait: 99999999999999999999", "is too large"),
    ("  - wait: 99999", "outside the allowed range 0 .. 3600"),
    ("  - wait: 1e400", "expected a finite number"),
    ("  - wait_for: {input: {tool: 0}, value: 1, timeout: .nan}", "expected a finite number"),
    ("  - wait: " + "9" * 5000, "is too long"),
    ("  - wait: \"{" + "(" * 200 + "1" + ")" * 200 + "}\"", "nests deeper than"),
    ("  - wait: \"{" + "(" * 300 + "1" + ")" * 300 + "}\"", "longer than"),
    ("  - wait: \"{" + "-" * 300 + "1}\"", "nests deeper than"),
    ("  - wait: \"{" + "+".join(["1"] * 400) + "}\"", "longer than"),
    ("  - move_line: [250, 0, 200, 180, 0, .nan]", "expected a finite number"),
    ("  - move_joint: {to: [0, 0, 0, 0, 0, 0], speed: 1e308}", "is too large"),
    ("  - set: {tcp_offset: [0, 0, 1e14, 0, 0, 0]}", "outside the allowed range"),
    ("  - set: {world_offset: [1e12, 0, 0, 0, 0, 0]}", "outside the allowed range"),
    ("  - call: \"a\\0b.yaml\"", "NUL"),
])
def test_a_hostile_value_is_a_located_problem(write, steps, needle):
    path = write("r.yaml", "version: 1\nsteps:\n" + steps + "\n")
    found = problems_of(path)
    assert any(needle in p for p in found), found
    assert all(LOCATION.match(p) for p in found), found


def test_diamond_calls_are_bounded(write):
    for i in range(8):  # 10**7 calls of the last file
        body = "  - wait: 0\n" if i == 7 else f"  - repeat: {{times: 10, steps: [{{call: d{i + 1}.yaml}}]}}\n"
        write(f"d{i}.yaml", "version: 1\nsteps:\n" + body)
    found = problems_of("d0.yaml")
    assert any("more than" in p for p in found), found


def test_a_fifo_is_not_read(write, tmp_path):
    os.mkfifo(tmp_path / "pipe.yaml")
    path = write("r.yaml", "version: 1\nsteps:\n  - call: pipe.yaml\n")
    found = problems_of(path)
    assert found == ["r.yaml:3:11: cannot read pipe.yaml: not a regular file"], found


def test_dev_zero_and_huge_files_are_not_read_to_the_end(write, tmp_path, cli):
    path = write("r.yaml", "version: 1\nsteps:\n  - call: /dev/zero\n")
    assert any("not a regular file" in p for p in problems_of(path))
    big = tmp_path / "big.yaml"
    big.write_text("version: 1\nsteps:\n" + "  - wait: 0\n" * (MAX_FILE_BYTES // 12 + 10))
    write("c.yaml", "version: 1\nsteps:\n  - call: big.yaml\n")
    assert any("larger than" in p for p in problems_of("c.yaml"))
    for target in ("/dev/zero", str(big)):
        code, _, err = cli("recipe", "check", target)
        assert code == 2 and ("not a regular file" in err or "larger than" in err), err


def test_a_rehearsal_skips_through_long_pauses(write, cli):
    write("r.yaml", "version: 1\nsteps:\n  - repeat: {times: 200, steps: [{wait: 3600}]}\n")
    start = time.monotonic()
    code, out, err = cli("recipe", "check", "r.yaml")
    assert code == 0, err
    assert time.monotonic() - start < 20


# -- fuzz: random recipe files ----------------------------------------------------------------------
NUMBERS = st.one_of(
    st.integers(-10**6, 10**6).map(str), st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.sampled_from([".inf", "-.inf", ".nan", "1e400", "9" * 30, "0x7fffffffffffffff", "-0", "1e-400",
                     "\"{1/0}\"", "\"{2**2**2**2**2}\"", "\"{x}\"", "\"{" + "(" * 80 + "1" + ")" * 80 + "}\""]),
)
SCALARS = st.one_of(NUMBERS, st.sampled_from(["on", "off", "null", "~", "''", "text", "[]", "{}", "\"\\0\""]))


@st.composite
def steps(draw, depth: int = 0):
    kind = draw(st.sampled_from(["wait", "move_joint", "move_line", "gpio", "repeat", "wait_for",
                                 "move_arc", "call", "set", "gripper", "move_home"]))
    n = lambda: draw(NUMBERS)  # noqa: E731
    if kind == "repeat" and depth < 3:
        body = ", ".join(draw(st.lists(steps(depth + 1), max_size=3)))
        return f"{{repeat: {{times: {n()}, as: i, steps: [{body}]}}}}"
    if kind in ("move_joint", "move_line"):
        extra = draw(st.sampled_from(["", ", relative: true", ", tool: true", f", speed: {n()}", f", radius: {n()}"]))
        return f"{{{kind}: {{to: [{', '.join(n() for _ in range(draw(st.integers(0, 7))))}]{extra}}}}}"
    if kind == "move_arc":
        return f"{{move_arc: {{via: [{', '.join(n() for _ in range(6))}], to: [{', '.join(n() for _ in range(6))}]}}}}"
    if kind == "gpio":
        return f"{{gpio: {{tool: {n()}, value: {draw(SCALARS)}}}}}"
    if kind == "wait_for":
        return f"{{wait_for: {{input: {{controller: {n()}}}, value: {n()}, timeout: {n()}}}}}"
    if kind == "call":
        return f"{{call: {draw(st.sampled_from(['self.yaml', 'missing.yaml', '/dev/zero', '.', '..']))}}}"
    if kind == "set":
        name = draw(st.sampled_from(["tcp_offset", "gravity", "world_offset", "collision_sensitivity", "tcp_load"]))
        return f"{{set: {{{name}: [{', '.join(n() for _ in range(draw(st.integers(1, 6))))}]}}}}"
    if kind == "gripper":
        return f"{{gripper: {draw(SCALARS)}}}"
    if kind == "move_home":
        return f"{{move_home: {{speed: {n()}}}}}"
    return f"{{wait: {draw(SCALARS)}}}"


@settings(max_examples=60, deadline=6000, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(body=st.lists(steps(), min_size=1, max_size=6),
       header=st.sampled_from(["", "vars: {x: 1e300}\n", "units: {angles: rad}\n", "defaults: {speed: .nan}\n"]))
def test_fuzzed_recipes_validate_or_fail_with_located_problems(write, body, header):
    path = write("self.yaml", "version: 1\n" + header + "steps:\n" + "".join(f"  - {s}\n" for s in body))
    try:
        validate(path)
    except RecipeInvalid as exc:
        assert exc.problems
        assert all(p.mark.line >= 1 and p.mark.column >= 1 and p.mark.file for p in exc.problems)
