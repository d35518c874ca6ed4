"""The record of the step a running recipe is on (app/runrecord.py, recipe/liverun.py), which
`lite6 view RECIPE` follows: written as the arm goes from step to step, 0600, and true at the end
however the run ended."""

from __future__ import annotations

import os
import stat
import subprocess
import sys

from lite6cli.app import runrecord
from lite6cli.cli.liveview import run_markdown

from ..helpers import ROOT, private_env
from ..inprocess import runner
from ..plot.recipes import recipe

TWO_MOVES = recipe("two moves", "move_line: a", "wait: 0.05", "move_line: {to: c, radius: 5}", "move_line: a")


def _recorded(monkeypatch) -> list[dict]:
    """Every record written, in order (the file itself keeps only the last)."""
    seen: list[dict] = []
    write = runrecord.write

    def spy(path: str, data) -> None:
        seen.append(dict(data))
        write(path, data)

    monkeypatch.setattr(runrecord, "write", spy)
    return seen


def test_a_run_records_each_step_the_arm_is_on(tmp_path, monkeypatch):
    recipe = tmp_path / "two.yaml"
    recipe.write_text(TWO_MOVES)
    env = private_env(tmp_path, sim_speed=50)
    seen = _recorded(monkeypatch)
    code, _, err = runner(env)("run", str(recipe))
    assert code == 0, err
    running = [d for d in seen if d["state"] == "running" and "step" in d]
    # every step in order, each once: the one the arm is on (with the blend, step 4 is sent
    # while step 3 moves: the record names step 3 until the controller finishes it)
    assert [d["step"] for d in running] == [1, 2, 3, 4]
    # `at`: the motion step whose end the arm goes to, or (during the wait) last reached
    assert [d["at"] for d in running] == [1, 1, 3, 4]
    assert running[1]["action"] == "wait" and running[2]["label"] == "move_line c"
    assert all(d["pid"] == os.getpid() and d["steps"] == 4 and d["target"] == "sim://default" for d in seen)
    path = runrecord.record_path(env, str(recipe), "sim://default")
    final = runrecord.read(path)
    assert final["state"] == "completed" and final["steps_run"] == 4
    assert final["recipe"] == str(recipe.resolve())
    assert stat.S_IMODE(os.stat(path).st_mode) == 0o600
    assert stat.S_IMODE(os.stat(os.path.dirname(path)).st_mode) == 0o700


def test_a_dry_run_writes_no_record(tmp_path):
    recipe = tmp_path / "two.yaml"
    recipe.write_text(TWO_MOVES)
    env = private_env(tmp_path)
    code, _, err = runner(env)("--dry-run", "run", str(recipe))
    assert code == 0, err
    assert not os.path.exists(os.path.dirname(runrecord.record_path(env, str(recipe), "sim://default")))


def test_a_stopped_run_says_where_and_why(tmp_path):
    recipe = tmp_path / "fails.yaml"
    recipe.write_text(TWO_MOVES.replace("  - wait: 0.05\n",
                                        "  - wait_for: {input: {controller: 2}, value: 1, timeout: 0.2}\n"))
    env = private_env(tmp_path, sim_speed=50)
    code, _, err = runner(env)("run", str(recipe))
    assert code != 0 and "step 2" in err
    data = runrecord.read(runrecord.record_path(env, str(recipe), "sim://default"))
    assert data["state"] == "stopped" and data["step"] == 2 and "did not read 1" in data["reason"]
    text, step = run_markdown(data, data["digest"], "sim://default")
    assert "stopped at step 2 of 4" in text and step is None


def test_a_stop_step_is_a_stop_in_the_record(tmp_path):
    recipe = tmp_path / "stops.yaml"
    recipe.write_text(TWO_MOVES.replace("  - wait: 0.05\n", "  - stop: {message: enough, exit: 0}\n"))
    env = private_env(tmp_path, sim_speed=50)
    code, _, err = runner(env)("run", str(recipe))
    assert code == 0, err
    data = runrecord.read(runrecord.record_path(env, str(recipe), "sim://default"))
    assert data["state"] == "stopped" and "enough" in data["reason"]


def test_the_view_says_what_is_true_of_the_record(tmp_path):
    digest = "d" * 64
    running = {"format": 1, "pid": os.getpid(), "digest": digest, "state": "running", "steps": 4, "step": 2,
               "label": "wait 1", "where": "r.yaml:9", "path": "r:9", "at": 1}
    expected = f"**running** (pid {os.getpid()}): step 2 of 4: wait 1 (r:9)"
    assert run_markdown(running, digest, "sim://default") == (expected, 0)
    # another version of the recipe: its step numbers are not this page's
    text, step = run_markdown(running, "e" * 64, "sim://default")
    assert "another version" in text and step is None
    # a run whose process is gone (killed) is not running, whatever its record says
    gone = subprocess.Popen([sys.executable, "-c", "pass"])
    gone.wait()
    text, step = run_markdown({**running, "pid": gone.pid}, digest, "sim://default")
    assert "ended without a word" in text and step is None
    assert "none of this recipe on sim://default" in run_markdown(None, digest, "sim://default")[0]


def test_the_watcher_reads_only_a_changed_file(tmp_path):
    path = str(tmp_path / "runs" / "r.json")
    watch = runrecord.Watcher(path)
    assert not watch.poll() and watch.data is None  # none yet
    runrecord.write(path, {"pid": 1, "state": "running", "step": 1})
    assert watch.poll() and watch.data["step"] == 1
    assert not watch.poll()
    runrecord.write(path, {"pid": 1, "state": "running", "step": 2})
    assert watch.poll() and watch.data["step"] == 2
    with open(path, "w") as fh:
        fh.write("{not json")
    assert watch.poll() and watch.data is None  # a reader never raises
    os.unlink(path)
    assert not watch.poll()


def test_the_record_is_per_recipe_and_target(tmp_path):
    env = private_env(tmp_path)
    a = runrecord.record_path(env, str(ROOT / "recipes" / "pick_and_place.yaml"), "sim://default")
    assert a != runrecord.record_path(env, str(ROOT / "recipes" / "pick_and_place.yaml"), "tcp://127.0.0.1:2602")
    assert a != runrecord.record_path(env, str(ROOT / "recipes" / "palletize.yaml"), "sim://default")
    assert os.path.basename(a).startswith("pick_and_place-")


def test_the_python_api_writes_the_same_record(tmp_path):
    import lite6cli as lite6

    recipe_file = tmp_path / "two.yaml"
    recipe_file.write_text(TWO_MOVES)
    env = private_env(tmp_path, sim_speed=50)
    with lite6.connect(environ=env) as arm:
        arm.enable()
        result = lite6.run_recipe(recipe_file, arm)
    assert result.steps_run == 4
    data = runrecord.read(runrecord.record_path(env, str(recipe_file), "sim://default"))
    assert data["state"] == "completed" and data["steps_run"] == 4 and data["pid"] == os.getpid()
