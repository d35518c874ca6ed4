"""EmbeddedSim's named API: a manual clock, no persistence, run_until_idle; and served_simulator."""

from __future__ import annotations

import math

import pytest

from lite6cli.protocol import decode_response, encode_request
from lite6cli.sim.clock import ManualClock, SimClock
from lite6cli.sim.embedded import EmbeddedSim, traj_dir_for
from lite6cli.sim.model import TICK
from lite6cli.sim.server import ServerThread, served_simulator
from lite6cli.sim.store import SimState, load_state, save_state, state_path

from ..ports import free_control_port
from .test_server import Client

DEG = math.pi / 180


class Calls:
    def __init__(self, sim: EmbeddedSim):
        self.sim, self.tid = sim, 0

    def __call__(self, register, params=None):
        self.tid += 1
        return decode_response(self.sim.request(encode_request(register, params, tid=self.tid))).params

    def ready(self):
        self(11, {"servo_id": 8, "enable": 1})
        self(19, {"mode": 0})
        self(12, {"state": 0})

    def move_joint(self, joints_deg, speed_deg=60.0):
        q = tuple(j * DEG for j in joints_deg) + (0.0,)
        return self(23, {"joints": q, "speed": speed_deg * DEG, "acc": 500 * DEG, "mvtime": 0})


def throwaway(**kw) -> EmbeddedSim:
    return EmbeddedSim("t", clock=ManualClock(), persist=False, **kw)


def test_persist_false_reads_and_writes_no_file(tmp_path):
    env = {"XDG_STATE_HOME": str(tmp_path)}
    saved = SimState(joints=(0.5, 0, 0, 0, 0, 0))
    save_state(saved, state_path("t", env))
    before = sorted(p.name for p in tmp_path.rglob("*"))
    sim = EmbeddedSim("t", environ=env, clock=ManualClock(), persist=False)
    assert sim.controller.s == SimState() and sim.path is None and sim.controller.traj_dir is None
    call = Calls(sim)
    call.ready()
    call.move_joint([10, 0, 0, 0, 0, 0])
    sim.save()
    sim.close()
    assert sorted(p.name for p in tmp_path.rglob("*")) == before
    assert load_state(state_path("t", env)) == saved


def test_state_option_starts_from_that_arm_instead_of_the_saved_one(tmp_path):
    env = {"XDG_STATE_HOME": str(tmp_path)}
    save_state(SimState(joints=(0.5, 0, 0, 0, 0, 0)), state_path("t", env))
    sim = EmbeddedSim("t", environ=env, state=SimState(joints=(0.1, 0, 0, 0, 0, 0)))
    assert sim.controller.s.joints[0] == 0.1 and sim.path == state_path("t", env)
    assert sim.controller.traj_dir == tmp_path / "lite6" / "sim" / "t.traj"
    sim.close()  # persisting: the given arm is saved over the old one
    assert load_state(state_path("t", env)).joints[0] == 0.1


def test_the_default_clock_is_real_time_at_the_given_speed(tmp_path):
    sim = EmbeddedSim("t", speed=7.0, environ={"XDG_STATE_HOME": str(tmp_path)})
    assert isinstance(sim.clock, SimClock) and sim.clock.speed == 7.0 and sim.controller.clock is sim.clock
    with pytest.raises(TypeError, match="ManualClock"):
        sim.run_until_idle()


def test_run_until_idle_steps_the_manual_clock_tick_by_tick():
    sim = throwaway()
    call = Calls(sim)
    call.ready()
    for target in ([20, 0, 0, 0, 0, 0], [20, 10, 10, 0, 0, 0], [0, 0, 0, 0, 0, 0]):
        call.move_joint(target)
    assert sim.cmdnum == 3 and sim.arm_state == 1
    seen = []
    assert sim.run_until_idle(lambda: seen.append(sim.cmdnum)) is True
    assert seen == [2, 1, 0]
    assert sim.cmdnum == 0 and sim.arm_state == 2 and sim.error_code == 0
    assert sim.controller.s.joints == pytest.approx((0, 0, 0, 0, 0, 0))
    # time moved on the manual clock in whole ticks, and the model is at that very time
    assert sim.now == sim.controller.now and sim.now > 0
    assert sim.now / TICK == pytest.approx(round(sim.now / TICK), abs=1e-6)


def test_run_until_idle_stops_early_on_a_fault_or_the_limit():
    sim = throwaway()
    call = Calls(sim)
    call.ready()
    call.move_joint([30, 0, 0, 0, 0, 0], speed_deg=10)  # three seconds
    assert sim.run_until_idle(limit=0.5) is False
    assert sim.arm_state == 1 and sim.cmdnum == 1 and 0.5 <= sim.now <= 0.5 + 2 * TICK
    call.move_joint([0, 0, 0, 0, 0, 0])
    assert sim.run_until_idle(lambda: sim.controller.fault(31)) is False  # the first move ends: a fault
    assert sim.error_code == 31 and sim.arm_state == 4 and sim.cmdnum == 0


def test_served_simulator_from_a_state_file_saves_it_on_stop(tmp_path):
    state_file = tmp_path / "bench.json"
    save_state(SimState(joints=(0.25, 0, 0, 0, 0, 0)), state_file)
    port = free_control_port()
    server = served_simulator(port=port, state_file=state_file, speed=50)
    assert server.speed == 50 and server.controller.traj_dir == tmp_path / "bench.traj"
    assert server.controller.s.joints[0] == 0.25
    thread = ServerThread(server).start()
    try:
        c = Client(port)
        c.call(11, {"servo_id": 8, "enable": 1})
        c.call(19, {"mode": 0})
        c.call(12, {"state": 0})
        c.call(23, {"joints": (0.5, 0, 0, 0, 0, 0, 0), "speed": 3.0, "acc": 20.0, "mvtime": 0})
        c.close()
    finally:
        thread.stop()
    saved = load_state(state_file)
    assert saved is not None and saved.enabled == 0x3F  # as the server left it (the file had 0)


def test_served_simulator_by_name_is_the_embedded_arm(tmp_path):
    env = {"XDG_STATE_HOME": str(tmp_path)}
    save_state(SimState(joints=(0.3, 0, 0, 0, 0, 0)), state_path("shop", env))
    server = served_simulator(port=free_control_port(), name="shop", speed=2, environ=env)
    assert server.controller.s.joints[0] == 0.3
    assert server.controller.traj_dir == traj_dir_for(state_path("shop", env))


def test_served_simulator_without_a_name_or_file_is_fresh_and_saved_nowhere(tmp_path):
    env = {"XDG_STATE_HOME": str(tmp_path), "LITE6_SIM_SPEED": "4"}
    save_state(SimState(joints=(0.3, 0, 0, 0, 0, 0)), state_path("default", env))
    server = served_simulator(port=free_control_port(), environ=env)
    assert server.controller.s == SimState() and server.speed == 4.0 and server.controller.traj_dir is None
    with pytest.raises(ValueError, match="LITE6_SIM_SPEED"):
        served_simulator(port=free_control_port(), environ={"LITE6_SIM_SPEED": "fast"})
