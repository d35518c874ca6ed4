"""`recipe check` starts from the target as it is (joints and settings read over the protocol) and
predicts what `lite6 run` then does there; it writes nothing to the target. On the default
target (in process, and the background simulator) and on `sim serve`."""

from __future__ import annotations

import json
import math
import textwrap
import time
from dataclasses import asdict

import pytest

from lite6cli.protocol.registers import BY_NUMBER
from lite6cli.recipe.pathplot import scene
from lite6cli.recipe.simcheck import check as simulate
from lite6cli.recipe.validate import display_path, load_plan

from ..helpers import private_env, serving, stop_simulators
from ..inprocess import invoke, sent_registers
from .conftest import events

SPEED = 10  # simulated seconds per wall second: a run's timing is measured in wall time
UNREACHABLE_WITH_OFFSET = """
    version: 1
    steps:
      - move_joint: [0, 10, 40, 0, 30, 0]
      - move_line: [250, 0, 350, 180, 0, 0]
    """
ENDS_WITH_THE_TCP = """
    version: 1
    steps:
      - move_joint: [10, 20, 50, 0, 30, 0]
      - move_line: {to: [0, 0, -30, 0, 0, 0], relative: true}
      - move_line: {to: [20, 10, 0, 0, 0, 0], relative: true}
    """
LONG_LINE = """
    version: 1
    steps:
      - move_line: {to: [200, -100, 200, 180, 0, 0], speed: 200}
      - move_line: {to: [200, 100, 200, 180, 0, 0], speed: 200}
    """


class Target:
    def __init__(self, kind: str, environ: dict, args: list[str], sim=None):
        self.kind, self.environ, self.args, self.sim = kind, environ, args, sim

    def __call__(self, *args: str) -> tuple[int, str, str]:
        result, env = invoke([*self.args, *args], self.environ)
        assert result.exception is None, result.exception
        return result.exit_code, env.stdout.getvalue(), env.stderr.getvalue()

    def ok(self, *args: str) -> str:
        code, out, err = self(*args)
        assert code == 0, out + err
        return out

    def pose(self) -> list[float]:
        return json.loads(self.ok("--json", "get", "position"))["position"]


def _target(kind: str, tmp_path):
    if kind == "served":
        with serving(SPEED) as sim:
            yield Target(kind, private_env(tmp_path), ["-r", sim.target], sim)
    elif kind == "background":
        try:
            yield Target(kind, private_env(tmp_path, sim_speed=SPEED, background=True), [])
        finally:
            stop_simulators(tmp_path)
    else:
        yield Target(kind, private_env(tmp_path, sim_speed=SPEED), [])


@pytest.fixture(params=["default", "served"])
def target(request, tmp_path):
    """The default target (the in-process simulator the suite uses) and `sim serve`."""
    yield from _target(request.param, tmp_path)


@pytest.fixture(params=["default", "background", "served"])
def every_target(request, tmp_path):
    """The same, and the real default: a background simulator."""
    yield from _target(request.param, tmp_path)


@pytest.fixture
def recipe(tmp_path):
    def put(text: str, name: str = "r.yaml") -> str:
        path = tmp_path / name
        path.write_text(textwrap.dedent(text).lstrip("\n"))
        return str(path)

    return put


def check(target: Target, path: str, *extra: str) -> tuple[int, dict | None, str]:
    code, out, err = target("--json", *extra, "recipe", "check", path)
    return code, (json.loads(out) if out.strip() else None), err


def test_after_set_tcp_offset_check_fails_the_step_run_then_fails(every_target, recipe):
    path = recipe(UNREACHABLE_WITH_OFFSET)
    code, data, err = check(every_target, path)
    assert code == 0 and data["start"]["settings_copied"] == [], err  # reachable with the flange as TCP
    every_target.ok("set", "tcp-offset", "0", "0", "200", "0", "0", "0")
    code, data, err = check(every_target, path)
    message = data["error"]["message"]
    assert code == 4 and "step 2 of 2" in message and "error 21" in message, data
    code, out, err = every_target("run", path)
    assert code == 4 and "step 2 of 2" in err and "error 21" in err, err  # the same step, the same error


def test_after_set_tcp_offset_check_ends_where_run_ends(target, recipe):
    path = recipe(ENDS_WITH_THE_TCP)
    target.ok("set", "tcp-offset", "0", "0", "200", "0", "0", "0")
    code, data, err = check(target, path)
    assert code == 0, err
    assert data["start"]["settings_copied"] == ["tcp-offset"]
    _, fresh, _ = check(target, path, "--dry-run")  # the flange as TCP: a different end
    assert math.dist(fresh["end"]["pose"][:3], data["end"]["pose"][:3]) > 100
    target.ok("run", path)
    ran = target.pose()
    assert math.dist(ran[:3], data["end"]["pose"][:3]) < 0.01, (ran, data["end"])
    assert ran[3:] == pytest.approx(data["end"]["pose"][3:], abs=1e-3)


def test_after_set_reduced_mode_check_times_the_run_as_it_goes(target, recipe):
    """A 20 mm/s cap: a 200 mm line takes about 10 s, not the 1 s a fresh arm would."""
    path = recipe(LONG_LINE)
    for line in (["reduced-tcp-speed", "20"], ["reduced-mode", "on"]):
        target.ok("set", *line)
    code, data, err = check(target, path)
    assert code == 0, err
    assert data["start"]["settings_copied"] == ["reduced-tcp-speed", "reduced-mode"]
    predicted = data["steps"][1]["duration"]
    _, fresh, _ = check(target, path, "--dry-run")
    assert predicted > 9 and fresh["steps"][1]["duration"] < 2, (predicted, fresh["steps"])
    code, out, err = target("--json", "run", path)
    assert code == 0, out + err
    steps = [e for e in events(out) if e.get("event") == "step"]
    assert len(steps) == 2
    ran = steps[1]["duration"] * SPEED  # wall seconds on a simulator SPEED times faster
    # the run sees the end at its next poll (0.05 s, 0.5 simulated s) and later on a busy machine
    assert predicted - 0.2 <= ran <= predicted + 2.0, (predicted, ran)


def test_check_starts_from_the_joints_the_arm_is_at(target, recipe):
    target.ok("enable")
    target.ok("move", "joint", "30", "10", "50", "0", "40", "0")
    before = target.pose()
    path = recipe("""
        version: 1
        steps:
          - move_line: {to: [0, 0, -40, 0, 0, 0], relative: true}
        """)
    code, data, err = check(target, path)
    assert code == 0, err
    assert data["start"]["joints"] == pytest.approx([30, 10, 50, 0, 40, 0], abs=1e-4)
    expected = [before[0], before[1], before[2] - 40]
    assert math.dist(data["end"]["pose"][:3], expected) < 0.01, (data["end"], before)
    target.ok("run", path)
    assert math.dist(target.pose()[:3], expected) < 0.01


def _readings(target: Target) -> dict:
    out = {"status": json.loads(target.ok("--json", "status"))}
    for what in ("joints", "tcp-offset", "tcp-load", "limits", "reduced-state", "world-offset", "gravity",
                 "collision-sensitivity", "approx-motion"):
        out[what] = json.loads(target.ok("--json", "get", what))
    return out


def test_check_writes_nothing_to_the_target(target, recipe):
    """The recipe's setup and steps change settings and move the arm: on the throwaway only."""
    for line in (["tcp-offset", "0", "0", "50", "0", "0", "0"], ["tcp-load", "0.4", "0", "0", "20"],
                 ["reduced-tcp-speed", "120"], ["reduced-mode", "on"], ["collision-sensitivity", "4"]):
        target.ok("set", *line)
    target.ok("enable")
    target.ok("move", "joint", "20", "10", "40", "0", "30", "0")
    path = recipe("""
        version: 1
        setup: {tcp_offset: [0, 0, 100, 0, 0, 0], reduced_mode: off}
        steps:
          - move_joint: [-40, 20, 60, 0, 40, 0]
          - set: {tcp_load: {mass: 0.8, center: [0, 0, 50]}, fence: on}
          - gpio: {controller: 2, value: 1}
          - gripper: close
          - move_line: {to: [0, 0, -30, 0, 0, 0], relative: true}
        """)
    before = _readings(target)
    settings = target.sim.call(lambda c: (asdict(c.s.settings), c.s.joints, c.s.io.controller_outputs)) \
        if target.sim else None
    code, out, err = target("--trace", "recipe", "check", path)
    assert code == 0, out + err
    sent = [BY_NUMBER[r].name for r in sent_registers(err)]
    assert "get_joint_pos" in sent and "get_reduced_state" in sent, sent
    assert all(name.startswith("get_") for name in sent), sent  # reads only
    assert "tcp-offset, tcp-load, collision-sensitivity" in out  # copied to the throwaway
    assert _readings(target) == before
    if target.sim is not None:
        assert target.sim.call(lambda c: (asdict(c.s.settings), c.s.joints, c.s.io.controller_outputs)) == settings


def test_an_arm_in_error_is_said_and_the_check_rehearses_as_after_recover(target, recipe):
    target.ok("set", "tcp-offset", "0", "0", "200", "0", "0", "0")
    code, _, _ = target("run", recipe(UNREACHABLE_WITH_OFFSET))
    assert code == 4  # the arm is now in error 21
    code, data, err = check(target, recipe("version: 1\nsteps:\n  - move_joint: [0, 10, 40, 0, 30, 0]\n",
                                           "ok.yaml"))
    assert code == 0, err
    assert data["start"]["error_code"] == 21
    assert "is in error 21" in err and "`lite6 run` refuses to start until `lite6 recover`" in err, err
    code, _, err = target("run", recipe("version: 1\nsteps:\n  - move_joint: [0, 10, 40, 0, 30, 0]\n", "ok.yaml"))
    assert code == 4 and "not ready" in err, err


def test_a_dry_run_or_no_target_starts_from_a_fresh_arm_and_says_so_in_one_line(tmp_path, recipe):
    environ = private_env(tmp_path, sim_speed=SPEED)
    path = recipe(ENDS_WITH_THE_TCP)
    invoke(["set", "tcp-offset", "0", "0", "200", "0", "0", "0"], environ)
    for args, said in ((["--dry-run"], "dry run: the check starts from a freshly powered-on arm"),
                       (["-r", "tcp://127.0.0.1:9"], "the check starts from a freshly powered-on arm")):
        result, env = invoke([*args, "--json", "recipe", "check", path], environ)
        err = env.stderr.getvalue()
        assert result.exit_code == 0, err
        assert err.count("\n") == 1 and said in err, err
        data = json.loads(env.stdout.getvalue())
        assert data["start"] == {"from": "fresh"}
    result, env = invoke(["recipe", "check", path], environ)
    assert "start: sim://default as it is now (its joints, its tcp-offset)" in env.stdout.getvalue()


def test_recipe_plot_from_target_draws_from_where_the_arm_is(target, recipe, tmp_path):
    """Without the flag the plot reads nothing (tests/plot: it sends nothing at all)."""
    path = recipe("""
        version: 1
        steps:
          - move_line: {to: [0, 0, -40, 0, 0, 0], relative: true}
        """)
    target.ok("enable")
    target.ok("move", "joint", "30", "10", "50", "0", "40", "0")
    before = target.pose()
    fresh = json.loads(target.ok("--json", "recipe", "plot", path, "-o", str(tmp_path / "a.svg")))
    here = json.loads(target.ok("--json", "recipe", "plot", path, "-o", str(tmp_path / "b.svg"), "--from-target"))
    assert fresh["digest"] != here["digest"] and here["ok"]
    assert target.pose() == before
    # the picture is the one of a rehearsal from the arm's joints
    joints = [math.radians(v) for v in json.loads(target.ok("--json", "get", "joints"))["joints"]]
    plan = load_plan(path)
    assert scene(plan, simulate(plan, joints=joints, trace=True), display=display_path(plan.path)).digest() \
        == here["digest"]


def test_an_arm_still_moving_is_said(recipe, tmp_path):
    with serving(1) as sim:
        target = Target("served", private_env(tmp_path), ["-r", sim.target], sim)
        target.ok("enable")
        target.ok("move", "joint", "60", "10", "40", "0", "30", "0", "--speed", "5", "--no-wait")
        deadline = time.monotonic() + 10
        while json.loads(target.ok("--json", "get", "joints"))["joints"][0] < 0.5:  # under way
            assert time.monotonic() < deadline, "the move never started"
            time.sleep(0.05)
        code, data, err = check(target, recipe("version: 1\nsteps:\n  - move_joint: [0, 10, 40, 0, 30, 0]\n"))
        assert code == 0, err
        assert "is moving: the check starts from where it is now" in err, err
        assert 0 < data["start"]["joints"][0] < 60
        target.ok("state", "set", "stop")


def test_a_setting_the_rehearsal_cannot_take_is_said(recipe, tmp_path):
    """A controller reporting a value the simulator refuses (teach sensitivity 0): a fresh arm's."""
    with serving(SPEED) as sim:
        target = Target("served", private_env(tmp_path), ["-r", sim.target], sim)
        target.ok("set", "tcp-offset", "0", "0", "20", "0", "0", "0")
        sim.call(lambda c: setattr(c.s.settings, "teach_sensitivity", 0))
        code, data, err = check(target, recipe("version: 1\nsteps:\n  - move_joint: [0, 10, 40, 0, 30, 0]\n"))
        assert code == 0, err
        assert data["start"]["settings_copied"] == ["tcp-offset"]
        assert "the rehearsal keeps a fresh arm's teach-sensitivity" in err, err
        assert data["start"]["settings_not_copied"][0].startswith("teach-sensitivity: ")
