"""`lite6 scene show|check` and the scene in force (--scene, LITE6_SCENE, the config's scene:)."""

from __future__ import annotations

import json

from tests.helpers import ROOT, private_env
from tests.inprocess import runner

CELL = str(ROOT / "recipes" / "data" / "cell_scene.yaml")


def test_show_lists_the_objects(tmp_path):
    run = runner(private_env(tmp_path))
    code, out, _ = run("scene", "show", CELL)
    assert code == 0
    assert "4 object(s), 10 mm kept clear" in out
    assert "post: cylinder radius 40 mm, 600 mm high, standing at (250, 250, 0)" in out
    assert "fixture: box 80 x 80 x 100 mm centred at (300, -150, 50), turned 30 deg; the tool may enter" in out
    code, out, _ = run("--json", "scene", "show", CELL)
    doc = json.loads(out)
    assert [o["name"] for o in doc["objects"]] == ["table", "post", "lamp", "fixture"]
    assert doc["objects"][3]["allow"] == "tool"


def test_the_scene_in_force_comes_from_the_option_the_environment_or_the_config(tmp_path):
    env = private_env(tmp_path)
    run = runner(env)
    code, _, err = run("scene", "show")
    assert code == 2 and "no scene is in force" in err
    assert run("--scene", CELL, "scene", "show")[0] == 0
    assert run("scene", "show", "--scene", CELL)[0] == 0  # after the verb too
    assert runner({**env, "LITE6_SCENE": CELL})("scene", "show")[0] == 0
    (tmp_path / "config" / "lite6").mkdir(parents=True)
    (tmp_path / "config" / "lite6" / "config.yaml").write_text(f"scene: {CELL}\n")
    code, out, _ = run("scene", "show")
    assert code == 0 and CELL in out


def test_check_says_whether_the_arm_is_clear(tmp_path):
    run = runner(private_env(tmp_path))
    code, out, _ = run("scene", "check", CELL)  # a fresh arm, all joints at zero
    assert code == 0 and "the arm is clear of the 4 object(s)" in out
    code, out, _ = run("scene", "check", CELL, "--joints", "45", "60", "120", "0", "0", "0")
    assert code == 1
    assert "the forearm touches 'post'" in out
    code, out, _ = run("--json", "scene", "check", CELL, "--joints", "0", "90", "100", "0", "0", "0")
    doc = json.loads(out)
    assert code == 1 and doc["clear"] is False
    assert {c["object"] for c in doc["contacts"]} == {"table"}


def test_a_bad_scene_is_named_by_file_line_and_column_and_nothing_is_sent(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("margin: 5\nobjects:\n  a: {sphere: {center: [0, 0], radius: 3}}\n")
    run = runner(private_env(tmp_path))
    code, _, err = run("--trace", "scene", "check", str(bad), "--joints", "0", "0", "0", "0", "0", "0")
    assert code == 2
    assert f"{bad}:3:24: objects.a.sphere.center: expected three numbers" in err
    assert "->" not in err  # nothing was sent
    bad.write_text("objects:\n  a: {sphere: {center: [0, 0, 900], radius: 3}, colour: red}\n")
    code, _, err = run("scene", "show", str(bad))
    assert code == 2 and f"{bad}:2:" in err and "objects.a.colour: unknown key" in err
    code, _, err = run("scene", "show", str(tmp_path / "missing.yaml"))
    assert code == 2 and "cannot read the scene" in err


def test_out_of_range_joints_are_refused_before_connecting(tmp_path):
    run = runner(private_env(tmp_path))
    code, _, err = run("--trace", "scene", "check", CELL, "--joints", "0", "0", "0", "0", "0", "999")
    assert code == 2 and "->" not in err
