"""Where queued motion ends: the check, the resume target and the picture agree with the simulator.

A chain of blended (radius 0) tool-frame, relative and absolute moves, with a TCP offset and a
world offset in force. Each step's end as the simulator reaches it is measured by rehearsing the
recipe up to that step (CheckResult.end_pose); the full rehearsal's workspace check (the point it
checks), its checkpoint target (what --resume finishes at) and the drawn path must all put the
step there, to 0.01 mm. The check once added a tool step's angles instead of composing them, so a
tool step queued behind a turning one was checked centimetres from where it goes.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from lite6cli.app import motion_checks
from lite6cli.recipe import pathplot, simcheck
from lite6cli.recipe import runner as runner_mod
from lite6cli.recipe.validate import validate
from lite6cli.recipe.vocab import motion as vocab_motion

TOL_MM = 0.01
TOL_RAD = 1e-4

HEAD = """\
version: 1
name: chained ends
units: {angles: deg}
defaults: {speed: 150, acc: 2000, joint_speed: 40}
setup:
  tcp_offset: [0, 0, 60, 0, 0, 0]
  world_offset: [5, -10, 0, 0, 0, 8]
steps:
  - move_joint: {joints: [0, 20, 50, 0, 30, 0]}
"""
CHAIN = [  # each queued behind the one before (radius 0: no corner is cut)
    "move_line: {to: [10, 20, 30, 11, 6, 23], tool: true, radius: 0}",
    "move_line: {to: [0, 0, 50, 0, 0, 0], tool: true, radius: 0}",
    "move_line: {to: [20, -15, 10, 0, 0, 10], relative: true, radius: 0}",
    "move_line: {to: [0, 30, -20, 5, 0, 0], tool: true, radius: 0}",
    "move_line: {to: [230, 40, 180, 180, 0, 0], radius: 0}",
    "move_line: {to: [15, 0, 25, 0, -8, 0], tool: true, radius: 0}",
    "move_line: {to: [-10, 10, 0, 0, 0, -15], relative: true}",
]


def _recipe(tmp_path, n: int):
    path = tmp_path / f"chain{n}.yaml"
    path.write_text(HEAD + "".join(f"  - {line}\n" for line in CHAIN[:n]))
    return validate(path)


def _wrapped(a: float, b: float) -> float:
    return abs(math.remainder(a - b, 2 * math.pi))


@pytest.fixture
def sim_ends(tmp_path) -> dict[int, list[float]]:
    """Step index -> the TCP pose (user frame, mm/rad) the simulator ends that step at."""
    ends = {}
    for n in range(1, len(CHAIN) + 1):
        result = simcheck.check(_recipe(tmp_path, n))
        assert result.failure is None, result.failure
        ends[n] = list(result.end_pose)  # step n (0 is the move_joint) ends the prefix
    return ends


def test_check_resume_and_picture_agree_with_the_simulator(tmp_path, monkeypatch, sim_ends):
    current = [-1]
    checked: dict[int, list[float]] = {}
    targets: dict[int, dict] = {}
    runners = []

    real_check = motion_checks.check_point

    def spy_check(xyz, what):
        checked[current[0]] = [float(v) for v in xyz[:3]]
        return real_check(xyz, what)

    monkeypatch.setattr(motion_checks, "check_point", spy_check)
    monkeypatch.setattr(vocab_motion, "check_point", spy_check, raising=False)

    real_started = simcheck._Collect.started

    def started(self, index, op):
        current[0] = index
        real_started(self, index, op)

    monkeypatch.setattr(simcheck._Collect, "started", started)

    real_run = runner_mod.Runner.run

    def run(self):
        runners.append(self)
        return real_run(self)

    monkeypatch.setattr(runner_mod.Runner, "run", run)
    real_execute = runner_mod.execute

    def execute(ctx, op):
        real_execute(ctx, op)
        if op.index >= 0:  # what a checkpoint written now would finish the step at
            targets[op.index] = runners[-1].checkpoint_fields(op.index).get("target")

    monkeypatch.setattr(runner_mod, "execute", execute)

    plan = _recipe(tmp_path, len(CHAIN))
    result = simcheck.check(plan, trace=True)
    assert result.failure is None, result.failure
    assert all(op.blend for op in plan.steps[1:-1])  # the chain is queued, not waited for

    offset_steps = [n for n, line in enumerate(CHAIN, 1) if "tool: true" in line or "relative: true" in line]
    assert set(checked) == set(offset_steps)  # every offset step is checked, at its own end
    for n in offset_steps:
        miss = math.dist(checked[n], sim_ends[n][:3])
        assert miss <= TOL_MM, f"step {n + 1} ({CHAIN[n - 1]}) checked {miss:.3f} mm from where it ends"

    for n in range(1, len(CHAIN) + 1):
        pose = targets[n]["pose"]
        miss = math.dist(pose[:3], sim_ends[n][:3])
        assert miss <= TOL_MM, f"step {n + 1}: resume would finish {miss:.3f} mm from where it ends"
        assert all(_wrapped(a, b) <= TOL_RAD for a, b in zip(pose[3:6], sim_ends[n][3:6])), (pose, sim_ends[n])

    drawn = np.concatenate([np.asarray(seg.points, dtype=float) for seg in pathplot.scene(plan, result).segments])
    for n in range(1, len(CHAIN) + 1):
        miss = float(np.min(np.linalg.norm(drawn - np.asarray(sim_ends[n][:3]), axis=1)))
        assert miss <= TOL_MM, f"the picture's path passes {miss:.3f} mm from where step {n + 1} ends"



def test_the_picture_marks_where_a_failed_tool_step_was_going(tmp_path):
    """The step's record, not its arguments (a tool step's are an offset): the composed end."""
    path = tmp_path / "fail.yaml"
    path.write_text("version: 1\nname: fail\nunits: {angles: deg}\nsteps:\n"
                    "  - move_line: [250, 0, 200, 180, 0, 0]\n"
                    "  - move_line: {to: [0, 30, 40, 0, 170, 0], tool: true}\n")
    plan = validate(path)
    result = simcheck.check(plan, trace=True)
    assert result.failed_step == 1 and "error 21" in str(result.failure)
    start = [250, 0, 200, math.pi, 0, 0]
    want = motion_checks.relative_end(start, [0, 30, 40, 0, math.radians(170), 0], tool=True)
    assert math.dist(want[:3], [250, -30, 160]) < 0.01  # the tool's y and z point down -y and -z
    marks = [m for m in pathplot.scene(plan, result).markers if m.kind == "fail" and m.label.startswith("target")]
    assert len(marks) == 1 and math.dist(marks[0].at, want[:3]) <= TOL_MM, marks
