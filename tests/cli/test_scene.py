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


def test_a_simulator_given_the_scene_stops_a_move_through_the_post(tmp_path):
    from tests.helpers import run_lite6, serving

    env = private_env(tmp_path)
    with serving(50) as sim:
        def lite6(*args: str):
            return run_lite6(["-r", sim.target, *args], env)

        assert lite6("recover").returncode == 0
        assert lite6("move", "joint", "-30", "20", "60", "0", "40", "0").returncode == 0
        out = lite6("sim", "scene", "load", CELL, "--target", sim.target)
        assert out.returncode == 0, out.stderr
        assert "keeps clear of 4 object(s) (table, post, lamp, fixture) by 10 mm" in out.stdout
        # no scene on the client's side: the simulator itself stops the move at the post
        out = lite6("move", "joint", "90", "20", "60", "0", "40", "0")
        assert out.returncode == 4 and "31" in out.stderr + out.stdout, (out.stdout, out.stderr)
        j1 = json.loads(lite6("--json", "get", "joints").stdout)["joints"][0]
        assert -30 < j1 < 85
        assert lite6("sim", "scene", "clear", "--target", sim.target).returncode == 0
        assert lite6("recover").returncode == 0
        assert lite6("move", "joint", "90", "20", "60", "0", "40", "0").returncode == 0


def test_sim_serve_checks_its_scene_before_it_listens(tmp_path):
    from tests.helpers import run_lite6
    from tests.ports import free_control_port

    bad = tmp_path / "bad.yaml"
    bad.write_text("objects:\n  a: {box: {center: [0, 0, 500]}}\n")
    out = run_lite6(["sim", "serve", "--port", str(free_control_port()), "--scene", str(bad)], private_env(tmp_path))
    assert out.returncode == 2 and f"{bad}:2:" in out.stderr and "a box needs size" in out.stderr
