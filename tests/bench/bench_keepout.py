"""Keep-out check cost: one move's path checked against a 20-object scene, and 1,000 moves.

Targets (docs/KINEMATICS.md §8): the check adds at most 10 ms to a one-off `move line`, and at
most 1 s to a 1,000-move recipe's check. Baselines measured in the same run:
- one_off: whole processes, `lite6 -r tcp://... move line` (and `--check-only`) on a served
  simulator with and without `--scene` (20 objects), interleaved pairs, median CPU and wall;
- recipe_check: `lite6 recipe check` of 1,000 moves with and without the scene, interleaved;
- main: in process, the path sampling alone, the pointwise and the vectorised check of one path,
  and 1,000 paths checked against an empty scene.
Run: python tests/bench/bench_keepout.py [--runs N] [--only one_off|recipe_check|main]
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from lite6cli.kinematics import fk, keepout  # noqa: E402
from tests.bench.timing import best as wall_best  # noqa: E402


def best(fn, rounds: int = 3) -> float:
    """The least CPU time (s) of `rounds` calls: a busy shared machine's preemption does not count."""
    return wall_best(fn, rounds, clock=time.process_time)

def scene(n: int) -> keepout.Scene:
    return keepout.parse(scene_data(n))


def scene_data(n: int) -> dict:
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
    return {"margin": 10, "objects": objects}


def _timed(cmd: list[str], env: dict[str, str]) -> tuple[float, float]:
    """(CPU, wall) seconds of one process, run beside the state folder (so `-m lite6cli` is the
    package on sys.path, not a checkout in the current folder); it must succeed."""
    import os
    import resource
    import subprocess

    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    r = subprocess.run(cmd, env=env, capture_output=True, text=True,
                       cwd=os.path.dirname(env["XDG_STATE_HOME"]))
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    assert r.returncode == 0, (cmd, r.stdout, r.stderr)
    return r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime, wall


def one_off(runs: int = 15) -> None:
    """A one-off `move line` (and `--check-only`) as a whole process, with and without the
    20-object scene, on a served simulator (a real arm's client: no simulator in the process)."""
    import json
    import os
    import statistics
    import subprocess
    import tempfile

    from tests.ports import free_control_port

    tmp = Path(tempfile.mkdtemp(prefix="bench_keepout_"))
    env = {**os.environ, "XDG_STATE_HOME": str(tmp / "state"), "XDG_CONFIG_HOME": str(tmp / "config")}
    for name in ("PYTHONDONTWRITEBYTECODE", "LITE6_SIM_INPROCESS", "LITE6_SCENE", "LITE6_ROBOT"):
        env.pop(name, None)
    (tmp / "scene.yaml").write_text(json.dumps(scene_data(20)))  # JSON is YAML
    port = free_control_port()
    lite6 = [sys.executable, "-m", "lite6cli"]
    server = subprocess.Popen(lite6 + ["sim", "serve", "--port", str(port), "--speed", "1000"], env=env, cwd=tmp,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        assert server.stdout is not None and "listening" in server.stdout.readline()
        base = lite6 + ["-r", f"tcp://127.0.0.1:{port}"]
        _timed(base + ["enable"], env)
        _timed(base + ["move", "joint", "0", "20", "60", "0", "40", "0"], env)
        # back and forth along a 128 mm line clear of every object
        there, back = ["250", "120", "220", "180", "0", "0"], ["281.348", "0", "251.309", "180", "0", "0"]
        for label, extra in (("move line", []), ("move line --check-only", ["--check-only"])):
            times: dict[str, list[tuple[float, float]]] = {"without": [], "with": []}
            for i in range(runs + 1):
                for name, scene_args in (("without", []), ("with", ["--scene", str(tmp / "scene.yaml")])):
                    # each timed command makes the same move from the same place (the line there;
                    # untimed, the arm goes back)
                    t = _timed(base + scene_args + ["move", "line", *there] + extra, env)
                    if not extra:
                        _timed(base + ["move", "line", *back], env)
                    if i:  # the first pair fills the file cache and the scene's kept document
                        times[name].append(t)
            cpu = {k: statistics.median(c for c, _ in v) for k, v in times.items()}
            wall = {k: statistics.median(w for _, w in v) for k, v in times.items()}
            print(f"one-off {label} (median of {runs} interleaved pairs): CPU {cpu['with'] * 1e3:.0f} ms with the "
                  f"20-object scene vs {cpu['without'] * 1e3:.0f} ms without, adds {(cpu['with'] - cpu['without']) * 1e3:.0f} ms; "
                  f"wall {wall['with'] * 1e3:.0f} vs {wall['without'] * 1e3:.0f} ms, adds "
                  f"{(wall['with'] - wall['without']) * 1e3:.0f} ms (target <= 10 ms)")
    finally:
        server.terminate()
        server.wait(10)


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
    pointwise = getattr(keepout, "first_contact_pointwise", None)  # absent before it was written
    t_point = best(lambda: pointwise(s20, path_line), 7) if pointwise else math.nan
    t_vector = best(lambda: keepout.contacts(s20, np.asarray(path_line), first_only=True), 7)
    print(f"CPU, in process: move line ({len(path_line)} samples): path sampling {t_sample * 1e3:.2f} ms; "
          f"with the check against 20 objects {t_line * 1e3:.2f} ms (empty scene {t_empty * 1e3:.2f} ms); "
          f"the check adds {(t_line - t_sample) * 1e3:.2f} ms (target <= 10 ms)")
    print(f"  its check alone: point by point {t_point * 1e3:.2f} ms, vectorised {t_vector * 1e3:.2f} ms "
          f"(numpy loaded; POINTWISE_SAMPLES = {getattr(keepout, 'POINTWISE_SAMPLES', None)})")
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

    thousand(s20)  # warm: the first pass fills the IK's and the sampler's caches for both runs
    t_without = best(lambda: thousand(empty), 2)
    t_with = best(lambda: thousand(s20), 2)
    print(f"1,000 moves: paths sampled {t_without:.2f} s; and checked against 20 objects {t_with:.2f} s; "
          f"the check adds {t_with - t_without:.2f} s (target <= 1 s)")


def recipe_check(moves: int = 1000) -> None:
    """`lite6 recipe check` of a 1,000-move recipe (bench_plot's) with and without the 20 objects."""
    import json
    import os
    import tempfile

    from tests.bench.bench_plot import recipe

    tmp = Path(tempfile.mkdtemp(prefix="bench_keepout_"))
    env = {**os.environ, "XDG_STATE_HOME": str(tmp / "state"), "XDG_CONFIG_HOME": str(tmp / "config")}
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    (tmp / "many.yaml").write_text(recipe(moves))
    (tmp / "scene.yaml").write_text(json.dumps(scene_data(20)))  # JSON is YAML
    base = [sys.executable, "-m", "lite6cli", "recipe", "check", str(tmp / "many.yaml"), "--dry-run"]
    times: dict[str, list[tuple[float, float]]] = {"without": [], "with": []}
    for _ in range(3):  # interleaved: the machine is shared
        for label, extra in (("without", []), ("with", ["--scene", str(tmp / "scene.yaml")])):
            times[label].append(_timed(base[:3] + extra + base[3:], env))
    (ca, a), (cb, b) = (min(times[k], key=lambda t: t[1]) for k in ("without", "with"))
    print(f"recipe check of {moves} moves (the fastest of 3 interleaved): {a:.2f} s without a scene, {b:.2f} s "
          f"with 20 objects, the check adds {b - a:.2f} s (target <= 1 s); CPU {ca:.2f} s and {cb:.2f} s, "
          f"adds {cb - ca:.2f} s")


if __name__ == "__main__":
    import argparse

    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=15, help="interleaved pairs of the one-off commands")
    ap.add_argument("--only", choices=("one_off", "recipe_check", "main"))
    args = ap.parse_args()
    if args.only in (None, "one_off"):
        one_off(args.runs)
    if args.only in (None, "recipe_check"):
        recipe_check()
    if args.only in (None, "main"):
        main()
