"""The Python API (docs/API.md): checks before sending, exceptions, stops, fresh reads, timeouts."""

from __future__ import annotations

import gc
import math
import socket
import subprocess
import sys
import textwrap
import threading
import time

import pytest

import lite6cli as lite6
from lite6cli.client.connection import Connection
from lite6cli.sim import faults

from ..helpers import ROOT, private_env, serving

SPEED = 50.0  # simulated time runs this much faster: short tests


@pytest.fixture
def env(tmp_path):
    return private_env(tmp_path, sim_speed=SPEED)


@pytest.fixture
def arm(env):
    with lite6.connect("sim://api", environ=env) as a:
        a.enable()
        yield a


@pytest.fixture
def served():
    """A simulator served on a loopback port, slow enough (x5) that a 170 deg move at 1 deg/s
    is still going half a minute later, whatever the machine's load."""
    with serving(speed=5) as sim:
        yield sim


def sent(arm, monkeypatch) -> list[str]:
    """The names of the registers this connection sends from now on (a recording transport)."""
    names: list[str] = []
    real = Connection.request

    def record(self, register, params=None, **kw):
        names.append(str(register))
        return real(self, register, params, **kw)

    monkeypatch.setattr(Connection, "request", record)
    return names


def still(sim) -> bool:
    """The served arm does not move: no motion running and the joints the same 0.2 s apart."""
    before = sim.call(lambda ctl: list(ctl.s.joints))
    time.sleep(0.2)
    after = sim.call(lambda ctl: list(ctl.s.joints))
    return before == after and sim.call(lambda ctl: ctl.current is None or ctl.s.state == 4)


# -- bad arguments: UsageError, nothing sent ----------------------------------------------------
@pytest.mark.parametrize("call", [
    lambda a: a.move_line(lite6.Pose(float("nan"), 0, 200, 180, 0, 0)),
    lambda a: a.move_line(lite6.Pose(250, 0, 900, 180, 0, 0)),  # above the workspace
    lambda a: a.move_line(lite6.Pose(0.25, 0, 0.2, 180, 0, 0)),  # typed in metres
    lambda a: a.move_line(lite6.Pose(250, 0, 200, 180, 0, 0), speed=0),
    lambda a: a.move_line(lite6.Pose(250, 0, 200, 180, 0, 0), speed=1e9),
    lambda a: a.move_joint([0, 0, 0, 0, 0]),  # five angles
    lambda a: a.move_joint([0, 0, 0, 0, 0, "x"]),
    lambda a: a.move_joint([400, 0, 0, 0, 0, 0]),  # past J1's limit
    lambda a: a.move_joint([0] * 6, speed=float("inf")),
    lambda a: a.move_joint([0] * 6, timeout=-1),
    lambda a: a.move_line([250, 0, 200, 180, 0, 0], relative=True, tool=True),
    lambda a: a.io.controller.__setitem__(16, 1),  # no 17th output
    lambda a: a.io.controller.__setitem__(3, 2),  # a level is 0 or 1
    lambda a: a.io.tool_input(5),
    lambda a: a.set("tcp-offset", 0, 0, 900, 0, 0, 0),
])
def test_bad_argument_is_usage_error_and_nothing_is_sent(arm, monkeypatch, call):
    names = sent(arm, monkeypatch)
    with pytest.raises(lite6.UsageError) as info:
        call(arm)
    assert names == [], names
    assert info.value.exit_code == 2


def test_a_pose_typed_in_metres_is_refused_unless_the_caller_means_it(arm, monkeypatch):
    names = sent(arm, monkeypatch)
    with pytest.raises(lite6.UsageError, match="lengths are millimetres") as info:
        arm.move_line([0.25, 0, 0.2, 180, 0, 0])
    assert "near_origin_ok=True" in (info.value.hint or "") and names == []
    arm.move_line([0.25, 0, 0.2, 180, 0, 0], near_origin_ok=True, speed=200)  # the CLI's --yes
    assert "move_line" in names and abs(arm.pose.x - 0.25) < 0.01


def test_relative_target_resolved_and_checked_against_the_workspace(arm, monkeypatch):
    arm.move_line(lite6.Pose(250, 0, 200, 180, 0, 0), speed=200)
    names = sent(arm, monkeypatch)
    with pytest.raises(lite6.UsageError, match="the move ends"):
        arm.move_line([0, 0, 600, 0, 0, 0], relative=True)  # 800 mm up: outside the workspace
    assert "move_line" not in names and "move_relative" not in names  # only the pose was read
    with pytest.raises(lite6.UsageError, match="J1"):
        arm.move_joint([400, 0, 0, 0, 0, 0], relative=True)
    m = arm.move_line([0, 0, -20, 0, 0, 0], tool=True, speed=200)  # back along the tool's z (it points down): up
    assert m.target is not None and abs(m.target.z - 220) < 1e-6
    assert abs(arm.pose.z - 220) < 0.01


# -- controller errors: code, name, hint ----------------------------------------------------------
def test_controller_error_carries_code_name_and_hint(arm):
    with pytest.raises(lite6.ControllerError) as info:
        arm.move_line(lite6.Pose(0, 0, -150, 0, 0, 0))  # inside the box, out of reach
    e = info.value
    assert (e.code, e.name, e.exit_code) == (21, "kinematics", 4)
    assert "re-plan the target" in e.hint
    arm.recover()
    assert arm.codes == (0, 0)


def test_motion_refused_when_not_enabled(arm):
    arm.disable()
    with pytest.raises(lite6.ControllerError, match="not ready") as info:
        arm.move_joint([0] * 6)
    assert "enable" in info.value.hint


# -- fresh reads ------------------------------------------------------------------------------------
def test_pose_after_a_waited_move_is_the_target_50_of_50(arm):
    misses = []
    for i in range(50):
        target = lite6.Pose(230 + (i % 5) * 10, -20 + (i % 3) * 20, 180 + (i % 4) * 10, 180, 0, 0)
        arm.move_line(target, speed=300)
        got = arm.pose
        if got.distance(target) > 0.01:
            misses.append((target, got))
    assert misses == []


def test_joints_read_fresh(arm):
    arm.move_joint([10, 10, 40, 0, 30, 0], speed=90)
    assert max(abs(a - b) for a, b in zip(arm.joints, (10, 10, 40, 0, 30, 0))) < 0.01
    arm.move_joint([-10, 10, 40, 0, 30, 0], speed=90)
    assert abs(arm.joints.j1 + 10) < 0.01
    assert int(arm.state) in (0, 2) and arm.state.name in ("ready", "standby")


# -- Motion handles and timeouts --------------------------------------------------------------------
def test_motion_wait_timeout_stops_the_arm(arm):
    m = arm.move_joint([170, 0, 0, 0, 0, 0], speed=1, wait=False)  # minutes at 1 deg/s, even at x50
    assert 10 < m.default_timeout() < 3600  # finite, from the move's own length
    t = time.monotonic()
    with pytest.raises(lite6.MotionTimeout) as info:
        m.wait(timeout=0.3)
    assert time.monotonic() - t < 5
    assert info.value.may_be_moving is False and info.value.exit_code == 3
    assert int(arm.state) == 4
    assert "stopped" in str(info.value)


def test_motion_wait_until_done(arm):
    m = arm.move_line(lite6.Pose(250, 0, 200, 180, 0, 0), speed=200, wait=False)
    m.wait(timeout=30)
    assert m.done and arm.pose.distance(m.target) < 0.01


def test_first_motion_of_two_is_done_before_the_second(served):
    with lite6.connect(served.target, timeout=10) as arm:
        arm.enable()
        arm.move_line(lite6.Pose(250, 0, 200, 180, 0, 0), speed=300)
        a = arm.move_line(lite6.Pose(250, 0, 150, 180, 0, 0), speed=300, wait=False)
        b = arm.move_line(lite6.Pose(250, 0, 250, 180, 0, 0), speed=0.2, wait=False)  # 500 s, at x5: 100 s
        a.wait()
        assert a.done and not b.done  # a has ended; b is on its way up
        assert arm.pose.z < 249
        b.stop()
        assert int(arm.state) == 4 and b.done


# -- stopping on every way out ----------------------------------------------------------------------
def moving(sim) -> bool:
    return sim.call(lambda ctl: ctl.s.state) == 1


def test_leaving_the_block_stops_motion_it_started(served):
    with lite6.connect(served.target, timeout=10) as arm:
        arm.enable()
        arm.move_joint([170, 0, 0, 0, 0, 0], speed=1, wait=False)
        assert moving(served)
    assert served.call(lambda ctl: ctl.s.state) == 4 and still(served)


def test_an_exception_in_the_block_stops_the_arm(served):
    with pytest.raises(ZeroDivisionError):
        with lite6.connect(served.target, timeout=10) as arm:
            arm.enable()
            arm.move_joint([170, 0, 0, 0, 0, 0], speed=1, wait=False)
            raise ZeroDivisionError("in the block")
    assert served.call(lambda ctl: ctl.s.state) == 4 and still(served)


def test_detached_motion_goes_on(served):
    with lite6.connect(served.target, timeout=10) as arm:
        arm.enable()
        arm.move_joint([170, 0, 0, 0, 0, 0], speed=1, wait=False, detach=True)
    assert moving(served) and served.call(lambda ctl: ctl.s.state) != 4


def test_a_garbage_collected_connection_stops_the_arm(served):
    arm = lite6.connect(served.target, timeout=10)
    arm.enable()
    arm.move_joint([170, 0, 0, 0, 0, 0], speed=1, wait=False)
    del arm
    gc.collect()
    assert served.call(lambda ctl: ctl.s.state) == 4 and still(served)


def test_sigterm_of_a_script_stops_the_arm(served, tmp_path):
    script = tmp_path / "script.py"
    script.write_text(textwrap.dedent(f"""
        import time
        import lite6cli as lite6
        with lite6.connect({served.target!r}) as arm:
            arm.enable()
            arm.move_joint([170, 0, 0, 0, 0, 0], speed=1, wait=False)
            print("moving", flush=True)
            time.sleep(60)
    """))
    proc = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=private_env(tmp_path), cwd=ROOT)
    try:
        assert proc.stdout.readline().strip() == "moving"
        assert moving(served)
        proc.terminate()
        out, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 128 + 15, err
    assert served.call(lambda ctl: ctl.s.state) == 4 and still(served)


# -- a lost link ---------------------------------------------------------------------------------------
def test_lost_link_during_a_wait_stops_the_arm_over_a_new_connection(served, tmp_path):
    script = tmp_path / "script.py"
    script.write_text(textwrap.dedent(f"""
        import lite6cli as lite6
        with lite6.connect({served.target!r}) as arm:
            arm.enable()
            m = arm.move_joint([170, 0, 0, 0, 0, 0], speed=1, wait=False)
            print("moving", flush=True)
            try:
                m.wait(timeout=60)
            except lite6.ConnectionLost as exc:
                print("lost", exc.may_be_moving, exc, flush=True)
    """))
    proc = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=private_env(tmp_path), cwd=ROOT)
    try:
        assert proc.stdout.readline().strip() == "moving"
        served.call(lambda ctl: faults.inject(ctl, "drop"))  # the controller drops the link
        out, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 0, err
    assert out.startswith("lost False ") and "the arm is stopped (state 4)" in out, out
    assert served.call(lambda ctl: ctl.s.state) == 4 and still(served)


def test_lost_link_with_no_way_back_says_the_arm_may_be_moving(tmp_path):
    sim = serving(speed=1.0)
    served = sim.__enter__()
    try:
        arm = lite6.connect(served.target, timeout=0.5)
        arm.enable()
        m = arm.move_joint([170, 0, 0, 0, 0, 0], speed=1, wait=False)
    finally:
        sim.__exit__(None, None, None)  # the controller is gone: nothing can stop it from here
    with pytest.raises(lite6.ConnectionLost) as info:
        m.wait(timeout=30)
    assert info.value.may_be_moving is True and "may still be moving" in str(info.value)
    arm._shared.live.clear()  # nothing left to stop
    arm.close()


def test_connect_fails_within_its_timeout_on_a_silent_host():
    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    listener.listen(1)
    port = listener.getsockname()[1]
    accepted = []
    thread = threading.Thread(target=lambda: accepted.append(listener.accept()), daemon=True)
    thread.start()
    try:
        t = time.monotonic()
        with pytest.raises(lite6.ConnectionLost):
            lite6.connect(f"tcp://127.0.0.1:{port}", timeout=0.5)
        assert time.monotonic() - t < 3
    finally:
        for conn, _ in accepted:
            conn.close()
        listener.close()


def test_a_bad_target_is_a_usage_error(env):
    with pytest.raises(lite6.UsageError):
        lite6.connect("ftp://x", environ=env)
    with pytest.raises(lite6.UsageError):
        lite6.connect("sim://api", timeout=0, environ=env)


# -- values -----------------------------------------------------------------------------------------
def test_pose_and_joints_values():
    import numpy as np

    p = lite6.Pose(250, 0, 200, 180, 0, 0)
    assert p == (250, 0, 200, 180, 0, 0) and p.z == 200
    with pytest.raises(AttributeError):
        p.x = 1  # type: ignore[misc]
    assert np.allclose(np.array(p), [250, 0, 200, 180, 0, 0])
    assert lite6.Pose.from_radians(*p.radians()) == pytest.approx(p)
    assert p.radians()[3] == pytest.approx(math.pi)
    assert p.offset(dz=-50).z == 150 and p.distance(p.offset(3, 4)) == pytest.approx(5)
    aa = p.to_axis_angle()
    assert aa[:3] == (250, 0, 200) and math.hypot(*aa[3:]) == pytest.approx(180)
    j = lite6.Joints(0, 10, 40, 0, 30, 0)
    assert j.offset(5).j1 == 5 and j.distance(j.offset(0, 0, 7)) == 7
    assert lite6.Joints.from_radians(*j.radians()) == pytest.approx(j)


def test_exit_codes_are_the_cli_s():
    assert lite6.EXIT_CODES == {lite6.UsageError: 2, lite6.ConnectionLost: 3, lite6.MotionTimeout: 3,
                                lite6.ControllerError: 4, lite6.Interrupted: 130}
    from lite6cli import errors

    assert issubclass(lite6.UsageError, errors.BadInput) and issubclass(lite6.ControllerError, errors.ControllerError)


def test_tcp_offset_io_gripper(arm):
    arm.tcp_offset = lite6.Pose(0, 0, 60, 0, 0, 0)
    assert arm.tcp_offset == pytest.approx((0, 0, 60, 0, 0, 0))
    arm.tcp_offset = (0, 0, 0, 0, 0, 0)
    arm.io.controller[3] = 1
    assert arm.io.controller[3] == 1
    arm.io.controller[3] = 0
    assert arm.io.controller[3] == 0
    assert arm.io.tool_input(0) in (0, 1) and arm.io.controller_input(0) in (0, 1)
    arm.gripper.close()
    assert arm.gripper.state == "closed"
    arm.gripper.open()
    assert arm.gripper.state == "open"


def test_reports_and_servo_stream_and_log(arm, tmp_path):
    with arm.reports("develop", count=3) as r:
        reps = list(r)
    assert len(reps) == 3 and all(isinstance(rep.pose, lite6.Pose) for rep in reps)
    arm.move_joint([0, 10, 40, 0, 30, 0], speed=90)
    path = tmp_path / "log.csv"
    with arm.log(str(path), fields=["joints"]) as log:
        with arm.servo_stream(rate=100) as s:
            for i in range(20):
                s.send([i * 0.1, 10, 40, 0, 30, 0])
    assert s.jitter["rate_achieved"] > 0 and "jitter_p99_ms" in s.jitter
    assert abs(arm.joints.j1 - 1.9) < 0.05
    assert log.rows >= 1 and path.read_text().startswith("t [s],wall [ISO 8601],j1 [deg]")
    with pytest.raises(lite6.UsageError):
        with arm.servo_stream(rate=100) as s:
            s.send([400, 0, 0, 0, 0, 0])
    assert int(arm.state) == 4  # the exception in the block stopped the arm


def test_run_recipe_events(arm):
    seen = []
    result = lite6.run_recipe(ROOT / "recipes" / "pick_and_place.yaml", arm=arm, on_event=seen.append)
    assert result.steps_run > 0 and seen == result.events
    assert seen[0].kind == "begin" and [e.kind for e in seen].count("finished") == result.steps_run


def test_import_is_quiet_and_light():
    code = ("import sys, lite6cli as lite6; heavy = {'numpy', 'rich', 'prompt_toolkit', 'yaml', 'click', "
            "'lite6cli.api'} & set(sys.modules); print(sorted(heavy))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert out.stdout == "[]\n" and out.stderr == ""
    code = "import sys, lite6cli as lite6; lite6.Pose; print(sorted({'numpy', 'rich', 'prompt_toolkit'} & set(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert out.stdout == "[]\n"


def test_public_api_is_clean_under_mypy_strict():
    out = subprocess.run([sys.executable, "-m", "mypy", "--strict", "--follow-imports=silent",
                          "--no-incremental", "lite6cli/api", "lite6cli/__init__.py"],
                         capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert out.returncode == 0, out.stdout + out.stderr


def test_iter_recipe_yields_events_as_the_run_goes(arm):
    kinds = [e.kind for e in lite6.iter_recipe(ROOT / "recipes" / "pick_and_place.yaml", arm=arm)]
    assert kinds[0] == "begin" and "finished" in kinds and kinds[-1] == "end"


def test_leaving_the_recipe_iterator_early_stops_the_arm(served):
    with lite6.connect(served.target, timeout=10) as arm:
        for event in lite6.iter_recipe(ROOT / "recipes" / "pick_and_place.yaml", arm=arm, speed_scale=0.05):
            if event.kind == "started" and event.action.startswith("move"):
                break
        assert served.call(lambda ctl: ctl.s.state) == 4 and still(served)


def test_trajectory_record_save_load_play(arm):
    arm.move_joint([0, 10, 40, 0, 30, 0], speed=90)
    arm.trajectory.start_recording()
    arm.move_joint([20, 10, 40, 0, 30, 0], speed=90)
    arm.trajectory.stop_recording()
    arm.trajectory.save("t1.traj")
    arm.move_joint([0, 10, 40, 0, 30, 0], speed=90)
    arm.trajectory.load("t1.traj")
    arm.trajectory.play()
    assert abs(arm.joints.j1 - 20) < 0.5
    with pytest.raises(lite6.UsageError):
        arm.trajectory.play(speed=3)
    with pytest.raises(lite6.ControllerError):
        arm.trajectory.load("no-such.traj")


def test_ctrl_c_during_a_blocking_move_stops_the_arm(served, tmp_path):
    script = tmp_path / "script.py"
    script.write_text(textwrap.dedent(f"""
        import lite6cli as lite6
        with lite6.connect({served.target!r}) as arm:
            arm.enable()
            print("moving", flush=True)
            arm.move_joint([170, 0, 0, 0, 0, 0], speed=1)   # blocks for minutes
    """))
    proc = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=private_env(tmp_path), cwd=ROOT)
    try:
        assert proc.stdout.readline().strip() == "moving"
        deadline = time.monotonic() + 20
        while not moving(served) and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.02)
        assert moving(served), proc.poll()
        proc.send_signal(2)
        out, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    # during the wait: lite6.Interrupted after the stop; in the instant before it: KeyboardInterrupt,
    # and leaving the with-block stops the arm
    assert (proc.returncode == 1 and "Interrupted: interrupted; the arm is stopped (state 4)" in err
            or proc.returncode == -2), err
    assert served.call(lambda ctl: ctl.s.state) == 4 and still(served)


def test_the_package_ships_py_typed():
    assert (ROOT / "lite6cli" / "py.typed").is_file()
    import re

    assert re.search(r'^lite6cli = \["py.typed"', (ROOT / "pyproject.toml").read_text(), re.MULTILINE)


def test_a_script_that_ends_without_closing_stops_the_arm(served, tmp_path):
    script = tmp_path / "script.py"
    script.write_text(textwrap.dedent(f"""
        import lite6cli as lite6
        arm = lite6.connect({served.target!r})   # no with-block, no close()
        arm.enable()
        arm.move_joint([170, 0, 0, 0, 0, 0], speed=1, wait=False)
        print("moving", flush=True)
    """))
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, env=private_env(tmp_path),
                         cwd=ROOT, timeout=60)
    assert out.returncode == 0 and out.stdout == "moving\n", out.stderr
    assert served.call(lambda ctl: ctl.s.state) == 4 and still(served)
