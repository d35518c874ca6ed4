"""`lite6 facts` and `lite6 apply FILE` against one served simulator, each beside its baseline in
the same run: facts vs `lite6 status` (what a playbook read cost before), an unchanged apply (read
only) vs the first apply (reads and writes) vs one `lite6 set` per setting. Median of N runs.

Run: python tests/bench/bench_facts.py [--runs N]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from tests.helpers import private_env, serving  # noqa: E402

CONFIG = {"tcp-offset": "0 0 60 0 0 0", "tcp-load": "0.5 0 0 30", "collision-sensitivity": "2",
          "fence": "off", "tcp-boundary": "500 -500 500 -500 600 -100"}


def seconds(args: list[str], env: dict[str, str], cwd: str) -> float:
    start = time.perf_counter()
    out = subprocess.run([sys.executable, "-m", "lite6cli", *args], env=env, cwd=cwd, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=5)
    runs = parser.parse_args().runs
    with tempfile.TemporaryDirectory() as tmp, serving(speed=50) as sim:
        env = private_env(Path(tmp))
        path = os.path.join(tmp, "cell.yaml")
        with open(path, "w") as f:
            f.write("".join(f"{k}: [{', '.join(v.split())}]\n" for k, v in CONFIG.items()))
        r = ["-r", sim.target]
        rows = {"status (baseline)": [], "facts": [], "apply, first (writes)": [], "apply, unchanged": [],
                "set x5, one per setting": []}
        for _ in range(runs):
            rows["status (baseline)"].append(seconds([*r, "status"], env, tmp))
            rows["facts"].append(seconds([*r, "--json", "facts"], env, tmp))
            seconds([*r, "set", "tcp-offset", "0", "0", "0", "0", "0", "0"], env, tmp)  # differ again
            rows["apply, first (writes)"].append(seconds([*r, "apply", path], env, tmp))
            rows["apply, unchanged"].append(seconds([*r, "apply", path], env, tmp))
            rows["set x5, one per setting"].append(sum(seconds([*r, "set", k, *v.split()], env, tmp)
                                                       for k, v in CONFIG.items()))
        for name, values in rows.items():
            print(f"{name:28s} {statistics.median(values) * 1000:8.0f} ms (median of {runs})")


if __name__ == "__main__":
    main()
