"""Servo streams, velocities and trajectory playback checked against the scene before they are
sent (app/scene.py's guard, the paths of kinematics/sweeps.py), from every front end."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from lite6cli.errors import BadInput
from lite6cli.kinematics import keepout, sweeps
from lite6cli.kinematics.arm import JOINT_LIMITS, fk
from tests.helpers import private_env
from tests.inprocess import invoke, runner, sent_registers

SCENE = """\
margin: 10
objects:
  table:   {box: {center: [0, 0, -20], size: [1200, 1200, 40]}}
  post:    {cylinder: {center: [250, 250, 0], radius: 40, height: 600}}
"""
START = ("move", "joint", "-30", "20", "60", "0", "40", "0")  # the forearm west of the post
SERVOJ, SERVO_CART, JOINTV, CARTV, PLAY = 29, 30, 81, 82, 64


@pytest.fixture
def cell(tmp_path):
    """Commands on one private in-process simulator: `cell.free(...)` with no scene, `cell(...)`
    with the table and post, `cell.no_post(...)` with only the table; each (code, out, err)."""
    env = private_env(tmp_path)
    scene = tmp_path / "cell.yaml"
    scene.write_text(SCENE)
    no_post = tmp_path / "table.yaml"
    no_post.write_text("\n".join(line for line in SCENE.splitlines() if "post" not in line) + "\n")
    with_scene = {**env, "LITE6_SCENE": str(scene)}

    def run(*args: str):
        result, e = invoke(["--trace", *args], with_scene)
        assert result.exception is None, result.exception
        return result.exit_code, e.stdout.getvalue(), e.stderr.getvalue()

    run.free = runner(env)
    run.no_post = runner({**env, "LITE6_SCENE": str(no_post)})
    run.env = with_scene
    assert run.free("recover")[0] == 0
    assert run.free(*START)[0] == 0
    return run


def joints(cell) -> list[float]:
    return json.loads(cell.free("--json", "get", "joints")[1])["joints"]


def refused(result, obstacle: str, register: int) -> str:
    code, _, err = result
    assert code == 2, err
    assert f"would hit '{obstacle}'" in err, err
    assert register not in sent_registers(err), "nothing of it was sent"
    return err


def sweep_csv(tmp_path, last: int) -> str:
    path = tmp_path / f"sweep{last}.csv"
    path.write_text("j1,j2,j3,j4,j5,j6\n" + "".join(f"{j},20,60,0,40,0\n" for j in range(-30, last + 1)))
    return str(path)


# -- servo --------------------------------------------------------------------------------------

def test_a_servo_stream_through_the_post_is_refused_whole_before_its_first_target(cell, tmp_path):
    assert cell.free("mode", "set", "servo")[0] == 0
    err = refused(cell("servo", "stream", sweep_csv(tmp_path, 90), "--rate", "500"), "post", SERVOJ)
    assert "the servo stream (target 66 of 121)" in err and "the forearm" in err  # j1 = 35 deg
    assert joints(cell)[0] == pytest.approx(-30, abs=1e-3)  # not one target was followed
    code, _, err = cell.no_post("servo", "stream", sweep_csv(tmp_path, 90), "--rate", "500")
    assert code == 0, err
    assert joints(cell)[0] == pytest.approx(90, abs=1e-3)


def test_a_stream_clear_of_the_post_is_sent_and_each_target_not_checked_again(cell, tmp_path):
    assert cell.free("mode", "set", "servo")[0] == 0
    code, _, err = cell("servo", "stream", sweep_csv(tmp_path, 0), "--rate", "500")
    assert code == 0, err
    assert sent_registers(err).count(SERVOJ) == 31


def test_a_single_servo_target_is_checked_on_the_way_from_where_the_arm_is(cell):
    assert cell.free("mode", "set", "servo")[0] == 0
    err = refused(cell("servo", "joint", "90", "20", "60", "0", "40", "0"), "post", SERVOJ)
    assert "this target was not sent" in err
    assert cell("servo", "joint", "-29", "20", "60", "0", "40", "0")[0] == 0
    # a pose target: the joints the IK gives, on the way from the last target
    pose = fk(np.radians([90, 20, 60, 0, 40, 0]).tolist())
    x, y, z = (f"{v:.3f}" for v in pose[:3])
    roll, pitch, yaw = (f"{math.degrees(v):.3f}" for v in pose[3:6])
    refused(cell("servo", "line", x, y, z, roll, pitch, yaw), "post", SERVO_CART)


def test_the_python_api_servo_stream_refuses_the_target_that_would_hit(cell):
    import lite6cli as lite6

    with lite6.connect(environ=cell.env) as arm:
        with pytest.raises(lite6.UsageError, match="would hit 'post'"):
            with arm.servo_stream(rate=500) as servo:
                for j1 in range(-30, 91):
                    servo.send([j1, 20, 60, 0, 40, 0])
        assert 0 < servo.sent < 66  # the targets clear of the post went, the one into it did not
        assert arm.joints[0] < 35


def test_a_recipe_servo_stream_through_the_post_is_refused_before_it_runs(cell, tmp_path):
    csv = sweep_csv(tmp_path, 90)
    recipe = tmp_path / "stream.yaml"
    recipe.write_text(f"version: 1\nname: stream\nunits: {{angles: deg}}\nsteps:\n"
                      f"  - move_joint: {{to: {{joints: [-30, 20, 60, 0, 40, 0]}}}}\n"
                      f"  - servo_stream: {{file: {csv}, rate: 250}}\n")
    err = refused(cell("run", str(recipe)), "post", SERVOJ)
    assert "step 2 of 2" in err


# -- velocity -------------------------------------------------------------------------------------

def test_a_joint_velocity_is_checked_for_its_duration_and_with_none_to_the_joint_limit(cell):
    assert cell.free("mode", "set", "joint-velocity")[0] == 0
    err = refused(cell("velocity", "joint", "30", "0", "0", "0", "0", "0", "--duration", "4"), "post", JOINTV)
    assert "the joint velocity (for 4 s)" in err
    err = refused(cell("velocity", "joint", "30", "0", "0", "0", "0", "0"), "post", JOINTV)
    assert "until a joint reaches its limit" in err
    code, _, err = cell("velocity", "joint", "30", "0", "0", "0", "0", "0", "--duration", "1")
    assert code == 0, err  # 30 deg: it stops short of the post
    assert cell("velocity", "stop")[0] == 0  # a stop is never refused


def test_a_tcp_velocity_into_the_table_is_refused_and_a_short_one_allowed(cell):
    assert cell.free("mode", "set", "cartesian-velocity")[0] == 0
    err = refused(cell("velocity", "line", "0", "0", "-100", "0", "0", "0", "--duration", "3"), "table", CARTV)
    assert "the TCP velocity (for 3 s)" in err
    refused(cell("velocity", "line", "0", "0", "-20", "0", "0", "0"), "table", CARTV)  # until out of reach
    code, _, err = cell("velocity", "line", "0", "0", "-20", "0", "0", "0", "--duration", "1")
    assert code == 0, err


def test_the_velocity_paths_are_where_the_simulator_moves_the_arm():
    """What the check tests is what the controller model does: the end of each sweep is where
    the simulator's arm stands after the same command."""
    from lite6cli.recipe.simcheck import connect, throwaway_sim

    start = np.radians([-30, 20, 60, 0, 40, 0]).tolist()
    cases = [("vc_set_jointv", {"joint_speeds": (0.3, -0.1, 0.0, 0.2, 0.0, 0.1, 0.0), "sync": 1, "duration": 1.0}, 4,
              lambda: sweeps.joint_velocity(start, [0.3, -0.1, 0, 0.2, 0, 0.1], 1.0)),
             ("vc_set_cartv", {"speeds": (20.0, -10.0, 15.0, 0.1, 0.0, 0.2), "coord": 0, "duration": 1.0}, 5,
              lambda: sweeps.tcp_velocity(start, [20, -10, 15, 0.1, 0, 0.2], False, 1.0)),
             ("vc_set_cartv", {"speeds": (0.0, 10.0, 20.0, 0.0, 0.3, 0.1), "coord": 1, "duration": 1.0}, 5,
              lambda: sweeps.tcp_velocity(start, [0, 10, 20, 0, 0.3, 0.1], True, 1.0))]
    for register, params, mode, path in cases:
        sim = throwaway_sim(start)
        arm = connect(sim)
        arm.recover()
        arm.set_mode(mode)
        arm.move(register, params)
        sim.run_for(1.5)
        end = path()[-1]
        assert np.allclose(fk(list(sim.joints)[:6])[:3], fk(list(end))[:3], atol=0.5), register


def test_a_joint_velocity_with_no_duration_runs_to_the_first_limit():
    start = [0.0] * 6
    path = sweeps.joint_velocity(start, [0, 0, 0, 0, 0, 1.0], None)
    assert path[-1][5] == pytest.approx(JOINT_LIMITS[5][1])
    assert np.abs(np.diff(path, axis=0)).max() <= keepout.STEP_RAD + 1e-12


# -- trajectory playback ---------------------------------------------------------------------------

def _record_sweep(cell) -> None:
    assert cell.free("traj", "record", "start")[0] == 0
    assert cell.free("move", "joint", "90", "20", "60", "0", "40", "0", "--speed", "90")[0] == 0
    assert cell.free("traj", "record", "stop")[0] == 0
    assert cell.free("traj", "save", "sweep.traj")[0] == 0
    assert cell.free(*START)[0] == 0
    assert cell.free("traj", "load", "sweep.traj")[0] == 0


def test_a_playback_through_the_post_is_refused_before_it_starts(cell):
    _record_sweep(cell)
    err = refused(cell("traj", "play"), "post", PLAY)
    assert "the trajectory playback" in err and "the forearm" in err
    assert joints(cell)[0] == pytest.approx(-30, abs=1e-3)
    code, _, err = cell.no_post("traj", "play")
    assert code == 0, err
    assert joints(cell)[0] == pytest.approx(90, abs=0.01)


def test_a_playback_whose_samples_cannot_be_read_is_refused_with_the_reason():
    """A controller keeps its trajectories' samples (no register, no Studio call gives them out):
    with a scene in force the playback cannot be checked, so it is not sent."""
    from lite6cli.app.scene import SceneGuard
    from lite6cli.recipe.simcheck import connect, throwaway_sim

    scene = keepout.parse({"objects": {"post": {"cylinder": {"center": [250, 250, 0], "radius": 40,
                                                              "height": 600}}}})
    arm = connect(throwaway_sim())
    arm.motion_guard = SceneGuard(lambda: scene, trajectory=lambda arm: None)
    with pytest.raises(BadInput, match="cannot check the playback against the scene; nothing was sent"):
        arm.move("play_traj", {"times": 1, "speed_factor": 1})


def test_the_shell_gives_the_same_verdicts(cell):
    from tests.helpers import run_lite6

    assert cell.free("mode", "set", "joint-velocity")[0] == 0
    out = run_lite6(["shell"], cell.env, input="velocity joint 30 0 0 0 0 0 --duration 4\n")
    assert out.returncode != 0 and "the joint velocity (for 4 s): the forearm would hit 'post'" in out.stderr, \
        out.stderr
    assert joints(cell)[0] == pytest.approx(-30, abs=1e-3)


def test_a_playback_is_refused_from_a_recipe_and_the_python_api_too(cell, tmp_path):
    import lite6cli as lite6

    _record_sweep(cell)
    recipe = tmp_path / "play.yaml"
    recipe.write_text("version: 1\nname: play\nsteps:\n  - traj: {play: sweep.traj}\n")
    err = refused(cell("run", str(recipe)), "post", PLAY)
    assert "the trajectory playback" in err
    with lite6.connect(environ=cell.env) as arm:
        arm.trajectory.load("sweep.traj")
        with pytest.raises(lite6.UsageError, match="the trajectory playback .* would hit 'post'"):
            arm.trajectory.play()
        assert arm.joints[0] == pytest.approx(-30, abs=1e-3)


def test_a_servo_target_after_a_pause_is_checked_from_where_the_arm_is(monkeypatch):
    """The shell keeps one guard across lines: a target that comes long after the last is checked
    from where the arm stands (it may have been moved meanwhile), not from the last target."""
    from lite6cli.app import scene as scenes
    from lite6cli.app import servocheck
    from lite6cli.recipe.simcheck import connect, throwaway_sim

    post = keepout.parse({"objects": {"post": {"cylinder": {"center": [250, 250, 0], "radius": 40,
                                                              "height": 600}}}})
    west, east = np.radians([-30, 20, 60, 0, 40, 0]), np.radians([90, 20, 60, 0, 40, 0])
    sim = throwaway_sim(west.tolist())
    arm = connect(sim)
    arm.recover()
    arm.set_mode(1)
    guard = scenes.SceneGuard(lambda: post)
    target = {"joints": (*west, 0.0), "speed": 0.0, "acc": 0.0, "mvtime": 0.0}
    guard(arm, "move_servoj", target)  # the stream starts west of the post
    # the arm is taken east of the post by another client (no guard on it)
    arm.move("move_servoj", {**target, "joints": (*east, 0.0)})
    sim.run_for(3.0)
    assert np.allclose(sim.joints, east, atol=1e-6)
    clock = [1000.0]
    monkeypatch.setattr(servocheck.time, "monotonic", lambda: clock[0])
    guard._servo._stream.at = clock[0]
    clock[0] += 1.0  # a second later (the gap is half of that)
    guard(arm, "move_servoj", {**target, "joints": (*(east + np.radians([1, 0, 0, 0, 0, 0])), 0.0)})
    # at once after the last target, the same target is checked from the one before: through the post
    with pytest.raises(BadInput, match="would hit 'post'"):
        guard._servo._stream.joints = west.tolist()
        guard(arm, "move_servoj", {**target, "joints": (*(east + np.radians([2, 0, 0, 0, 0, 0])), 0.0)})


def test_a_served_simulator_gives_its_samples_over_the_admin_port(tmp_path):
    """On loopback the samples come from the simulator's admin port (as `lite6 sim serve` runs it)."""
    from tests.helpers import serving

    scene = tmp_path / "cell.yaml"
    scene.write_text(SCENE)
    env = private_env(tmp_path)
    with serving(50) as sim:
        free = runner(env)
        checked = runner({**env, "LITE6_SCENE": str(scene)})
        for line in (("recover",), START, ("traj", "record", "start"),
                     ("move", "joint", "90", "20", "60", "0", "40", "0", "--speed", "90"),
                     ("traj", "record", "stop"), ("traj", "save", "sweep.traj"), START,
                     ("traj", "load", "sweep.traj")):
            code, _, err = free("-r", sim.target, *line)
            assert code == 0, (line, err)
        code, _, err = checked("-r", sim.target, "traj", "play")
        assert code == 2 and "the trajectory playback" in err and "would hit 'post'" in err, err
