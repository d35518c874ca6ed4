"""The control-flow examples in recipes/control/: checked, and run on a served simulator with set inputs."""

from __future__ import annotations

import json
import threading
import time

import pytest

from lite6cli.sim import faults

from .conftest import RECIPES, events

CONTROL = RECIPES / "control"


def set_inputs(sim, word: int) -> None:
    sim.call(lambda ctl: setattr(ctl.s.io, "controller_inputs", word))


@pytest.mark.parametrize("name", sorted(p.name for p in CONTROL.glob("*.yaml")))
def test_each_example_passes_check_with_rehearsal_inputs(cli, name):
    code, out, err = cli("--json", "recipe", "check", str(CONTROL / name), "--input", "controller.0=1",
                         "--input", "controller.2=1", "--input", "controller.3=1", "--input", "controller.5=1")
    assert code == 0, out + err
    assert json.loads(out)["valid"]


def test_the_cycle_runs_until_input_3_goes_high(cli, slow_sim):
    """The button is pressed during the third cycle (after the gripper closed twice): three cycles."""
    deadline, done, closes = time.monotonic() + 60, threading.Event(), [0]

    def watch():
        last = None
        while not done.is_set() and time.monotonic() < deadline:
            now = slow_sim.call(lambda ctl: ctl.s.io.tool_outputs & 3)
            if now != last and now == 1:  # the gripper closes: a cycle's pick
                closes[0] += 1
                if closes[0] == 3:
                    set_inputs(slow_sim, 0b1000)
                    return
            last = now
            time.sleep(0.005)

    watcher = threading.Thread(target=watch, daemon=True)
    watcher.start()
    code, out, err = cli("--json", "-r", slow_sim.target, "run", str(CONTROL / "until_input.yaml"))
    done.set()
    assert code == 0, out + err
    evs = events(out)
    assert [e["message"] for e in evs if e.get("event") == "step" and "message" in e] == ["3 cycles"]
    assert evs[-1]["steps_run"] == 1 + 3 * 8 + 2


def test_the_palletizer_skips_empty_slots_and_counts_parts(cli, served):
    set_inputs(served, 0b0101)  # parts in slots 0 and 2
    code, out, err = cli("--json", "-r", served.target, "run", str(CONTROL / "palletize_feeder.yaml"))
    assert code == 0, out + err
    evs = [e for e in events(out) if e.get("event") == "step"]
    assert [e["message"] for e in evs if "message" in e] == ["slot 1 is empty", "slot 3 is empty", "2 parts placed"]
    places = [e["label"] for e in evs if e["label"].startswith("move_line [") and ", 60, 180" in e["label"]]
    assert places == ["move_line [220, -35, 60, 180, 0, 0]", "move_line [220, 35, 60, 180, 0, 0]"]  # n = 0, 1


def test_the_guarded_cell_stops_at_the_cycle_end_on_input_5(cli, served):
    set_inputs(served, 0b100000)
    code, out, err = cli("--json", "-r", served.target, "run", str(CONTROL / "guarded_cell.yaml"))
    assert code == 0, out + err
    end = events(out)[-1]
    assert end["stopped"] == "end of cycle" and end["steps_run"] == 2 + 5
    assert served.call(lambda ctl: ctl.s.io.controller_outputs & 0b11) == 0  # finally: the lamp is off


def test_the_guarded_cell_handles_a_collision(cli, served):
    def collide():
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline:
            if served.call(lambda ctl: ctl.current is not None and getattr(ctl.current, "elapsed", 0) > 0.05
                           and ctl.s.io.controller_outputs & 2):
                served.call(lambda ctl: faults.inject(ctl, "collision"))
                return
            time.sleep(0.002)

    watcher = threading.Thread(target=collide, daemon=True)
    watcher.start()
    code, out, err = cli("--json", "-r", served.target, "run", str(CONTROL / "guarded_cell.yaml"),
                         "--allow-recover")
    watcher.join(5)
    assert code == 4, out + err
    evs = events(out)
    handled = [e["label"] for e in evs if e.get("event") == "handler"]
    assert handled[:4] == ["recover", "move_line by [0, 0, 40, 0, 0, 0]", "gripper open", "gpio controller 0 = 1"]
    assert "collision" in evs[-1]["error"]["message"]
    state, outputs = served.call(lambda ctl: (ctl.s.state, ctl.s.io.controller_outputs & 0b11))
    assert outputs == 0b01  # the fault lamp on; finally turned "running" off
