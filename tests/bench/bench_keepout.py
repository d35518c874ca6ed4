"""Keep-out check cost: one move's path checked against a 20-object scene, and 1,000 moves.

Targets (docs/KINEMATICS.md §8): the check adds at most 10 ms to a one-off `move line`, and at
most 1 s to a 1,000-move recipe's check. Baselines measured in the same run: the same moves'
path sampling alone (IK along the line; what the reach checks need anyway) and an empty scene.
Run: python tests/bench/bench_keepout.py
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from lite6cli.kinematics import fk, keepout  # noqa: E402
from tests.bench.timing import best  # noqa: E402


def scene(n: int) -> keepout.Scene:
    """A table and n-1 small objects around the workspace, clear of the test moves."""
    rng = np.random.default_rng(7)
    objects = {"table": {"box": {"center": [0, 0, -20], "size": [1200, 1200, 40]}}}
    for i in range(n - 1):
        angle = rng.uniform(0, 2 * math.pi)
        r = rng.uniform(520, 700)
        kind = ("box", "cylinder", "sphere")[i % 3]
        c = [float(r * math.cos(angle)), float(r * math.sin(angle)), float(rng.uniform(50, 400))]
        spec = {"box": {"center": c, "size": [60, 60, 60], "yaw": 15},
                "cylinder": {"center": [c[0], c[1], 0], "radius": 30, "height": 500},
                "sphere": {"center": c, "radius": 40}}[kind]
        objects[f"o{i}"] = {kind: spec}
    return keepout.parse({"margin": 10, "objects": objects})


def main() -> None:
    s20, empty = scene(20), keepout.Scene()
    q0 = np.radians([0, 20, 60, 0, 40, 0])
    start = fk(q0)
    line_end = [250.0, 120.0, 220.0, math.pi, 0.0, 0.0]
    joint_end = np.radians([60, 10, 50, 0, 40, 30])

    def sample_line():
        return keepout.line_path(q0, start, line_end)

    path_line = sample_line()
    path_joint = keepout.joint_path(q0, joint_end)
    assert keepout.first_contact(s20, path_line) is None and keepout.first_contact(s20, path_joint) is None
    t_sample = best(sample_line, 7)
    t_line = best(lambda: keepout.first_contact(s20, sample_line()), 7)
    t_joint = best(lambda: keepout.first_contact(s20, keepout.joint_path(q0, joint_end)), 7)
    t_empty = best(lambda: keepout.first_contact(empty, sample_line()), 7)
    print(f"move line ({len(path_line)} samples): path sampling {t_sample * 1e3:.2f} ms; "
          f"with the check against 20 objects {t_line * 1e3:.2f} ms (empty scene {t_empty * 1e3:.2f} ms); "
          f"the check adds {(t_line - t_sample) * 1e3:.2f} ms (target <= 10 ms)")
    print(f"move joint ({len(path_joint)} samples): sampled and checked against 20 objects in {t_joint * 1e3:.2f} ms")

    # 1,000 moves: alternating joint and line moves between four poses (a pick-and-place cycle)
    poses = [[250, -100, 200, math.pi, 0, 0], [250, 100, 200, math.pi, 0, 0],
             [300, 100, 150, math.pi, 0, 0], [300, -100, 150, math.pi, 0, 0]]
    from lite6cli.kinematics import ik

    joints = [ik(p, q0) for p in poses]

    def thousand(sc: keepout.Scene) -> None:
        for i in range(1000):
            a, b = i % 4, (i + 1) % 4
            if i % 2:
                path = keepout.joint_path(joints[a], joints[b])
            else:
                path = keepout.line_path(joints[a], poses[a], poses[b])
            keepout.first_contact(sc, path)

    t_without = best(lambda: thousand(empty), 1)
    t_with = best(lambda: thousand(s20), 1)
    print(f"1,000 moves: paths sampled {t_without:.2f} s; and checked against 20 objects {t_with:.2f} s; "
          f"the check adds {t_with - t_without:.2f} s (target <= 1 s)")


if __name__ == "__main__":
    main()
