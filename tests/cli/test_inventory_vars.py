"""Inventory vars made true for an arm named by the inventory (docs/AUTOMATION.md §1):
`lite6_scene`, the arm's own keep-out scene (after --scene and LITE6_SCENE, before the config's)."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

from tests.helpers import ROOT, private_env
from tests.inprocess import runner

CELL = ROOT / "recipes" / "data" / "cell_scene.yaml"
INTO_THE_POST = ("move", "joint", "45", "60", "120", "0", "0", "0", "--speed", "60")  # the forearm meets 'post'
FAR = "margin: 5\nobjects:\n  far: {sphere: {center: [-2000, -2000, 0], radius: 10}}\n"


def test_the_inventory_scene_is_the_named_arms_own(tmp_path: Path) -> None:
    env = private_env(tmp_path)
    folder = tmp_path / "config" / "lite6"
    folder.mkdir(parents=True)
    shutil.copy(CELL, folder / "cell.yaml")
    (folder / "inventory.yaml").write_text("cell:\n  hosts:\n    a: {lite6_target: 'sim://a', lite6_scene: cell.yaml}\n"
                                           "    b: {lite6_target: 'sim://b'}\n")
    (tmp_path / "far.yaml").write_text(FAR)
    run = runner(env)
    assert run("sim", "reset", "a")[0] == 0 and run("sim", "reset", "b")[0] == 0
    code, out, _ = run("-r", "a", "scene", "show")  # relative to the inventory's folder
    assert code == 0 and str(folder / "cell.yaml") in out
    assert run("-r", "a", "enable")[0] == 0
    code, _, err = run("-r", "a", *INTO_THE_POST)
    assert code == 2 and "'post'" in err and "nothing" in err
    assert run("-r", "a", "--json", "get", "joints")[1].count("0.0") == 6  # it did not move
    # another arm of the inventory has no scene of its own; --scene (and LITE6_SCENE) come first
    code, _, err = run("-r", "b", "scene", "show")
    assert code == 2 and "no scene is in force" in err
    assert run("-r", "a", "--scene", str(tmp_path / "far.yaml"), *INTO_THE_POST)[0] == 0
    assert runner({**env, "LITE6_SCENE": str(tmp_path / "far.yaml")})("-r", "a", "move", "joint", "0", "0", "0", "0",
                                                                      "0", "0", "--speed", "60")[0] == 0
    # before the config's scene: the config names the far one, the arm's own is in force
    (folder / "config.yaml").write_text(f"scene: {tmp_path / 'far.yaml'}\n")
    code, out, _ = run("-r", "a", "scene", "show")
    assert code == 0 and "cell.yaml" in out
    code, out, _ = run("-r", "b", "scene", "show")
    assert code == 0 and "far.yaml" in out


def sent(err: str) -> list[str]:
    """The registers a --trace run sent."""
    return [line.split("  ")[1].split()[0] for line in err.splitlines() if line.startswith("-> ")]


def test_tcp_offset_and_payload_are_made_true_once_by_name_only(tmp_path: Path) -> None:
    from tests.helpers import run_lite6, serving

    with serving(speed=50) as sim:
        env = private_env(tmp_path)
        folder = tmp_path / "config" / "lite6"
        folder.mkdir(parents=True)
        (folder / "inventory.yaml").write_text(
            "cell:\n  vars:\n    lite6_payload: [0.4, 0, 0, 20]\n  hosts:\n"
            f"    a:\n      lite6_target: {sim.target}\n      lite6_tcp_offset: [0, 0, 50, 0, 0, 0]\n")
        # by target: the inventory's vars are not this name's, nothing is written
        out = run_lite6(["-r", sim.target, "--trace", "status"], env)
        assert out.returncode == 0 and not [r for r in sent(out.stderr) if r.startswith("set_")]
        # by name: read, compared, written (and said), once
        out = run_lite6(["-r", "a", "--trace", "--json", "status"], env)
        assert out.returncode == 0, out.stderr
        assert [r for r in sent(out.stderr) if r.startswith("set_")] == ["set_tcp_offset", "set_state",
                                                                         "set_load_param"]
        assert "a: lite6_tcp_offset made true: 0 0 50 0 0 0 (was 0 0 0 0 0 0)" in out.stderr
        assert run_lite6(["-r", sim.target, "--json", "get", "tcp-offset"], env).stdout.count("50.0") == 1
        load = run_lite6(["-r", sim.target, "--json", "get", "tcp-load"], env).stdout
        assert '"mass": 0.4' in load and "20.0" in load
        again = run_lite6(["-r", "a", "--trace", "status"], env)  # a repeat changes nothing
        assert again.returncode == 0 and not [r for r in sent(again.stderr) if r.startswith("set_")]
        assert "made true" not in again.stderr
        # the mass alone: compared and written with the centre the arm has
        assert run_lite6(["-r", sim.target, "set", "tcp-load", "0.4", "0", "0", "30"], env).returncode == 0
        (folder / "inventory.yaml").write_text((folder / "inventory.yaml").read_text().replace(
            "lite6_payload: [0.4, 0, 0, 20]", "lite6_payload: 0.4"))
        out = run_lite6(["-r", "a", "--trace", "status"], env)
        assert out.returncode == 0 and not [r for r in sent(out.stderr) if r.startswith("set_")]
        # the Python API leaves them to the script
        import lite6cli as lite6

        assert run_lite6(["-r", sim.target, "set", "tcp-offset", "0", "0", "0", "0", "0", "0"], env).returncode == 0
        with lite6.connect("a", environ=env) as arm:
            assert arm.target == sim.target
        assert run_lite6(["-r", sim.target, "--json", "get", "tcp-offset"], env).stdout.count("50.0") == 0
        # --check writes nothing, the inventory's vars included
        assert run_lite6(["-r", sim.target, "set", "tcp-load", "1", "0", "0", "0"], env).returncode == 0
        out = run_lite6(["-r", "a", "--trace", "set", "tcp-offset", "0", "0", "50", "0", "0", "0", "--check"], env)
        assert out.returncode == 0 and not [r for r in sent(out.stderr) if r.startswith("set_")]
        assert "lite6_payload differ from the arm's; not applied: --check writes nothing" in out.stderr
        # another lite6 process moving the arm holds its lease: not applied meanwhile, and said
        from lite6cli.app.lease import take

        held = take(env, sim.target, 0.0, "lite6 move joint (another process)")
        try:
            out = run_lite6(["-r", "a", "--trace", "status"], env)
        finally:
            os.close(held)
        assert out.returncode == 0 and not [r for r in sent(out.stderr) if r.startswith("set_")]
        assert "lite6_payload not applied" in out.stderr and "another lite6 process" in out.stderr
        assert '"mass": 1.0' in run_lite6(["-r", sim.target, "--json", "get", "tcp-load"], env).stdout
        # a bad value: exit 2, named, nothing sent
        (folder / "inventory.yaml").write_text(f"cell:\n  hosts:\n    a:\n      lite6_target: {sim.target}\n"
                                               "      lite6_tcp_offset: [0, 0, 50]\n")
        out = run_lite6(["-r", "a", "--trace", "status"], env)
        assert out.returncode == 2 and "lite6_tcp_offset must be a list of 6 numbers" in out.stderr
        assert sent(out.stderr) == []  # refused before connecting
