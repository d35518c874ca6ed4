"""Keep-out check cost of streams, velocities and playback (docs/KINEMATICS.md §8, streams), with a
20-object scene, next to baselines measured in the same run.

- a 2,500-target joint servo stream (10 s at 250 Hz) checked whole before its first target, against
  the period the stream has per target (4 ms) and the send of one target to the in-process simulator;
- one servo target of an open stream (the API's), checked on the way from the one before;
- a 10 s joint velocity and a 10 s TCP velocity, against a one-off `move line`'s check;
- a 10 s playback (2,500 samples), against the same stream's check.
Run: python tests/bench/bench_keepout_streams.py
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from lite6cli.app.scene import SceneGuard  # noqa: E402
from lite6cli.kinematics import fk, keepout, sweeps  # noqa: E402
from lite6cli.recipe.simcheck import connect, throwaway_sim  # noqa: E402
from tests.bench.bench_keepout import scene  # noqa: E402
from tests.bench.timing import best  # noqa: E402


def main() -> None:
    s20 = scene(20)
    q0 = np.radians([0, 20, 60, 0, 40, 0])
    targets = [list(q0 + np.radians([20, 5, -5, 0, 10, 0]) * 0.5 * (1 - math.cos(math.pi * k / 2499)))
               for k in range(2500)]
    stream_path = sweeps.servo_joints(q0, targets)
    assert keepout.first_contact_dense(s20, stream_path) is None

    def whole_stream():
        keepout.first_contact_dense(s20, keepout.densify(np.asarray([q0, *targets]), None), None)

    t_stream = best(whole_stream, 5)
    sim = throwaway_sim(list(q0))
    arm = connect(sim)
    arm.recover()
    arm.set_mode(1)
    t_send = best(lambda: arm.move("move_servoj", {"joints": (*targets[1], 0.0), "speed": 0.0, "acc": 0.0,
                                                   "mvtime": 0.0}), 50)
    guard = SceneGuard(lambda: s20)
    arm.motion_guard = guard
    arm.move("move_servoj", {"joints": (*targets[0], 0.0), "speed": 0.0, "acc": 0.0, "mvtime": 0.0})
    k = [1]

    def one_target():
        arm.motion_guard = None
        guard(arm, "move_servoj", {"joints": (*targets[k[0]], 0.0)})
        k[0] = k[0] % 2498 + 1

    t_target = best(one_target, 200)
    t_jv = best(lambda: keepout.first_contact_dense(s20, sweeps.joint_velocity(q0, np.radians([2, 1, -1, 0, 1, 0]),
                                                                               10.0)), 5)
    t_tv = best(lambda: keepout.first_contact_dense(s20, sweeps.tcp_velocity(q0, [10, 5, 0, 0, 0, 0], False,
                                                                             10.0)), 5)
    start = fk(q0)
    t_line = best(lambda: keepout.first_contact(s20, keepout.line_path(q0, start, [250.0, 120.0, 220.0,
                                                                                    math.pi, 0.0, 0.0])), 5)
    t_play = best(lambda: keepout.first_contact_dense(s20, sweeps.playback(q0, targets)), 5)
    print(f"servo stream, 2,500 joint targets, checked whole: {t_stream * 1e3:.1f} ms "
          f"(baseline: the stream lasts 10,000 ms at 250 Hz; one target sent in process {t_send * 1e3:.3f} ms)")
    print(f"one servo target of an open stream: {t_target * 1e3:.3f} ms "
          f"(baseline: the 4 ms period at 250 Hz; one target sent {t_send * 1e3:.3f} ms)")
    print(f"joint velocity, 10 s: {t_jv * 1e3:.1f} ms; TCP velocity, 10 s: {t_tv * 1e3:.1f} ms "
          f"(baseline: a one-off move line's check {t_line * 1e3:.1f} ms)")
    print(f"playback, 2,500 samples: {t_play * 1e3:.1f} ms (baseline: the same stream {t_stream * 1e3:.1f} ms)")


if __name__ == "__main__":
    main()
