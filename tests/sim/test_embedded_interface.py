"""EmbeddedSim's in-process interface for callers above sim/ (docs/ARCHITECTURE.md §1): run_for,
set_input, inputs_pending: what `recipe check` drives its rehearsal with, seen through the wire."""

from __future__ import annotations

import pytest

from lite6cli.client.arm import Arm
from lite6cli.client.connection import Connection
from lite6cli.client.transport import EmbeddedTransport
from lite6cli.sim.clock import SimClock
from lite6cli.sim.embedded import EmbeddedSim


def arm_on(sim: EmbeddedSim) -> Arm:
    return Arm(Connection(EmbeddedTransport(sim), 3.0)).connect()


def test_set_input_holds_a_level_the_client_reads():
    sim = EmbeddedSim.throwaway()
    arm = arm_on(sim)
    sim.set_input("controller", 3, 1)
    sim.set_input("tool", 1, 1)
    assert (arm.digital_input("controller", 3), arm.digital_input("controller", 2)) == (1, 0)
    assert arm.digital_input("tool", 1) == 1
    sim.set_input("controller", 3, 0)
    assert arm.digital_input("controller", 3) == 0 and arm.digital_input("tool", 1) == 1


def test_set_input_refuses_a_pin_that_is_not_there():
    sim = EmbeddedSim.throwaway()
    with pytest.raises(ValueError):
        sim.set_input("controller", 16, 1)
    with pytest.raises(ValueError):
        sim.set_input("gripper", 0, 1)


def test_run_for_moves_simulated_time_and_fires_what_is_scheduled():
    sim = EmbeddedSim.throwaway()
    arm = arm_on(sim)
    assert not sim.inputs_pending
    reply = sim.admin({"input": {"io": "controller", "pin": 5, "value": 1}, "after": 1.0})
    assert reply["ok"], reply
    start = sim.now
    sim.run_for(0.5)
    assert sim.now == pytest.approx(start + 0.5)
    assert sim.inputs_pending and arm.digital_input("controller", 5) == 0
    sim.run_for(0.6)
    assert not sim.inputs_pending and arm.digital_input("controller", 5) == 1


def test_run_for_steps_only_a_manual_clock():
    sim = EmbeddedSim("x", clock=SimClock(1.0), persist=False)
    with pytest.raises(TypeError):
        sim.run_for(1.0)
