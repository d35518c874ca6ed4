"""Kinematics throughput: closed-form IK and FK solves per second.

Target: at least 3,000 IK solves/s on one core (the simulator solves one IK
per control tick during Cartesian moves).  The machine is shared and noisy, so
two baselines are measured in the same process and reported as ratios:
an empty Python function call, and one 4x4 numpy matmul.
Run: python tests/bench/bench_ik.py [--seconds S] [--poses N]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from lite6cli import kinematics as k  # noqa: E402


def rate(fn, items, seconds: float) -> float:
    """Calls per second of fn(item), cycling through items, best of 3 slices."""
    best = 0.0
    slice_s = seconds / 3
    for _ in range(3):
        n, t0 = 0, time.perf_counter()
        deadline = t0 + slice_s
        while True:
            for it in items:
                fn(it)
            n += len(items)
            now = time.perf_counter()
            if now >= deadline:
                break
        best = max(best, n / (now - t0))
    return best


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=1.5, help="time per measurement")
    ap.add_argument("--poses", type=int, default=1000, help="distinct random targets")
    args = ap.parse_args()

    rng = np.random.default_rng(1)
    lim = np.array(k.JOINT_LIMITS)
    joints = rng.uniform(lim[:, 0], lim[:, 1], size=(args.poses, 6))
    poses = [k.fk(q) for q in joints]
    # seeds near the answer, as in a control loop (previous tick's joints)
    seeds = [q + rng.normal(0, 0.01, 6) for q in joints]
    offset = (0.0, 0.0, 60.0, 0.0, 0.0, 0.0)
    ik_items = list(zip(poses, seeds, strict=True))
    tcp_items = [(k.fk(q, offset), s) for q, s in zip(joints, seeds, strict=True)]
    line = k.CartesianLine(poses[0], poses[1])
    eye = np.eye(4)
    m = k.fk_matrix(joints[0])

    def empty(_):
        return None

    def matmul(_):
        return m @ eye

    results = {
        "baseline: empty call": rate(empty, ik_items, args.seconds),
        "baseline: 4x4 matmul": rate(matmul, ik_items, args.seconds),
        "fk (pose6)": rate(k.fk, list(joints), args.seconds),
        "fk_matrix (4x4)": rate(k.fk_matrix, list(joints), args.seconds),
        "ik (seeded, limits)": rate(lambda it: k.ik(it[0], it[1]), ik_items, args.seconds),
        "ik (seeded, TCP offset)": rate(lambda it: k.ik(it[0], it[1], offset), tcp_items, args.seconds),
        "ik_all": rate(lambda it: k.ik_all(it[0], it[1]), ik_items, args.seconds),
        "line.ik_at (tick)": rate(lambda it: line.ik_at(0.5, it[1]), ik_items, args.seconds),
    }
    solved = sum(k.ik(p, s) is not None for p, s in ik_items)

    call, mm = results["baseline: empty call"], results["baseline: 4x4 matmul"]
    print(f"{'operation':26} {'per second':>12} {'us/op':>8} {'x empty call':>13} {'x matmul':>9}")
    for name, r in results.items():
        print(f"{name:26} {r:12,.0f} {1e6 / r:8.2f} {call / r:13.1f} {mm / r:9.2f}")
    ik_rate = results["ik (seeded, limits)"]
    verdict = "ok" if ik_rate >= 3000 else "BELOW TARGET"
    print(f"\nIK: {ik_rate:,.0f} solves/s (target 3,000: {verdict}); "
          f"{solved}/{len(ik_items)} random targets solved")


if __name__ == "__main__":
    main()
