"""`recipe check --view`: the check's verdict, then the page `lite6 view FILE` serves (a browser
looks at it in tests/plot/test_view_browser.py), then the check's exit code."""

from __future__ import annotations

import json

import pytest

from ..helpers import ROOT, private_env, run_lite6
from ..ports import free_control_port

pytest.importorskip("viser", reason="the view extra (viser) is not installed")

RECIPE = str(ROOT / "recipes" / "pick_and_place.yaml")
WALL = "objects:\n  wall: {box: {center: [250, -100, 60], size: [60, 60, 120]}}\n"  # under `pick`


def _port() -> str:
    return str(free_control_port())


def test_a_passing_check_reports_then_serves(tmp_path):
    r = run_lite6(["recipe", "check", RECIPE, "--view", "--port", _port(), "--seconds", "0.5"],
                  private_env(tmp_path, sim_speed=50))
    assert r.returncode == 0, r.stderr
    report, _, url = r.stdout.rpartition("lite6 view: ")
    assert "valid; 26 steps" in report and url.startswith("http://127.0.0.1:")


def test_json_keeps_stdout_to_the_one_document(tmp_path):
    r = run_lite6(["--json", "recipe", "check", RECIPE, "--view", "--port", _port(), "--seconds", "0.5"],
                  private_env(tmp_path, sim_speed=50))
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["valid"] is True
    assert "lite6 view: http://127.0.0.1:" in r.stderr


def test_a_contact_is_served_red_and_the_exit_code_is_the_checks(tmp_path):
    scene = tmp_path / "wall.yaml"
    scene.write_text(WALL)
    r = run_lite6(["--scene", str(scene), "recipe", "check", RECIPE, "--view", "--port", _port(),
                   "--seconds", "0.5"], private_env(tmp_path, sim_speed=50))
    assert r.returncode == 2, r.stderr
    assert "lite6 view: http://127.0.0.1:" in r.stdout
    warning, _, error = r.stderr.partition("lite6: error: ")
    assert "contact" in warning and "drawn in red on the page" in warning
    assert "wall" in error  # the verdict again, last, with its exit code


@pytest.mark.parametrize("option", [["--port", "8090"], ["--open"], ["--seconds", "3"], ["--bind", "127.0.0.1"]])
def test_the_pages_options_need_view(tmp_path, option):
    r = run_lite6(["recipe", "check", RECIPE, *option], private_env(tmp_path))
    assert r.returncode == 2
    assert f"{option[0]} is an option of the page: add --view" in r.stderr
    assert r.stdout == ""


def test_a_bad_bind_is_refused_before_the_rehearsal(tmp_path):
    r = run_lite6(["--trace", "recipe", "check", RECIPE, "--view", "--bind", "nowhere"], private_env(tmp_path))
    assert r.returncode == 2 and "--bind 'nowhere' is not an IP address" in r.stderr
    assert "->" not in r.stderr  # nothing sent
