"""`lite6 run`: events, progress, --start-at, --speed-scale, --dry-run, checkpoints and --resume, --step."""

from __future__ import annotations

import json
import re

import pytest

from lite6cli.recipe.checkpoint import default_path

from ..standin import StandIn
from .conftest import RECIPES, events

SMALL = """
    version: 1
    name: Small
    setup: {tcp_offset: [0, 0, 25, 0, 0, 0]}
    poses:
      a: {joints: [0, 10, 40, 0, 30, 0]}
      b: {joints: [30, 10, 40, 0, 30, 0]}
    steps:
      - move_joint: {to: a, speed: 90}
      - move_line: {to: [250, 0, 200, 180, 0, 0], speed: 200}
      - gripper: close
      - move_joint: {to: b, speed: 90}
      - log: "done with {2 * 2} moves"
    """

WAITS = """
    version: 1
    poses:
      a: {joints: [0, 10, 40, 0, 30, 0]}
      b: {joints: [30, 10, 40, 0, 30, 0]}
    steps:
      - move_joint: {to: a, speed: 90}
      - wait_for: {input: {controller: 2}, value: 1, timeout: 0.2}
      - move_joint: {to: b, speed: 90}
    """


def test_one_json_event_per_step(write, cli):
    write("small.yaml", SMALL)
    code, out, err = cli("--json", "run", "small.yaml")
    assert code == 0, out + err
    evs = events(out)
    assert [e["event"] for e in evs] == ["start"] + ["step"] * 5 + ["end"]
    assert evs[0] == {"event": "start", "recipe": "Small", "file": "small.yaml", "steps": 5, "start_at": 1,
                      "estimate": pytest.approx(evs[0]["estimate"])} and evs[0]["estimate"] > 0
    steps = evs[1:-1]
    assert [(e["step"], e["of"], e["action"], e["line"]) for e in steps] == [
        (1, 5, "move_joint", 8), (2, 5, "move_line", 9), (3, 5, "gripper", 10), (4, 5, "move_joint", 11),
        (5, 5, "log", 12)]
    assert all(e["file"] == "small.yaml" and e["duration"] >= 0 and e["elapsed"] >= 0 for e in steps)
    assert steps[-1]["message"] == "done with 4 moves" and steps[-1]["remaining"] == 0
    assert evs[-1]["steps_run"] == 5 and evs[-1]["joints"] == pytest.approx([30, 10, 40, 0, 30, 0], abs=0.01)


def test_progress_goes_to_stderr_and_a_line_per_step_with_v(write, cli):
    write("small.yaml", SMALL)
    code, out, err = cli("run", "small.yaml")
    assert code == 0
    assert out.startswith("Small: 5 of 5 steps done in ")
    assert "running Small (small.yaml): 5 steps, about " in err and "  done with 4 moves" in err
    assert "step 2 of 5" not in err and "\r" not in err  # not a terminal: no bar, no step lines without -v
    code, out, err = cli("run", "small.yaml", "-v")
    assert code == 0 and out.startswith("Small: 5 of 5 steps done in ")
    assert "running Small (small.yaml): 5 steps, about " in err and "\r" not in err
    assert re.search(r"step 2 of 5  move_line \[250, 0, 200, 180, 0, 0\]  \(small\.yaml:9\)  "
                     r"\d+\.\d s elapsed, ~\d+\.\d s left", err)
    assert "  done with 4 moves" in err


def test_start_at_runs_the_setup_then_from_step_n(write, cli):
    write("small.yaml", SMALL)
    code, out, _ = cli("--json", "run", "small.yaml", "--start-at", "4")
    assert code == 0
    evs = events(out)
    assert [e["step"] for e in evs if e.get("event") == "step"] == [4, 5]
    assert evs[-1]["start_at"] == 4 and evs[-1]["steps_run"] == 2
    _, out, _ = cli("--json", "get", "tcp-offset")
    assert json.loads(out)["tcp_offset"][2] == pytest.approx(25)


@pytest.mark.parametrize("args,needle", [
    (["--start-at", "6"], "--start-at 6: the recipe has 5 steps"),
    (["--start-at", "0"], "0 is not in the range x>=1"),
    (["--start-at", "2", "--resume"], "--resume and --start-at both choose the first step"),
    (["--speed-scale", "0"], "0<x<=1"),
    (["--speed-scale", "1.5"], "0<x<=1"),
    (["--resume"], "no checkpoint to resume from"),
    (["--quiet", "-v"], "--quiet and -v ask for less and for more"),
])
def test_bad_options_exit_2(write, cli, args, needle):
    write("small.yaml", SMALL)
    code, out, err = cli("run", "small.yaml", *args)
    assert code == 2 and needle in err, err


def _speeds(stderr: str) -> list[tuple[str, float]]:
    return [(m.group(1), float(m.group(2))) for m in re.finditer(r"^-> [0-9a-f ]+  (\w+) .*?speed=([-\d.e]+)",
                                                                 stderr, re.M)]


def test_speed_scale_scales_every_speed(cli):
    recipe = str(RECIPES / "draw_square_circle.yaml")
    code, _, full = cli("--dry-run", "run", recipe)
    assert code == 0
    code, _, half = cli("--dry-run", "run", recipe, "--speed-scale", "0.5")
    assert code == 0
    a, b = _speeds(full), _speeds(half)
    assert len(a) == 15 and {name for name, _ in a} >= {"move_joint", "move_line", "move_circle"}
    assert [n for n, _ in a] == [n for n, _ in b]
    assert all(y == pytest.approx(x * 0.5, rel=1e-6) for (_, x), (_, y) in zip(a, b))


def test_dry_run_moves_nothing(write, cli):
    write("small.yaml", SMALL)
    code, out, err = cli("--dry-run", "run", "small.yaml")
    assert code == 0 and "move_joint joints=" in err
    _, out, _ = cli("--json", "get", "joints")
    assert json.loads(out)["joints"] == [0.0] * 6


def test_an_invalid_recipe_sends_nothing(write, cli):
    write("bad.yaml", "version: 1\nsteps:\n  - move_line: {to: [250, 0, 200, 180, 0, 0], speed: 900}\n"
                      "  - gripper: shut\n")
    standin = StandIn()
    try:
        code, out, err = cli("--json", "-r", standin.target, "run", "bad.yaml")
    finally:
        standin.close()
    assert code == 2 and standin.frames == []
    message = json.loads(out)["error"]["message"]
    assert message.startswith("bad.yaml is not a valid recipe (2 problems):\n")
    assert "bad.yaml:3:54: speed = 900 is outside the allowed range 0 .. 500 mm/s\n" in message
    assert "bad.yaml:4:14: gripper: expected open | close | stop, got shut" in message


def test_stop_checkpoint_and_resume(write, cli, served, recipe_env):
    path = write("waits.yaml", WAITS)
    code, out, err = cli("--json", "-r", served.target, "run", "waits.yaml")
    assert code == 3, out + err
    evs = events(out)
    assert [e["step"] for e in evs if e.get("event") == "step"] == [1]
    stopped = [e for e in evs if e.get("event") == "stopped"]
    assert stopped == [{"event": "stopped", "step": 2, "of": 3, "action": "wait_for",
                        "label": "wait for controller input 2 = 1", "file": "waits.yaml", "line": 7,
                        "reason": "the input did not read 1 within 0.2 s", "arm_stopped": True}]
    error = evs[-1]["error"]
    assert error["kind"] == "timeout" and error["message"].startswith("step 2 of 3 (waits.yaml:7, wait for ")
    assert f"`lite6 -r {served.target} run waits.yaml --resume` continues from step 2" in error["hint"]
    checkpoint = default_path(path, recipe_env, served.target)  # one per recipe and arm
    saved = json.loads(checkpoint.read_text())
    assert saved["next_step"] == 2 and saved["stopped_at"] == "waits.yaml:7" and saved["steps"] == 3
    assert served.call(lambda ctl: ctl.s.state) == 4

    served.call(lambda ctl: setattr(ctl.s.io, "controller_inputs", 1 << 2))  # the sensor arrives
    code, out, err = cli("--json", "-r", served.target, "run", "waits.yaml", "--resume")
    assert code == 0, out + err
    assert [e["step"] for e in events(out) if e.get("event") == "step"] == [2, 3]
    assert not checkpoint.exists()
    assert served.call(lambda ctl: round(ctl.s.joints[0], 4)) == pytest.approx(0.5236, abs=1e-3)


def test_resume_refuses_a_changed_recipe(write, cli, served, tmp_path):
    path = write("waits.yaml", WAITS)
    custom = tmp_path / "my.checkpoint"
    code, _, _ = cli("-r", served.target, "run", "waits.yaml", "--checkpoint", str(custom))
    assert code == 3 and json.loads(custom.read_text())["next_step"] == 2
    path.write_text(path.read_text() + "# a changed comment is a changed recipe\n")
    code, _, err = cli("-r", served.target, "run", "waits.yaml", "--resume", "--checkpoint", str(custom))
    assert code == 2
    assert "the recipe changed since the checkpoint was written: refusing to resume" in err
    assert served.call(lambda ctl: ctl.s.state) == 4  # nothing moved


def test_resume_refuses_another_recipes_checkpoint(write, cli, served, tmp_path):
    write("waits.yaml", WAITS)
    write("other.yaml", WAITS)
    custom = tmp_path / "cp.json"
    assert cli("-r", served.target, "run", "waits.yaml", "--checkpoint", str(custom))[0] == 3
    code, _, err = cli("-r", served.target, "run", "other.yaml", "--resume", "--checkpoint", str(custom))
    assert code == 2 and "is for another recipe" in err


def test_the_recipe_names_the_robot_and_the_command_line_wins(write, cli, served):
    write("r.yaml", f"version: 1\nrobot: {served.target}\nsteps:\n  - move_joint: [20, 0, 30, 0, 30, 0]\n")
    code, out, err = cli("run", "r.yaml")
    assert code == 0, err
    assert served.call(lambda ctl: round(ctl.s.joints[0], 3)) == pytest.approx(0.349, abs=1e-3)
    write("r2.yaml", "version: 1\nrobot: tcp://127.0.0.1:1\nsteps:\n  - move_joint: [10, 0, 30, 0, 30, 0]\n")
    code, out, err = cli("-r", "sim", "run", "r2.yaml")
    assert code == 0, err


def test_step_mode_confirms_each_step(write, lite6, tmp_path):
    path = write("small.yaml", SMALL)
    r = lite6("--json", "run", str(path), "--step", input="y\ns\nq\n")
    assert r.returncode == 130, r.stderr
    evs = events(r.stdout)
    assert [e["step"] for e in evs if e.get("event") == "step"] == [1]
    assert [e["step"] for e in evs if e.get("event") == "stopped"] == [3]
    assert "step 2 of 5: move_line [250, 0, 200, 180, 0, 0]" in r.stderr and "[Y]es / [s]kip / [q]uit" in r.stderr
    assert evs[-1]["error"]["message"].endswith("stopped by the operator; the arm is stopped")


def test_json_error_lists_every_problem_with_its_place(tmp_path):
    import json as _json
    import subprocess
    import sys

    bad = tmp_path / "bad.yaml"
    bad.write_text("version: 1\nsteps:\n  - move_joint: [0, 0, -30, 0, 0, 0]\n  - wait: -1\n  - fly: 3\n")
    r = subprocess.run([sys.executable, "-m", "lite6cli", "--json", "run", str(bad)], capture_output=True,
                       text=True, env={"XDG_STATE_HOME": str(tmp_path), "PATH": "/usr/bin:/bin", "LITE6_SIM_INPROCESS": "1"}, timeout=60)
    assert r.returncode == 2
    err = _json.loads(r.stdout)["error"]
    places = [(d["line"], d["column"]) for d in err["details"]]
    assert len(places) == 3 and [line for line, _ in places] == [3, 4, 5]
    assert all(d["file"].endswith("bad.yaml") and d["message"] for d in err["details"])
