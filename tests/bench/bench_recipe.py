"""Recipe figures: validating a large recipe with nested loops and conditions, and the runner's cost per step.

(a) Validation of a recipe that expands to 10,000 steps through nested static
    repeats, with an `if`, a `while` with `max:` and run-time variables in every
    iteration. Target: under 1 s. Baselines in the same run: yaml.safe_load of
    the same file, and validating a straight-line file of as many steps.
(b) The runner's overhead per step, conditions included: 2,000 iterations of
    `count`, an `if` over the count and a `log` step, run on a throwaway
    simulator. Target: under 2 ms per step. Baseline in the same run: calling
    the same executors and evaluating the same conditions in a bare loop. A
    second variant's condition reads a controller input (one request each),
    against a bare loop of the same reads.

Nothing here is a test: it prints figures. Run: python tests/bench/bench_recipe.py
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

import yaml  # noqa: E402

from lite6cli.recipe import program as P  # noqa: E402
from lite6cli.recipe.actions import Context, execute  # noqa: E402
from lite6cli.recipe.model import Op  # noqa: E402
from lite6cli.recipe.reads import ArmReads  # noqa: E402
from lite6cli.recipe.runner import Events, Options, Runner  # noqa: E402
from lite6cli.recipe.simcheck import connect, throwaway_sim, wait_motion  # noqa: E402
from lite6cli.recipe.validate import validate  # noqa: E402
from tests.bench.timing import best  # noqa: E402

NESTED = """version: 1
vars: {n: 0, dz: 5}
poses:
  home: {joints: [0, 10, 40, 0, 30, 0]}
steps:
  - repeat:
      times: 80
      as: a
      steps:
        - repeat:
            times: 25
            as: b
            steps:
              - move_line: {to: ["{200 + b}", "{a % 30 - 15}", 200, 180, 0, 0], speed: 120}
              - if:
                  cond: "n % 2 == 0 and controller_input(2) == 0"
                  then: [{move_joint: home}, {count: n}]
                  elif: [{cond: "n > 3", then: [{gripper: close}]}]
                  else: [{move_line: {to: [250, 0, "{150 + dz * b % 7}", 180, 0, 0], radius: 5}}]
              - while: {cond: "n < 0", max: 3, steps: [{log: "never {n}"}]}
"""


def straight(count: int) -> str:
    lines = ["version: 1", "poses:", "  home: {joints: [0, 10, 40, 0, 30, 0]}", "vars: {dz: 5}", "steps:"]
    for i in range(count):
        lines.append([f"  - move_line: {{to: [{200 + i % 50}, {i % 30 - 15}, 200, 180, 0, 0], speed: 120}}",
                      "  - move_joint: home", "  - gripper: close",
                      f'  - move_line: {{to: [250, 0, "{{150 + dz * {i % 7}}}", 180, 0, 0], radius: 5}}'][i % 4])
    return "\n".join(lines) + "\n"


def bench_validation(tmp: Path) -> None:
    nested, flat = tmp / "nested.yaml", tmp / "flat.yaml"
    nested.write_text(NESTED)
    plan = validate(nested)
    flat.write_text(straight(len(plan.steps)))
    t_nested = best(lambda: validate(nested))
    t_flat = best(lambda: validate(flat))
    t_yaml = best(lambda: yaml.safe_load(nested.read_text()))
    print(f"(a) validate: {len(plan.steps):,} steps ({len(plan.code):,} instructions) with nested loops and "
          f"conditions: {t_nested * 1000:.0f} ms (target < 1000 ms)")
    print(f"    baselines: straight-line {len(plan.steps):,} steps {t_flat * 1000:.0f} ms; "
          f"yaml.safe_load of the nested file {t_yaml * 1000:.1f} ms")


LOOP = """version: 1
vars: {n: 0}
steps:
  - repeat:
      until: "n >= ITER"
      max: 100000
      steps:
        - count: n
        - if: {cond: "COND", then: [{log: "even {n}"}], else: [{log: "odd"}]}
"""


def bench_runner(iterations: int, cond: str, tmp: Path) -> tuple[float, float, int]:
    path = tmp / "loop.yaml"
    path.write_text(LOOP.replace("ITER", str(iterations)).replace("COND", cond))
    plan = validate(path)
    sim = throwaway_sim()
    arm = connect(sim)
    runner = Runner(arm, plan, Events(), Options(), wait=lambda on_poll: wait_motion(sim, arm, on_poll),
                    clock=sim.clock.now)
    t0 = time.perf_counter()
    runner.run()
    t_run = time.perf_counter() - t0
    executed = runner.steps_run + sum(1 for _ in range(iterations)) * 2  # count and the branch test per iteration
    # the baseline: the same work with no runner: the same executors, the same conditions, the same store
    ctx = Context(arm)
    branch = next(ins for ins in plan.code if type(ins) is P.Branch and "n" in ins.cond.source
                  and "ITER" not in ins.cond.source and ">=" not in ins.cond.source)
    assign = next(ins for ins in plan.code if type(ins) is P.Assign)
    ops = [op for op in plan.code if type(op) is Op]
    reads = ArmReads(lambda: arm)
    store = dict(plan.initial)
    t0 = time.perf_counter()
    for _ in range(iterations):
        store[assign.key] = assign.expr.evaluate(P.Bound(assign.scope, store))
        taken = branch.cond.evaluate(P.Bound(branch.scope, store), reads)
        execute(ctx, ops[0] if taken else ops[1])
    t_base = time.perf_counter() - t0
    return t_run, t_base, executed


def main() -> None:
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        bench_validation(tmp)
        for label, cond in (("over variables", "n % 2 == 0"), ("reading controller input 2", "controller_input(2) == 0")):
            n = 2000
            t_run, t_base, steps = bench_runner(n, cond, tmp)
            print(f"(b) runner, condition {label}: {n:,} iterations, {steps:,} steps and instructions in "
                  f"{t_run * 1000:.0f} ms = {t_run / steps * 1000:.3f} ms each (target < 2 ms); "
                  f"bare loop of the same work {t_base / steps * 1000:.3f} ms each; "
                  f"runner overhead {(t_run - t_base) / steps * 1000:.3f} ms each")


if __name__ == "__main__":
    main()
