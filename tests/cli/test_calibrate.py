"""`lite6 calibrate`: the frames the SDK sends, capture on the simulator, bad input, --json."""

from __future__ import annotations

import json
import math
import re
import struct

import numpy as np
import pytest

from lite6cli import kinematics as kin
from lite6cli.cli.commands.calibrate import FRAME_POSES, TCP_POSES

from ..helpers import private_env
from ..inprocess import runner, sent_registers
from ..interop.sdk_frames import capture_one

TOOL, TIP = (12.0, -8.0, 70.0), (240.0, 30.0, 90.0)
TILTS = [(180, 0, 0), (160, 0, 10), (180, 20, -20), (170, -15, 30)]


@pytest.fixture
def run(tmp_path):
    return runner(private_env(tmp_path, sim_speed=200))


def _poses(option: str) -> list[list[float]]:
    return [[float(v) for v in text.split(",")] for text in re.findall(r"--pose (\S+)", option)]


def _wire(pose):
    return [*pose[:3], *map(math.radians, pose[3:])]


def _sent(stderr: str, register: int) -> bytes:
    frames = [bytes.fromhex(m) for m in re.findall(r"^-> ([0-9a-f ]+?)  ", stderr, re.M)]
    (frame,) = [f for f in frames if f[6] == register]
    return frame


def test_tcp_compute_sends_the_sdks_frame(run):
    code, _, err = run("--trace", "calibrate", "tcp", "compute", *TCP_POSES.split())
    assert code == 0, err
    frame = _sent(err, 111)
    theirs = capture_one(lambda c: c.cali_tcp_pose([_wire(p) for p in _poses(TCP_POSES)]), protocol=3)
    assert frame[2:] == theirs[2:]  # all but the transaction id


def test_user_frame_compute_sends_the_sdks_frames(run):
    code, _, err = run("--trace", "calibrate", "user-frame", "compute", *FRAME_POSES.split(), "--trust", "y")
    assert code == 0, err
    three = [_wire(p) for p in _poses(FRAME_POSES)]
    theirs = capture_one(lambda c: c.cali_user_orient(three, mode=0, trust_ind=1), protocol=3)
    assert _sent(err, 113)[2:] == theirs[2:]
    sent = _sent(err, 114)
    rpy = struct.unpack("<3f", sent[7:19])  # the orientation the controller answered (0, -0, 0)
    theirs = capture_one(lambda c: c.cali_user_pos(rpy, three[0][:3]), protocol=3)
    assert sent[2:] == theirs[2:]


def _teach(run, joints_of) -> None:
    for pose in joints_of:
        code, _, err = run("--radians", "move", "joint", *map(str, pose), "--speed", "1")
        assert code == 0, err
        code, out, err = run("calibrate", "tcp", "capture")
        assert code == 0 and "captured" in out, err


def test_capture_compute_apply_on_the_simulator(run):
    assert run("recover")[0] == 0
    flange = []
    for tilt in TILTS:
        R = kin.rpy_to_matrix(*map(math.radians, tilt))
        flange.append([*(np.asarray(TIP) - R @ TOOL), *map(math.radians, tilt)])
    joints = [kin.ik(p)[:6] for p in flange]
    _teach(run, joints)
    code, out, _ = run("--json", "calibrate", "tcp", "show")
    shown = json.loads(out)
    assert code == 0 and [p["role"] for p in shown["poses"]] == ["pose 1", "pose 2", "pose 3", "pose 4"]
    code, out, err = run("calibrate", "tcp", "capture")  # a fifth: refused, the file unchanged
    assert code == 2 and "4 poses are captured already" in err
    code, out, err = run("--json", "calibrate", "tcp", "compute", "--apply")
    assert code == 0, err
    data = json.loads(out)
    assert set(data) == {"offset", "point", "spread", "tcp_offset", "applied"}
    assert np.allclose(data["offset"], TOOL, atol=0.1) and np.allclose(data["point"], TIP, atol=0.1)
    assert data["spread"] < 0.1 and np.allclose(data["applied"][:3], TOOL, atol=0.1)
    code, out, _ = run("--json", "get", "tcp-offset")
    assert np.allclose(json.loads(out)["tcp_offset"][:3], TOOL, atol=0.1)
    for q in joints:  # the taught joint positions now all report the tool tip
        assert run("--radians", "move", "joint", *map(str, q), "--speed", "1")[0] == 0
        code, out, _ = run("--json", "get", "position")
        assert np.allclose(json.loads(out)["position"][:3], TIP, atol=0.1)
    code, out, _ = run("--json", "calibrate", "tcp", "clear")
    assert json.loads(out) == {"kind": "tcp", "cleared": 4}


def test_user_frame_applied_puts_the_origin_at_zero(run):
    assert run("recover")[0] == 0
    code, out, err = run("--json", "calibrate", "user-frame", "compute", *FRAME_POSES.split(), "--yes")
    assert code == 0, err
    data = json.loads(out)
    assert set(data) == {"world_offset", "units", "trust", "applied"} and data["units"] == ["mm", "deg"]
    assert np.allclose(data["world_offset"], [-300, 100, -50, 0, 0, 0], atol=1e-3)
    origin = _poses(FRAME_POSES)[0]
    assert run("move", "line", *map(str, [0, 0, 0, *origin[3:]]), "--speed", "200")[0] == 0
    code, out, _ = run("--json", "get", "position")
    assert np.allclose(json.loads(out)["position"][:3], [0, 0, 0], atol=0.1)
    code, out, _ = run("--json", "get", "world-offset")
    assert np.allclose(json.loads(out)["world_offset"][:3], [-300, 100, -50], atol=1e-3)


def test_tcp_orientation_human_and_json(run):
    code, out, err = run("calibrate", "tcp", "orientation", "180", "0", "90", "--flange", "180,0,45")
    assert code == 0 and "TCP orientation offset: 0, 0, -45 deg" in out and "not applied" in out, err
    code, out, _ = run("--json", "calibrate", "tcp", "orientation", "180", "0", "90", "--flange", "180,0,45")
    data = json.loads(out)
    assert set(data) == {"rpy", "unit", "flange", "tcp_offset", "applied"} and data["applied"] is None
    assert np.allclose(data["rpy"], [0, 0, -45], atol=1e-3) and data["flange"] == [180, 0, 45]


@pytest.mark.parametrize("args,message", [
    (["tcp", "compute", "--pose", "250,0,160,180,0,0"] * 1, "takes 4 poses"),
    (["tcp", "compute", *TCP_POSES.split()[:6]], "--pose has 3"),
    (["tcp", "compute", *TCP_POSES.split()[:6], "--pose", "250,0,160,nan,0,0"], "ROLL = 'nan' is not finite"),
    (["tcp", "compute", *TCP_POSES.split()[:6], "--pose", "250,0,inf,180,0,0"], "Z = 'inf' is not finite"),
    (["tcp", "compute", "--pose", "250,0,160,180,0"], "6 numbers"),
    (["tcp", "compute"], "the capture file has 0"),
    (["tcp", "compute", "--from", "missing.txt"], "no such file"),
    (["user-frame", "compute", *FRAME_POSES.split()[:4]], "takes 3 poses"),
    (["user-frame", "compute", *FRAME_POSES.split(), "--origin", "1,2"], "--origin: 3 numbers"),
    (["tcp", "orientation", "180", "0", "900"], "tool YAW = 900"),
    (["tcp", "orientation", "180", "0", "0", "--flange", "a,b,c"], "ROLL = 'a' is not a number"),
])
def test_bad_input_exits_2_and_sends_nothing(run, args, message):
    code, out, err = run("--trace", "calibrate", *args)
    assert code == 2 and message in err, (code, err)
    assert sent_registers(err) == []  # not even a connection's first frame


def test_a_poses_file_with_a_bad_line_names_it(run, tmp_path):
    path = tmp_path / "poses.txt"
    path.write_text("# units: deg\n" + "\n".join(TCP_POSES.replace("--pose ", "").split()[:3])
                    + "\n250 0 160 180 0\n")
    code, _, err = run("--trace", "calibrate", "tcp", "compute", "--from", str(path))
    assert code == 2 and f"{path}:5:" in err and sent_registers(err) == []
    path.write_text("# units: rad\n" + "\n".join(
        " ".join(map(str, _wire(p))) for p in _poses(TCP_POSES)) + "\n")
    code, out, err = run("--json", "calibrate", "tcp", "compute", "--from", str(path))
    assert code == 0 and np.allclose(json.loads(out)["offset"], [0, 0, 60], atol=0.1), err


def test_poses_alike_are_the_controllers_refusal_with_a_hint(run):
    code, _, err = run("calibrate", "tcp", "compute", *["--pose", "250,0,160,180,0,0"] * 4)
    assert code == 4 and "warning 12" in err and "tilted differently" in err


def test_a_warning_from_before_is_not_blamed_on_the_poses(run):
    """A warning an earlier command left standing is called one from before, not poses that do not
    determine the offset (these poses do)."""
    assert run("calibrate", "tcp", "compute", *["--pose", "250,0,160,180,0,0"] * 4)[0] == 4
    code, _, err = run("calibrate", "tcp", "compute", *TCP_POSES.split())
    assert code == 4 and "since before this command" in err, err
    assert "do not determine" not in err and "tilted differently" not in err, err
    assert run("warnings", "clear")[0] == 0
    assert run("calibrate", "tcp", "compute", *TCP_POSES.split())[0] == 0


def test_every_calibrate_command_shows_an_example():
    """Each subcommand's own --help has one (tests/cli/test_examples.py runs them)."""
    from lite6cli.cli.commands.calibrate import command

    from ..helpers import every_command

    for cmd in every_command(command):
        assert "Example" in (cmd.epilog or ""), cmd.name
