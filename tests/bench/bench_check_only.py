"""What `--check-only`'s rehearsal of the path costs, and what the plotted speed of a bursty log is.

(a) `move line ... --check-only` in-process on a private embedded simulator: the whole answer
    (the controller's check and the rehearsal on a throwaway simulator, app/rehearse.py) against
    the controller's check alone (the same request, no rehearsal) in the same run; median of N.
(b) The peak TCP speed `lite6 plot` draws for a 120 mm/s move logged at 100 Hz whose frames
    arrived five at a time (tests/plot/test_read_at_a_glance.py's log): worked out on the
    controller's clock (plot/logscene.py) against from arrival times (what `plot` did before).

Run: python tests/bench/bench_check_only.py [--runs N]
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent
sys.path.insert(0, str(ROOT))


def check_only(runs: int) -> tuple[float, float]:
    from lite6cli.app import values as A
    from lite6cli.app.rehearse import path_fails
    from tests.helpers import private_env
    from tests.inprocess import runner

    with tempfile.TemporaryDirectory() as tmp:
        run = runner(private_env(Path(tmp), sim_speed=200))
        assert run("enable")[0] == 0 and run("move", "line", "250", "0", "200", "180", "0", "0")[0] == 0
        whole, alone = [], []
        for _ in range(runs):
            t = time.perf_counter()
            code, _, _ = run("move", "line", "-50", "0", "100", "180", "0", "0", "--check-only")
            whole.append(time.perf_counter() - t)
            assert code == 1
        # the controller's answer alone, over the same in-process connection kind
        from lite6cli.app.env import Environment

        env = Environment(environ=private_env(Path(tmp), sim_speed=200))
        arm = env.arm()
        p = A.pose_to_wire(A.DEGREES, [-50, 0, 100, 180, 0, 0])
        for _ in range(runs):
            t = time.perf_counter()
            arm.move_line(p, 100.0, 2000.0, check_only=True)
            alone.append(time.perf_counter() - t)
        t = time.perf_counter()
        path_fails(arm, lambda on: on.move_line(p, 100.0, 2000.0))
        rehearsal = time.perf_counter() - t
        env.close()
    print(f"rehearsal alone (one call): {rehearsal * 1000:.1f} ms")
    return statistics.median(whole), statistics.median(alone)


def bursty_peaks() -> tuple[float, float]:
    from lite6cli.app.reportlog import read_log
    from lite6cli.plot import logscene
    from tests.plot.test_read_at_a_glance import bursty_log

    with tempfile.TemporaryDirectory() as tmp:
        log = read_log(str(bursty_log(Path(tmp) / "arm.csv")))
    c = log.columns
    t = [float(v) for v in c["t"]]
    now = max(logscene.speed_from_pose(logscene.controller_clock(t), c))
    before = 0.0
    for k in range(1, len(t)):  # the old way: distance over arrival-time differences
        dt = t[k] - t[k - 1]
        d = math.dist((c["x"][k], c["y"][k], c["z"][k]), (c["x"][k - 1], c["y"][k - 1], c["z"][k - 1]))
        before = max(before, d / dt if dt > 0 else 0.0)
    return now, before


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=5)
    args = ap.parse_args()
    whole, alone = check_only(args.runs)
    print(f"check-only, answer with the path rehearsed: {whole * 1000:.1f} ms (median of {args.runs}); "
          f"baseline, the controller's check alone: {alone * 1000:.1f} ms")
    now, before = bursty_peaks()
    print(f"plotted peak speed of a 120 mm/s bursty log: {now:.1f} mm/s on the controller's clock; "
          f"baseline, from arrival times: {before:.0f} mm/s")


if __name__ == "__main__":
    main()
