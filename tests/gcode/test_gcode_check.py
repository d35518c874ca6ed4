"""`lite6 gcode --check` rehearses the program on `recipe check`'s throwaway simulator, started
as the target is: a target the controller refuses fails the check as it fails `recipe check`
(exit 4), and a dwell longer than `pause-for` takes is refused before anything is sent."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from lite6cli.protocol import BY_NUMBER

from ..helpers import ROOT, private_env
from ..inprocess import invoke, sent_registers


def only_reads(err: str) -> bool:
    """Every frame the command sent the target was a read (get_*): nothing moved or was set."""
    sent = sent_registers(err)
    return bool(sent) and all(BY_NUMBER[r].name.startswith("get_") for r in sent)


@pytest.fixture
def environ(tmp_path):
    return private_env(tmp_path)


def gcode(environ, program: str, *args: str, json_out: bool = False):
    """`lite6 --trace gcode FILE ARGS` in this process, FILE holding `program`:
    (exit code, stdout, stderr)."""
    path = Path(environ["XDG_STATE_HOME"]).parent / "stdin.ngc"
    path.write_text(program)
    result, env = invoke(["--trace", *(["--json"] if json_out else []), "gcode", str(path), *args], environ)
    assert result.exception is None, result.exception
    return result.exit_code, env.stdout.getvalue(), env.stderr.getvalue().replace(str(path), "<stdin>")


def test_a_target_the_controller_refuses_fails_the_check_as_recipe_check_fails(environ, tmp_path):
    code, out, err = gcode(environ, "G1 X1 F3000\n", "--check")
    assert code == 4, (out, err)
    assert "<stdin>:1 (G1 X1 F3000) fails on the simulator" in err and "error 21" in err
    assert only_reads(err)  # the arm was only read
    recipe = tmp_path / "same.yaml"  # the same target as a recipe step: recipe check exits the same way
    pose = json.loads(invoke(["--json", "get", "position"], environ)[1].stdout.getvalue())["position"]
    recipe.write_text(f"version: 1\nsteps:\n  - move_line: {[1, *(round(v, 3) for v in pose[1:])]}\n")
    result, env = invoke(["recipe", "check", str(recipe)], environ)
    assert result.exit_code == code, env.stderr.getvalue()


def test_the_check_gives_the_rehearsed_duration_and_moves_nothing(environ):
    code, out, err = gcode(environ, (ROOT / "recipes" / "gcode" / "square.ngc").read_text(), "--check", json_out=True)
    assert code == 0, err
    doc = json.loads(out)
    assert doc["checked"] is True and doc["simulated"] > 1
    assert only_reads(err)


@pytest.mark.parametrize("check", [True, False])
def test_a_dwell_past_the_pause_limit_is_refused_before_sending(environ, check):
    code, out, err = gcode(environ, "G0 X200 Y0 Z200\nG4 P100000\n", *(["--check"] if check else []))
    assert code == 2, (out, err)
    assert "<stdin>:2:1: G4 P100000: a dwell is at most 3600 s" in err
    assert only_reads(err)


def test_a_dwell_at_the_limit_is_rehearsed_without_waiting_for_it(environ):
    code, out, err = gcode(environ, "G4 P3600\n", "--check", json_out=True)
    assert code == 0, err
    assert json.loads(out)["simulated"] == pytest.approx(3600, abs=1)


@pytest.mark.parametrize("check", [True, False])
def test_a_target_typed_in_metres_is_refused_before_sending(environ, check):
    code, out, err = gcode(environ, "G0 X200 Y0 Z200\nG1 X0.25 Y0 Z0.2 F3000\n", *(["--check"] if check else []))
    assert code == 2, (out, err)
    assert "<stdin>:2:" in err and "lengths are millimetres" in err and "outside the workspace" not in err, err
    assert only_reads(err)
