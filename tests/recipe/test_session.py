"""The run session (recipe/session.py) on its own, without Click: what `lite6 run`, the shell and a
Python script share. Requests are checked before anything is sent; a run ends with its document,
its line and its exit code; the checkpoint is written when a run stops and cleared when it ends."""

from __future__ import annotations

import io
import json

import pytest

from lite6cli.app.env import Environment
from lite6cli.errors import BadInput, ControllerError
from lite6cli.recipe import checkpoint as cp
from lite6cli.recipe import runner as runner_mod
from lite6cli.recipe.session import RunRequest, RunSession

from ..helpers import private_env

RECIPE = """\
version: 1
name: three moves
units: {angles: deg}
defaults: {speed: 150, acc: 2000, joint_speed: 40}
steps:
  - move_joint: {joints: [0, 20, 50, 0, 30, 0]}
  - move_line: {to: [0, 0, 20, 0, 0, 0], relative: true}
  - move_line: {to: [10, 0, 0, 0, 0, 0], relative: true}
"""


@pytest.fixture
def env(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    e = Environment(stdout=io.StringIO(), stderr=io.StringIO(), environ=private_env(tmp_path, sim_speed=200))
    yield e
    e.close()


@pytest.fixture
def recipe(tmp_path):
    path = tmp_path / "three.yaml"
    path.write_text(RECIPE)
    return path


class _NoArm(Environment):
    def arm(self):  # a refused request never connects
        raise AssertionError("the session connected")


@pytest.mark.parametrize("request_, verbose, message", [
    (dict(quiet=True), 1, "--quiet and -v"),
    (dict(resume=True, start_at=2), 0, "--resume and --start-at"),
    (dict(start_at=4), 0, "the recipe has 3 steps"),
    (dict(resume=True), 0, "no checkpoint to resume from"),
])
def test_a_bad_request_is_refused_before_anything_is_sent(tmp_path, recipe, request_, verbose, message):
    env = _NoArm(stdout=io.StringIO(), stderr=io.StringIO(), environ=private_env(tmp_path))
    env.verbose = verbose
    with pytest.raises(BadInput, match=message):
        RunSession(env, RunRequest(str(recipe), **request_))


def test_a_run_ends_with_its_document_line_and_code(env, recipe):
    session = RunSession(env, RunRequest(str(recipe), start_at=2, quiet=True))
    outcome = session.run()
    doc = outcome.document
    assert (doc["event"], doc["steps"], doc["start_at"], doc["steps_run"], doc["ok"]) == ("end", 3, 2, 2, True)
    assert outcome.summary.startswith("three moves: 2 of 3 steps done in ")
    assert outcome.exit_code == 0
    assert not session.checkpoint.exists()  # a completed run leaves none


def test_a_stopped_run_writes_the_checkpoint_and_a_resumed_session_finishes(env, recipe, tmp_path, monkeypatch):
    where = tmp_path / "cp.json"
    session = RunSession(env, RunRequest(str(recipe), checkpoint_file=str(where), quiet=True))
    hints = []
    real = session.on_stop

    def on_stop(index, op, reason):
        hints.append(real(index, op, reason))
        return hints[-1]

    session.on_stop = on_stop  # type: ignore[method-assign]

    real_finished = runner_mod.Runner._finished

    def fail_after_first(self, op, duration):
        real_finished(self, op, duration)
        if op.index == 0:
            raise ControllerError("injected after step 1", code=1)

    with monkeypatch.context() as m, pytest.raises(ControllerError, match="step 2 of 3"):
        m.setattr(runner_mod.Runner, "_finished", fail_after_first)
        session.run()
    data = json.loads(where.read_text())
    assert data["next_step"] == 2 and data["recipe"] == str(session.plan.path)
    assert hints == [f"`lite6 run {recipe} --resume --checkpoint {where}` continues from step 2 (checkpoint {where})"]
    assert cp.resume_from(where, session.plan) == 1

    again = RunSession(env, RunRequest(str(recipe), resume=True, checkpoint_file=str(where), quiet=True))
    outcome = again.run()
    assert (outcome.document["start_at"], outcome.document["steps_run"]) == (2, 2)
    assert not where.exists()


def test_the_recipe_s_exit_code_is_the_outcome_s(env, tmp_path):
    path = tmp_path / "stop.yaml"
    path.write_text("version: 1\nname: stopper\nsteps:\n  - stop: {message: enough, exit: 3}\n")
    outcome = RunSession(env, RunRequest(str(path), quiet=True)).run()
    assert outcome.exit_code == 3
    assert outcome.document["exit"] == 3 and outcome.document["stopped"] == "enough"
    assert outcome.summary.endswith("; enough")
