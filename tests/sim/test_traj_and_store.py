"""Trajectory recording and playback; the embedded target's persistence."""

from __future__ import annotations

import json
import math

import pytest

from lite6cli.protocol import decode_response, encode_request
from lite6cli.sim.embedded import EmbeddedSim, reset, speed_from_env
from lite6cli.sim.store import SimState, load_state, save_state

from .wire import DEG, Wire


def test_record_save_load_play(tmp_path):
    w = Wire()
    w.record_trajectory(tmp_path, "square.traj")
    assert w("get_traj_rw_status")["status"] == 5
    assert json.loads((tmp_path / "square.traj").read_text())["joints"]
    w("move_home", speed=math.pi, acc=10, mvtime=0)
    w.settle()
    w("load_traj", filename="square.traj")
    assert w("get_traj_rw_status")["status"] == 2
    w("play_traj", times=1, speed_factor=2)
    w.settle()
    assert w.joints_deg() == pytest.approx([30, 10, 20, 0, 10, 0], abs=1e-3)
    w("load_traj", filename="missing.traj")
    assert w("get_traj_rw_status")["status"] == 3


def test_state_round_trips_through_the_file(tmp_path):
    state = SimState(joints=(0.1, 0.2, 0.3, 0.0, 0.4, 0.5), mode=1, state=2, enabled=0x3F)
    state.settings.tcp_offset = (0, 0, 60, 0, 0, 0)
    state.io.tool_outputs = 3
    path = tmp_path / "a" / "arm.json"
    save_state(state, path)
    back = load_state(path)
    assert back == state
    assert not list(path.parent.glob("*.tmp"))  # the temporary file was renamed


def test_embedded_chains_between_instances_and_finishes_motion(tmp_path):
    env = {"XDG_STATE_HOME": str(tmp_path), "LITE6_SIM_SPEED": "1"}
    sim = EmbeddedSim("arm1", environ=env)
    tid = 0

    def call(reg, params=None):
        nonlocal tid
        tid += 1
        return decode_response(sim.request(encode_request(reg, params, tid=tid)))

    call(11, {"servo_id": 8, "enable": 1})
    call(19, {"mode": 0})
    call(12, {"state": 0})
    call(23, {"joints": (30 * DEG, 0, 60 * DEG, 0, 60 * DEG, 0, 0), "speed": 20 * DEG,
              "acc": 500 * DEG, "mvtime": 0})
    sim.close()  # the move takes seconds in real time; it completes before saving
    again = EmbeddedSim("arm1", environ=env)
    assert [round(q / DEG, 3) for q in again.controller.s.joints] == [30, 0, 60, 0, 60, 0]
    assert again.controller.s.state == 2 and again.controller.ready
    assert (tmp_path / "lite6" / "sim" / "arm1.json").exists()


def test_corrupt_state_gives_a_fresh_arm_and_a_warning(tmp_path):
    path = tmp_path / "lite6" / "sim" / "default.json"
    path.parent.mkdir(parents=True)
    path.write_text("{not json")
    sim = EmbeddedSim(environ={"XDG_STATE_HOME": str(tmp_path)})
    assert sim.controller.s == SimState()
    assert sim.warnings and "corrupt" in sim.warnings[0]


def test_reset_restores_power_on(tmp_path):
    env = {"XDG_STATE_HOME": str(tmp_path)}
    path = reset("x", env)
    assert load_state(path) == SimState()


def test_speed_from_env():
    assert speed_from_env({"LITE6_SIM_SPEED": "20"}) == 20.0
    assert speed_from_env({}) == 1.0
    with pytest.raises(ValueError):
        speed_from_env({"LITE6_SIM_SPEED": "-1"})


def test_recording_while_hand_guiding_in_teach_mode(tmp_path):
    from lite6cli.sim.admin import guide

    w = Wire()
    w.ctl.traj_dir = tmp_path
    w.ready()
    w("set_mode", mode=2)
    w("set_state", state=0)
    with pytest.raises(ValueError):
        guide(w.ctl, [0, 0, -1.0, 0, 0, 0])  # beyond J3's limit
    w("set_traj_record", on=1)
    for k in range(50):
        w.wait(0.02)
        guide(w.ctl, [k * 0.01, 0, k * 0.005, 0, 0, 0])
    w.wait(0.02)  # the last position is sampled at the next tick
    w("set_traj_record", on=0)
    w("save_traj", filename="taught.traj")
    samples = json.loads((tmp_path / "taught.traj").read_text())["joints"]
    assert samples[-1][0] == pytest.approx(0.49) and len(samples) >= 200  # one sample per tick
    w("set_mode", mode=0)
    w("set_state", state=0)
    w("move_home", speed=math.pi, acc=10, mvtime=0)
    w.settle()
    w("load_traj", filename="taught.traj")
    w("play_traj", times=1, speed_factor=1)
    w.settle()
    assert w.ctl.s.joints[0] == pytest.approx(0.49)


def test_save_load_and_play_send_the_other_command_feedback(tmp_path):
    """The SDKs add type 64 to the feedback mask around SAVE_TRAJ, LOAD_TRAJ and PLAY_TRAJ and wait
    for a type-64 frame with the command's transaction id (docs/PROTOCOL.md §5.4)."""
    from lite6cli.protocol import decode_feedback

    w = Wire()
    w.record_trajectory(tmp_path, "fb.traj")
    w("set_feedback_type", mask=64)
    w.pushed.clear()
    for register, params in (("save_traj", {"filename": "fb2.traj"}), ("load_traj", {"filename": "fb2.traj"}),
                             ("load_traj", {"filename": "missing.traj"})):
        rsp = w.raw(register, params)
        (frame,) = w.pushed
        fb = decode_feedback(frame)
        assert (fb.tid, fb.feedback_type, fb.register) == (rsp.tid, 64, rsp.register)
        assert fb.code == (1 if "missing" in params["filename"] else 0), register
        w.pushed.clear()
    w("load_traj", filename="fb2.traj")
    w.pushed.clear()
    w("set_feedback_type", mask=96)
    rsp = w.raw("play_traj", {"times": 1, "speed_factor": 1})
    w.settle()
    kinds = [(decode_feedback(f).tid, decode_feedback(f).feedback_type, decode_feedback(f).code) for f in w.pushed]
    assert kinds == [(rsp.tid, 32, 0), (rsp.tid, 64, 0)]


def test_the_background_saver_writes_the_same_state_and_serialises_samples_once_per_change(monkeypatch):
    # sim/daemon.py checks for a changed state every quarter second: the sample lists (thousands
    # of rows) are compared by identity and length and serialised only when they change
    from lite6cli.sim import store

    calls: list[int] = []
    real = store._samples_json
    monkeypatch.setattr(store, "_samples_json", lambda v: calls.append(1) or real(v))
    rows = [[0.001 * i, 0.2, 0.3, 0.0, 0.1, 0.0] for i in range(2000)]
    state = SimState(joints=(0.1, 0.2, 0.3, 0.0, 0.4, 0.5), state=2)
    state.trajectories = {"a.traj": [list(r) for r in rows]}
    state.loaded_trajectory = [list(r) for r in rows]
    state.recording = [list(r) for r in rows[:10]]
    writer = store.StateWriter()
    text = writer.text(state)
    assert json.loads(text) == json.loads(store.state_text(state))  # the same data as a full save
    assert store.state_from_json(json.loads(text)) == state
    first = len(calls)
    sig = writer.signature(state)
    state.joints = (0.2, 0.2, 0.3, 0.0, 0.4, 0.5)  # the arm moves: the small fields change
    assert writer.signature(state) != sig
    writer.text(state)
    assert len(calls) == first  # the sample lists were not serialised again
    sig = writer.signature(state)
    state.recording.append([0.0] * 6)  # a recording grows in place
    assert writer.signature(state) != sig
    assert json.loads(writer.text(state))["recording"] == state.recording and len(calls) == first + 1
    assert writer.signature(state) == writer.signature(state)
