"""`--json` prints exactly one parseable document for every command, errors included."""

from __future__ import annotations

import json

import pytest

from ..inprocess import invoke
from .test_register_coverage import FRIENDLY

SKIP_STREAMING = {"monitor"}  # a live dashboard: no JSON mode (it says so in its help)


@pytest.fixture(scope="module")
def environ(tmp_path_factory):
    return {"XDG_STATE_HOME": str(tmp_path_factory.mktemp("state")), "LITE6_SIM_SPEED": "1000",
            "LITE6_SIM_INPROCESS": "1"}


@pytest.mark.parametrize("argv", FRIENDLY + [["registers"], ["errors", "list"], ["decode", "00010002000113"],
                                              ["sim", "status"], ["proto", "get_state"]],
                         ids=lambda a: " ".join(a))
def test_one_json_document(argv, environ):
    invoke(["enable"], environ)
    invoke(["mode", "set", "position"], environ)
    result, env = invoke(["--json", *argv], environ)
    text = env.stdout.getvalue()
    doc = json.loads(text)  # exactly one document: json.loads rejects trailing data
    if result.exit_code != 0:
        assert "error" in doc and {"kind", "message"} <= set(doc["error"]), doc
    assert text.count("\n") == 1


def test_human_output_is_plain_when_piped(environ):
    result, env = invoke(["status"], environ)
    out = env.stdout.getvalue()
    assert "state" in out and "joints (deg)" in out and "\x1b[" not in out
