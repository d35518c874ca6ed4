"""`lite6 get`/`set` of the common parameters, `get iden-status|poe-status|verification`,
`kin pose-offset`, `traj speeding` and `set dh`, on the simulator: the --json shapes, what
they send, and bad input refused with exit 2 before anything is sent."""

from __future__ import annotations

import pytest

from ..helpers import private_env
from ..inprocess import sent_registers
from ..inprocess import traced as run
from ..inprocess import traced_json as as_json

DH = "0 243.3 0 0 -90 0 -90 0 -90 0 180 200 0 227.6 90 87 0 0 90 0 0 70 -90 0"


@pytest.fixture
def environ(tmp_path):
    return private_env(tmp_path)


def test_common_params_are_set_and_read_back(environ):
    assert as_json(environ, "get", "cmd-mat-history")[0] == {"cmd_mat_history": 0, "units": {"angles": "deg"}}
    _, err = run(environ, "set", "cmd-mat-history", "5")
    assert sent_registers(err)[-1] == 232
    assert as_json(environ, "get", "cmd-mat-history")[0]["cmd_mat_history"] == 5
    run(environ, "set", "fdb-mat-history", "12")
    assert as_json(environ, "get", "fdb-mat-history")[0]["fdb_mat_history"] == 12
    assert as_json(environ, "get", "external-device-monitor")[0]["external_device_monitor"] == \
        {"device": "off", "device_type": 0, "frequency": 0}
    run(environ, "set", "external-device-monitor", "bio-gripper-g2", "25")
    assert as_json(environ, "get", "external-device-monitor")[0]["external_device_monitor"] == \
        {"device": "bio-gripper-g2", "device_type": 3, "frequency": 25}
    run(environ, "set", "tgpio-monitor", "on", "50")
    assert as_json(environ, "get", "tgpio-monitor")[0]["tgpio_monitor"] == {"on": 1, "frequency": 50}
    run(environ, "set", "tgpio-monitor", "off")
    assert as_json(environ, "get", "tgpio-monitor")[0]["tgpio_monitor"] == {"on": 0, "frequency": 0}
    out, _ = run(environ, "get", "tgpio-monitor")
    assert out.splitlines()[1:] == ["on         0", "frequency  0"]


def test_status_reads(environ):
    for what, register in (("iden-status", 234), ("poe-status", 234), ("verification", 3)):
        data, err = as_json(environ, "get", what)
        assert data == {what.replace("-", "_"): 0, "units": {"angles": "deg"}}
        assert sent_registers(err)[-1] == register


def test_pose_offset(environ):
    data, err = as_json(environ, "kin", "pose-offset", *"250 0 200 180 0 0 250 0 100 180 0 90".split())
    assert data["offset"] == pytest.approx([0, 0, -100, 0, 0, -90], abs=1e-4)
    assert data["orientation"] == "rpy" and data["pose1"] == [250, 0, 200, 180, 0, 0]
    assert sent_registers(err)[-1] == 76
    data, _ = as_json(environ, "--radians", "kin", "pose-offset", *"0 0 0 0 0 0 10 0 0 0 0 1.5".split(),
                      "--axis-angle-in", "--axis-angle-out")
    assert data["offset"] == pytest.approx([10, 0, 0, 0, 0, 1.5], abs=1e-5) and data["orientation"] == "axis-angle"
    out, _ = run(environ, "kin", "pose-offset", *"0 0 0 0 0 0 1 2 3 0 0 0".split())
    assert out == "1, 2, 3, 0, 0, 0   (mm, deg)\n"


def test_traj_speeding(environ):
    data, _ = as_json(environ, "traj", "speeding", code=4)
    assert "no trajectory loaded" in data["error"]["message"]
    run(environ, "enable")
    run(environ, "traj", "record", "start")
    run(environ, "move", "joint", "0", "0", "30", "0", "0", "0", "--speed", "100")
    run(environ, "traj", "record", "stop")
    run(environ, "traj", "save", "t.traj")
    run(environ, "traj", "load", "t.traj")
    data, err = as_json(environ, "traj", "speeding", "--speed", "1")
    assert data == {"rate": 1, "result": 0, "overspeeds": False, "units": {"speed": "deg/s"}}
    assert sent_registers(err)[-1] == 230
    data, _ = as_json(environ, "traj", "speeding", "--speed", "2", code=1)
    assert data["overspeeds"] and data["joint"] == 3 and data["speed"] == pytest.approx(200, rel=1e-3)
    out, _ = run(environ, "--radians", "traj", "speeding", "--speed", "4", code=1)
    assert out.startswith("at 4x: J3 would reach 6.98") and "rad/s, over its limit" in out


def test_set_dh_asks_and_is_read_back(environ):
    _, err = run(environ, "set", "dh", *DH.split(), code=2)
    assert "confirm with --yes (nothing was sent)" in err and sent_registers(err) == []
    _, err = run(environ, "set", "dh", *DH.split(), "--yes")
    assert sent_registers(err)[-1] == 68
    assert as_json(environ, "get", "dh")[0]["dh"]["J6"] == {"theta_offset": 0.0, "d": 70.0, "alpha": -90.0, "a": 0.0}
    run(environ, "set", "dh", "default", "--yes")
    assert as_json(environ, "get", "dh")[0]["dh"]["J6"]["d"] == pytest.approx(61.5, abs=1e-3)


@pytest.mark.parametrize("args", [
    "set cmd-mat-history -1", "set cmd-mat-history 2.5", "set cmd-mat-history", "set fdb-mat-history x",
    "set external-device-monitor lite-gripper 10", "set external-device-monitor xarm-gripper",
    "set external-device-monitor xarm-gripper 0", "set external-device-monitor off 1 2",
    "set tgpio-monitor", "set tgpio-monitor on", "set tgpio-monitor maybe 5", "set tgpio-monitor on -5",
    # at most 1e6 on a command line (docs/DESIGN.md §3 Numbers)
    "set cmd-mat-history 1000001", "set tgpio-monitor on 99999999", "set external-device-monitor robotiq 2000000",
    "kin pose-offset 1 2 3 4 5 6", "kin pose-offset 1 2 3 4 5 6 7 8 9 10 11 x",
    "traj speeding --speed 3", "set dh 1 2 3 --yes", "set dh default now --yes",
    "set dh " + " ".join(["0"] * 23) + " 2000 --yes", "set dh " + " ".join(["0"] * 22) + " 400 0 --yes",
])
def test_bad_input_is_exit_2_and_nothing_is_sent(environ, args):
    _, err = run(environ, *args.split(), code=2)
    assert "lite6: error: " in err and sent_registers(err) == [], err


def test_a_recipe_cannot_change_the_dh_parameters(environ, tmp_path):
    path = tmp_path / "dh.yaml"
    path.write_text("setup:\n  dh: default\nsteps:\n  - wait: 0.1\n")
    _, err = run(environ, "recipe", "check", str(path), code=2)
    assert "'dh' is not a recipe setting" in err
