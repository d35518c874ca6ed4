"""A stretch of a move computed at once (Controller.steady_ticks, EmbeddedSim.run_until_idle) is the
same motion as tick by tick: the same ticks at the same times, the same joints to float rounding,
the same feedback frames, the same faults at the same tick."""

from __future__ import annotations

import numpy as np
import pytest

from lite6cli.sim.clock import ManualClock
from lite6cli.sim.embedded import EmbeddedSim

from .wire import Wire


def _square(w: Wire) -> None:
    w.move_joint([0, 10, 40, 0, 30, 0])
    w.settle()
    x, y, z, r, p, yaw = w.pose()
    for dx, dy in ((80, 0), (80, 80), (0, 80), (0, 0)):
        w.move_line((x + dx, y + dy, z, *np.degrees((r, p, yaw))), speed=150, radius=15)
    w.move_line((x, y, z - 40, *np.degrees((r, p, yaw + 0.5))), speed=80)


def _joints(w: Wire) -> None:
    for goal in ([40, 10, 30, 20, 40, -60], [-20, 30, 70, -10, 20, 90], [0, 0, 0, 0, 0, 0]):
        w.move_joint(goal, speed_deg=45, acc_deg=300)


def _offsets(w: Wire) -> None:
    w("set_tcp_offset", offset=(10, -5, 60, 0.1, -0.2, 0.3))
    w("set_world_offset", offset=(100, -50, 20, 0, 0, 0.4))
    w.ready()  # a new offset waits for the arm to be made ready again
    _square(w)


def _fence(w: Wire) -> None:
    w.line_into_the_fence()


def _joint_limit(w: Wire) -> None:  # J6 reaches 360 deg along the line: error 23
    w.move_joint([0, 10, 40, 0, 30, 350])
    w.settle()
    x, y, z, r, p, yaw = w.pose()
    w.move_line((x, y, z, *np.degrees((r, p, yaw - np.radians(30)))))


def _singular(w: Wire) -> None:  # a wrist flip within the limits: error 24
    w.move_joint([0, 0, 60, 0, 5, 0])
    w.settle()
    x, y, z, *rpy = w.pose()
    w.move_line((x, y + 60, z, *np.degrees(rpy)), speed=200)


SCENARIOS = {"blended square": _square, "joint moves": _joints, "TCP and world offsets": _offsets,
             "the safety boundary": _fence, "a joint limit along a line": _joint_limit,
             "a singularity along a line": _singular}


def _run(queue, steady: bool, limit: float | None = None):
    sim = EmbeddedSim("t", clock=ManualClock(), persist=False)
    w = Wire(sim.controller)
    w.ready()
    queue(w)
    start = len(w.pushed)
    samples: list[tuple[float, tuple[float, ...]]] = []
    stretches = []

    def on_tick() -> None:
        if not samples or samples[-1][1] != sim.joints:
            samples.append((sim.now, sim.joints))

    def on_moves(times, rows) -> None:
        stretches.append(len(rows))
        samples.extend(zip(times, map(tuple, rows.tolist())))

    kw = {} if limit is None else {"limit": limit}
    finished = sim.run_until_idle(on_tick=on_tick, on_moves=on_moves if steady else None, **kw)
    ctl = sim.controller
    return {"finished": finished, "now": sim.now, "tick_time": ctl.tick_time, "error": ctl.s.error_code,
            "state": ctl.s.state, "cmdnum": ctl.cmdnum, "feedback": w.pushed[start:],
            "joints": np.array(ctl.s.joints), "velocity": np.array(ctl.velocity), "tcp_speed": ctl.tcp_speed,
            "samples": samples, "stretches": stretches}


@pytest.mark.parametrize("name", SCENARIOS)
def test_a_stretch_at_once_is_the_same_motion_as_tick_by_tick(name):
    one, many = _run(SCENARIOS[name], False), _run(SCENARIOS[name], True)
    assert many["stretches"] and sum(many["stretches"]) > 10  # ticks ran at once (up to a fault)
    for key in ("finished", "now", "tick_time", "error", "state", "cmdnum", "feedback"):
        assert one[key] == many[key], key
    assert [t for t, _ in one["samples"]] == [t for t, _ in many["samples"]]
    assert np.abs(np.array([q for _, q in one["samples"]]) - [q for _, q in many["samples"]]).max() < 1e-12
    assert np.abs(one["joints"] - many["joints"]).max() < 1e-12
    assert np.abs(one["velocity"] - many["velocity"]).max() < 1e-9
    assert one["tcp_speed"] == pytest.approx(many["tcp_speed"], abs=1e-9)


def test_the_faults_are_the_ones_tick_by_tick_finds():
    assert [_run(SCENARIOS[n], True)["error"] for n in ("the safety boundary", "a joint limit along a line",
                                                        "a singularity along a line")] == [35, 23, 24]


def test_the_time_limit_ends_a_stretch_where_it_ends_tick_by_tick():
    one, many = _run(_joints, False, limit=0.5), _run(_joints, True, limit=0.5)
    assert one["finished"] is many["finished"] is False
    assert one["now"] == many["now"] and [t for t, _ in one["samples"]] == [t for t, _ in many["samples"]]
    assert np.abs(one["joints"] - many["joints"]).max() < 1e-12
