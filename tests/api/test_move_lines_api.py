"""arm.move_lines: the code behind `lite6 move lines` (app/moves.py), from Python."""

from __future__ import annotations

import pytest

import lite6cli as lite6
from lite6cli.api.errors import UsageError
from tests.helpers import private_env


def test_move_lines_runs_the_rounds_and_refuses_a_bad_pose_before_sending(tmp_path):
    with lite6.connect("sim://lines", environ=private_env(tmp_path, sim_speed=20)) as arm:
        arm.enable()
        m = arm.move_lines([(250, 0, 200, 180, 0, 0), (250, 60, 200, 180, 0, 0)], radius=[0, 5], times=2,
                           speed=200)
        assert m.done and abs(arm.pose.y - 60) < 0.01
        before = arm.pose
        with pytest.raises(UsageError) as err:
            arm.move_lines([(250, 0, 200, 180, 0, 0), (900, 0, 200, 180, 0, 0)])
        assert "pose 2 of 2" in str(err.value)
        assert abs(arm.pose.y - before.y) < 0.01 and abs(arm.pose.x - before.x) < 0.01  # nothing moved
