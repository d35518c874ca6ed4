"""Rendering and environment rules: rich only on a terminal, NO_COLOR honoured, JSON clean."""

from __future__ import annotations

import io
import json

from lite6cli.app.env import Environment
from lite6cli.app.output import emit, format_value, print_error, print_table


def make_env(tty: bool, environ: dict | None = None, json_mode: bool = False) -> Environment:
    env = Environment(stdout=io.StringIO(), stderr=io.StringIO(), environ=environ or {})
    env.stdout_isatty = tty
    env.json = json_mode
    return env


def test_color_only_on_a_terminal_without_no_color():
    assert make_env(True).color
    assert not make_env(False).color
    assert not make_env(True, {"NO_COLOR": ""}).color
    assert not make_env(True, json_mode=True).color


def test_plain_table_is_aligned_text():
    env = make_env(False)
    print_table(env, ("field", "value"), [("speed", 100.0), ("pose", (1.5, -0.0))])
    lines = env.stdout.getvalue().splitlines()
    assert lines == ["field  value", "speed  100", "pose   1.5, 0"]


def test_rich_table_on_a_terminal():
    env = make_env(True)
    print_table(env, ("field", "value"), [("speed", 100.0)], title="t")
    out = env.stdout.getvalue()
    assert "speed" in out and "100" in out and ("┃" in out or "│" in out)


def test_emit_json_is_one_document_with_non_finite_floats_named():
    env = make_env(False, json_mode=True)
    emit(env, {"a": float("inf"), "b": (1, 2)}, lambda e, d: None)
    assert json.loads(env.stdout.getvalue()) == {"a": "inf", "b": [1, 2]}


def test_errors_go_to_stderr_or_json_stdout():
    env = make_env(False)
    print_error(env, "bad-input", "nope", "try this")
    assert env.stdout.getvalue() == "" and "lite6: error: nope" in env.stderr.getvalue()
    env = make_env(False, json_mode=True)
    print_error(env, "bad-input", "nope")
    assert json.loads(env.stdout.getvalue()) == {"error": {"kind": "bad-input", "message": "nope"}}


def test_format_value():
    assert format_value(3.14159265) == "3.141593"
    assert format_value(float("inf")) == "+inf"
    assert format_value(b"\x01\x02") == "01 02"
    assert format_value(None) == "-"


def test_a_dry_run_reports_no_result_no_controller_gave():
    env = make_env(False)
    env.dry_run = True
    emit(env, {"fence": "on"}, lambda e, d: e.stdout.write("fence set to on\n"))
    assert env.stdout.getvalue() == "dry run: nothing was sent; the frames above are what the command sends\n"
    said = make_env(False)
    said.dry_run = True  # a command that says its own dry run keeps its words
    emit(said, {"dry_run": True}, lambda e, d: e.stdout.write("dry run: the frames above would enable\n"))
    assert said.stdout.getvalue() == "dry run: the frames above would enable\n"
    as_json = make_env(False, json_mode=True)
    as_json.dry_run = True
    emit(as_json, {"fence": "on"}, lambda e, d: e.stdout.write("fence set to on\n"))
    assert json.loads(as_json.stdout.getvalue()) == {"fence": "on"}
