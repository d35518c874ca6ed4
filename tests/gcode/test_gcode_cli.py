"""`lite6 gcode` end to end on `lite6 sim serve`: the vendor's examples, bad input, --via-port."""

from __future__ import annotations

import json
import math

import pytest

from ..helpers import ROOT, private_env, run_lite6, serving
from ..inprocess import sent_registers

# the examples of the vendor's G-code reference (UFACTORY Gcode, "G command" and "M command")
VENDOR_G = """\
G0 X300 Y100 Z200 A180 B0 C0        ;move to [300,100,200,180,0,0]
G4 P5                               ;sleep 5s
G1 X300 Y100 Z350 A180 B0 C0 F30000 ;move to [300,100,200,180,0,0], speed=500mm/s
G21                                 ;set the unit as mm
G0 X300                             ;move to X=300mm
G20                                 ;set the unit as inches
G0 X10                              ;move to X=10inches(254mm)
G21                                 ;set the unit as mm
G90                                 ;use absolute coordinate
G0 X300                             ;move to X=300mm
G91                                 ;use relative coordinate
G0 X10                              ;move forward 10mm
G90                                 ;use absolute coordinate
"""
VENDOR_M = """\
M62 P1            ;set CO1 to high level, wait=True
M64 P15           ;set DO7 to high level, wait=False
M67 E0 Q10        ;set AO0 to 10V, wait=True
M68 E1 Q2         ;set AO1 to 2V, wait=False
"""
MOVES = frozenset((21, 23, 26, 27, 134, 135, 136, 127, 11, 12, 13))  # moves, sleep, IO, enable, state, mode


@pytest.fixture(scope="module")
def sim():
    with serving(50) as thread:
        yield thread


@pytest.fixture
def lite6(sim, tmp_path):
    env = private_env(tmp_path)

    def run(*args: str, input: str | None = None):
        return run_lite6(["-r", sim.target, *args], env, input=input)

    return run


def pose_of(lite6) -> list[float]:
    out = lite6("--json", "get", "position")
    return json.loads(out.stdout)["position"]


def same_pose(a, b, tol=0.05) -> bool:
    angle = all(abs((x - y + 180) % 360 - 180) < tol for x, y in zip(a[3:], b[3:]))
    return angle and all(abs(x - y) < tol for x, y in zip(a[:3], b[:3]))


@pytest.mark.parametrize("via_port", [False, True])
def test_the_vendor_g_example_ends_where_the_docs_say(lite6, via_port):
    args = ["--json", "gcode", "-"] + (["--via-port"] if via_port else [])
    out = lite6(*args, input=VENDOR_G)
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["ok"] and data["lines"] == 13 and data["moves"] == 7 and data["via_port"] is via_port
    assert same_pose(data["pose"], [310, 100, 350, 180, 0, 0]), data  # 300 + 10 mm after the G91 G0 X10
    assert same_pose(pose_of(lite6), [310, 100, 350, 180, 0, 0])


@pytest.mark.parametrize("via_port", [False, True])
def test_the_vendor_m_example_sets_the_outputs(lite6, via_port):
    lite6("gpio", "controller", "set", "1", "0")
    out = lite6("gcode", "-", *(["--via-port"] if via_port else []), input=VENDOR_M)
    assert out.returncode == 0, out.stderr
    io = json.loads(lite6("--json", "gpio", "controller", "get").stdout)
    assert io["outputs"][1] == 1 and io["outputs"][15] == 1
    assert io["analog_out_volts"] == pytest.approx([10.0, 2.0], abs=0.01)


def test_bad_input_is_every_problem_with_line_and_column_and_nothing_moves(lite6):
    before = pose_of(lite6)
    program = "G0 X250 Y0 Z200\nG1 X260 S4\nG2 X250 Y0 I300 F600\nG0 X900\nM116 P2 Q10\n"
    out = lite6("--trace", "gcode", "-", input=program)
    assert out.returncode == 2, out.stderr
    for where in ("<stdin>:2:9: unsupported word S4", "<stdin>:3:1: the arc", "<stdin>:4:4: the target",
                  "<stdin>:5:6: M116 P2"):
        assert where in out.stderr, out.stderr
    assert "nothing was sent" in out.stderr
    assert not MOVES & set(sent_registers(out.stderr))  # only reads: the version and the pose
    assert same_pose(pose_of(lite6), before)


def test_bad_input_as_json_lists_every_problem(lite6):
    out = lite6("--json", "gcode", "-", input="G1 X1 Q2\nG7\n")
    assert out.returncode == 2
    err = json.loads(out.stdout)["error"]
    assert err["kind"] == "bad-input"
    assert [(d["line"], d["column"]) for d in err["details"]] == [(1, 7), (2, 1)]


def test_check_validates_from_the_arms_pose_and_moves_nothing(lite6):
    before = pose_of(lite6)
    out = lite6("--json", "gcode", str(ROOT / "recipes" / "gcode" / "square.ngc"), "--check")
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    assert doc.pop("simulated") > 1  # the rehearsal's duration (tests/gcode/test_gcode_check.py)
    assert doc == {"file": str(ROOT / "recipes" / "gcode" / "square.ngc"), "lines": 8,
                   "moves": 5, "actions": 6, "ok": True, "checked": True}
    assert same_pose(pose_of(lite6), before)


@pytest.mark.parametrize("name", ["square.ngc", "circle.ngc"])
def test_the_example_programs_run(lite6, name):
    out = lite6("gcode", str(ROOT / "recipes" / "gcode" / name))
    assert out.returncode == 0, out.stderr
    assert "done in" in out.stdout


def test_via_port_needs_a_tcp_target(tmp_path):
    out = run_lite6(["-r", "sim", "gcode", "-", "--via-port"], private_env(tmp_path, sim_speed=50),
                    input="G0 X250 Y0 Z200\n")
    assert out.returncode == 2 and "tcp://" in out.stderr


def test_a_controller_error_stops_the_program_at_its_line(lite6):
    lite6("recover")
    # reachable box, but J5 cannot point the tool straight up from below: no IK along the way
    out = lite6("gcode", "-", input="G0 X250 Y0 Z200 A180 B0 C0\nG0 A0 B0 C0\n")
    assert out.returncode == 4, out.stderr
    assert "<stdin>:2 (G0 A0 B0 C0)" in out.stderr and "the arm is stopped" in out.stderr
    lite6("recover")


def test_dry_run_shows_the_frames(tmp_path):
    out = run_lite6(["--dry-run", "gcode", "-"], private_env(tmp_path), input="G0 X250 Y0 Z200\nM64 P2\n")
    assert out.returncode == 0, out.stderr
    regs = sent_registers(out.stderr)
    assert 21 in regs and 134 in regs
    assert math.isfinite(len(regs))


def test_every_help_example_runs(sim, tmp_path):
    import shlex
    import subprocess
    import sys

    from lite6cli.cli.commands.gcode import command

    examples = [line.split("#")[0].strip() for line in command.epilog.splitlines() if "lite6 " in line]
    assert len(examples) == 4
    env = {**private_env(tmp_path), "LITE6_ROBOT": sim.target}
    lite6 = f"{shlex.quote(sys.executable)} -m lite6cli"
    for example in examples:
        example = example.replace("tcp://127.0.0.1:2602", sim.target).replace("lite6 ", lite6 + " ")
        out = subprocess.run(example, shell=True, capture_output=True, text=True, env=env, cwd=ROOT, timeout=60)
        assert out.returncode == 0, (example, out.stderr)
