"""The background simulator's save check (sim/daemon.py, every SAVE_INTERVAL = 0.25 s) while the
arm moves with a trajectory loaded: what one check costs the simulator's loop.

Baseline, measured in the same run: the full copy, compare and dump of the whole state
(store.to_json / state_text) that the check made before. Target: well under the interval,
whatever the number of samples.
Run: python tests/bench/bench_sim_save.py [--samples N]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from lite6cli.sim.daemon import SAVE_INTERVAL  # noqa: E402
from lite6cli.sim.store import SimState, StateWriter, state_text  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=5000, help="rows per sample list (20 s at 250 Hz: 5000)")
    ap.add_argument("--checks", type=int, default=5)
    n = ap.parse_args().samples
    state = SimState(state=1)
    rows = [[0.0001 * i, 0.2, 0.3, 0.0, 0.1, 0.0] for i in range(n)]
    state.trajectories = {"test.traj": [list(r) for r in rows]}
    state.loaded_trajectory = [list(r) for r in rows]
    state.last_recording = [list(r) for r in rows]

    def old_check(prev):
        snap = state.to_json()
        if snap != prev:
            state_text(state)
        return snap

    writer = StateWriter()

    def new_check(prev):
        snap = writer.signature(state)
        if snap != prev:
            writer.text(state)
        return snap

    for name, check in (("before (full copy, compare, dump)", old_check), ("now (StateWriter)", new_check)):
        prev = check(None)
        t0 = time.perf_counter()
        checks = ap.parse_args().checks
        for i in range(checks):
            state.joints = (0.001 * i, 0.2, 0.3, 0.0, 0.1, 0.0)  # the arm moved since the last check
            prev = check(prev)
        per = (time.perf_counter() - t0) / checks
        print(f"{name:36s} {per * 1000:8.1f} ms per check ({per / SAVE_INTERVAL:5.0%} of the {SAVE_INTERVAL:g} s "
              f"interval), 3 lists of {n} samples")


if __name__ == "__main__":
    main()
