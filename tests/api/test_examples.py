"""Every script in docs/examples/ runs on the simulator and does what it says."""

from __future__ import annotations

import subprocess
import sys

import pytest

from ..helpers import ROOT, private_env

EXAMPLES = ROOT / "docs" / "examples"
EXPECT = {  # a line each script must print
    "move_square.py": "at Pose(250.000, 50.000, 200.000",
    "digital_io.py": "refused: controller output 16 does not exist",
    "gripper_pick.py": "gripper open at Pose(250.000, 100.000, 150.000",
    "servo_loop.py": "200 targets at",
    "trajectory_record_play.py": "played back; joints Joints(0.000, 10.000, 40.000, 0.000, 30.000, 0.000)",
    "read_reports.py": "ended at Pose(250.000, ",
}


def test_every_example_is_listed():
    assert sorted(p.name for p in EXAMPLES.glob("*.py")) == sorted(EXPECT)


@pytest.mark.parametrize("name", sorted(EXPECT))
def test_example_runs_on_the_simulator(name, tmp_path):
    out = subprocess.run([sys.executable, str(EXAMPLES / name), "sim://examples"], capture_output=True, text=True,
                         env=private_env(tmp_path, sim_speed=100), cwd=tmp_path, timeout=180)
    assert out.returncode == 0, out.stderr
    assert EXPECT[name] in out.stdout, out.stdout
    assert "Traceback" not in out.stderr
    if name == "read_reports.py":
        rows = (tmp_path / "reports.csv").read_text().splitlines()
        assert rows[0].startswith("t [s],wall [ISO 8601],state") and len(rows) >= 2
