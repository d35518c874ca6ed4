"""What `lite6 run` pays for the step record `lite6 view RECIPE` follows (app/runrecord.py).

A recipe of 1,000 steps that each move a little (500 times two `move_line`s), run by `lite6 run`
in this process on its in-process simulator at 10,000x, twice with the record and twice without
it (RunSession made to skip it), alternately; the figure is the difference per step. Same-run
baselines: the run without the record, and one record written (`runrecord.write`) on its own.

Nothing here is a test: it prints figures. Run: python tests/bench/bench_run_record.py
"""

from __future__ import annotations

import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from lite6cli.app import runrecord  # noqa: E402
from lite6cli.recipe import session  # noqa: E402
from tests.helpers import private_env  # noqa: E402
from tests.inprocess import runner  # noqa: E402

STEPS = 1000
RECIPE = f"""version: 1
name: many small moves
units: {{angles: deg}}
poses:
  a: {{pose: [250, -5, 200, 180, 0, 0]}}
  b: {{pose: [250, 5, 200, 180, 0, 0]}}
steps:
  - repeat:
      times: {STEPS // 2}
      steps:
        - move_line: a
        - move_line: b
"""


def timed_run(run, recipe: str) -> float:
    t0 = time.perf_counter()
    code, _, err = run("run", recipe, "--quiet")
    if code:
        raise SystemExit(err)
    return time.perf_counter() - t0


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        recipe = Path(tmp) / "many.yaml"
        recipe.write_text(RECIPE)
        run = runner(private_env(Path(tmp), sim_speed=10000))
        writes = [0]
        real_write = runrecord.write

        def counted(path: str, data) -> None:
            writes[0] += 1
            real_write(path, data)

        runrecord.write = counted
        recorded = session.RunSession._recorded
        timed_run(run, str(recipe))  # warm: imports, the simulator's first start
        with_record, without = [], []
        for _ in range(2):
            session.RunSession._recorded = recorded
            writes[0] = 0
            with_record.append(timed_run(run, str(recipe)))
            session.RunSession._recorded = lambda self, events, target: None  # type: ignore[assignment,method-assign]
            without.append(timed_run(run, str(recipe)))
        session.RunSession._recorded = recorded
        runrecord.write = real_write
        path = str(Path(tmp) / "state" / "one.json")
        n, t0 = 2000, time.perf_counter()
        for i in range(n):
            runrecord.write(path, {"pid": 1, "state": "running", "step": i, "label": "move_line a",
                                   "where": "many.yaml:9", "path": "many:9 > repeat 1 of 500", "at": i})
        one = (time.perf_counter() - t0) / n
    w, wo = statistics.median(with_record), statistics.median(without)
    print(f"{STEPS} steps run: {w:.2f} s with the record ({writes[0]} writes), {wo:.2f} s without "
          f"(baseline, same run): {(w - wo) / STEPS * 1000:+.3f} ms per step")
    print(f"one record written on its own: {one * 1e6:.0f} us (x {writes[0]} writes = "
          f"{one * writes[0]:.2f} s of the run)")


if __name__ == "__main__":
    main()
