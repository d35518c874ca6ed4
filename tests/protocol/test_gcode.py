"""The G-code language shared by `lite6 gcode` and the simulator's port (docs/PROTOCOL.md §16)."""

from __future__ import annotations

import math

import pytest

from lite6cli.protocol import gcode as G
from lite6cli.protocol.frame import encode_request

START = [200.0, 0.0, 200.0, 180.0, 0.0, 0.0]


def run(program: str, start=START):
    it = G.Interpreter(start)
    actions, problems = [], []
    for n, line in enumerate(program.splitlines(), 1):
        a, p = it.run(line, n)
        actions += a
        problems += p
    return it, actions, problems


def test_clean_is_what_the_port_is_sent():
    assert G.clean("g1 x300 (to the left) y 100 ; done") == "G1X300Y100"


def test_words_have_their_columns_and_comments_are_dropped():
    words, problems = G.lex("N10 G1 X 300 (comment) Y-2.5 ;rest", 4)
    assert problems == []
    assert words == [("N", 10.0, 1), ("G", 1.0, 5), ("X", 300.0, 8), ("Y", -2.5, 24)]
    assert G.lex("%", 1) == ([], [])


def test_units_and_distance_modes():
    it, actions, problems = run("G0 X300 Y100 Z200\nG20\nG0 X10\nG21 G91\nG0 X10 Z-5\nG90 G1 Y0 F600")
    assert problems == []
    poses = [a.values["pose"][:3] for a in actions]
    assert poses == [[300, 100, 200], [254.0, 100, 200], [264.0, 100, 195], [264.0, 0, 195]]
    assert [a.values["speed"] for a in actions] == [240.0, 240.0, 240.0, 10.0]


def test_motion_mode_is_modal_and_f_is_mm_per_minute():
    _, actions, _ = run("G1 X210 F1200\nX220\nY5")
    assert [a.values["pose"][:2] for a in actions] == [[210, 0], [220, 0], [220, 5]]
    assert {a.values["speed"] for a in actions} == {20.0}


def _arc_geometry(action):
    v = action.values
    c = v["center"]
    return [round(math.dist(p[:3], c), 6) for p in (v["start"], v["via"], v["end"])]


@pytest.mark.parametrize("code, r", [("G3", 10), ("G2", 10), ("G3", -10)])
def test_arc_by_radius_puts_the_centre_on_the_right_side(code, r):
    # from (200, 0) to (210, 10) with R10: centre (200, 10) or (210, 0)
    _, actions, problems = run(f"{code} X210 Y10 R{r} F600")
    assert problems == []
    v = actions[0].values
    expected = {("G3", 10): (200, 10), ("G2", 10): (210, 0), ("G3", -10): (210, 0)}[(code, r)]
    assert v["center"][:2] == pytest.approx(expected)
    short = r > 0
    assert v["percent"] == pytest.approx(25.0 if short else 75.0)
    assert _arc_geometry(actions[0]) == [10.0, 10.0, 10.0]


def test_a_clockwise_arc_goes_clockwise():
    _, actions, _ = run("G2 X220 Y0 I10 J0 F600")  # half circle over the top (+Y) when clockwise
    v = actions[0].values
    assert v["via"][:2] == pytest.approx([210, 10]) and v["percent"] == pytest.approx(50)
    _, actions, _ = run("G3 X220 Y0 I10 J0 F600")
    assert actions[0].values["via"][:2] == pytest.approx([210, -10])


def test_full_circles_with_turns_and_absolute_centres():
    _, actions, problems = run("G90.1\nG2 X200 Y0 I210 J0 P3 F600")
    assert problems == []
    v = actions[0].values
    assert v["center"][:2] == pytest.approx([210, 0]) and v["percent"] == pytest.approx(300)
    assert _arc_geometry(actions[0]) == [10.0, 10.0, 10.0]


@pytest.mark.parametrize("plane, words, center, percent", [
    # G18 is the ZX plane: counter-clockwise about +Y turns Z towards X, so -Z to +X is 3/4 of a turn
    ("G18", "X210 Z210 I0 K10", [200, 0, 210], 75),
    ("G19", "Y10 Z210 J0 K10", [200, 0, 210], 25),  # YZ: about +X, Y towards Z
])
def test_arcs_in_the_other_planes(plane, words, center, percent):
    _, actions, problems = run(f"{plane} G3 {words} F600")
    assert problems == []
    assert actions[0].values["center"] == pytest.approx(center)
    assert actions[0].values["percent"] == pytest.approx(percent)


@pytest.mark.parametrize("line, col, text", [
    ("G1 X10 S3", 8, "unsupported word S3"),
    ("G7", 1, "unsupported G code G7"),
    ("G0 G1 X1", 4, "both set the motion mode"),
    ("M3", 1, "unsupported code M3"),
    ("M62 P20", 5, "P20"),
    ("M67 E0 Q12", 8, "0-10 V"),
    ("M116 P1 Q0", 6, "not an end effector of a Lite 6"),
    ("M115 P3 Q1", 6, "TO0 and TO1"),
    ("G1 X1 F0", 7, "above 0"),
    ("G4", 1, "G4 needs P"),
    ("G2 X210 Y0 F600", 1, "needs R"),
    ("G2 X210 Y0 I1 F600", 1, "not on the arc"),
    ("G2 X210 Z5 R10 F600", 9, "helical"),
    ("G2 X210 Y10 R10 A90", 17, "keeps its orientation"),
    ("G1 X1 X2", 7, "appears twice"),
    ("X5", 1, "no motion mode"),
    ("G1 X1 Q3", 7, "has no meaning"),
    ("G1 X1 (", 7, "not closed"),
    ("G1 X", 4, "needs a number"),
])
def test_problems_name_line_and_column(line, col, text):
    _, actions, problems = run("\n" + line)
    assert actions == []
    assert problems and problems[0].line == 2 and problems[0].col == col, problems
    assert text in problems[0].message


def test_a_refused_line_changes_no_mode():
    it, _, problems = run("G20 G1 X1 S2")
    assert problems and it.scale == 1.0 and it.motion is None


def test_io_codes_become_the_registers_the_sdk_sends():
    _, actions, problems = run("M62 P1\nM65 P15\nM67 E0 Q10\nE68 E1 Q2\nM115 P1 Q11\nM116 P11 Q1\nM116 P12 Q10")
    assert problems == []
    reqs = [r for a in actions for r in G.requests(a, 2000.0)]
    # SDK: set_cgpio_digital(1, 1) -> word 0x0202 sync; set_cgpio_digital(15, 0, sync=False) -> 0x8000 in word 2
    assert reqs[0] == ("cgpio_set_digit", {"word_0_7": 0x0202, "sync": 1})
    assert reqs[1] == ("cgpio_set_digit", {"word_0_7": 0, "word_8_15": 0x8000, "sync": 0})
    assert reqs[2] == ("cgpio_set_analog1", {"raw": 4095, "sync": 1})
    assert reqs[3] == ("cgpio_set_analog2", {"raw": round(2 / 10 * 4095), "sync": 0})
    assert reqs[4][1]["value"] == float(0x0202) and reqs[4][1]["sync"] == 0
    # open_lite6_gripper: TO0 high, TO1 low (sync); the vacuum "Q10" is off at once: TO0 low, TO1 high
    assert [r[1]["value"] for r in reqs[5:7]] == [float(0x0101), float(0x0200)]
    assert [r[1]["value"] for r in reqs[7:9]] == [float(0x0100), float(0x0202)]
    for register, params in reqs:
        encode_request(register, params, tid=1)  # every request is a valid frame


def test_control_codes():
    _, actions, problems = run("M100 P1\nM100 P0 Q3\nM101\nM102\nM103 P0\nM104 P4\nG4 P1.5\nM30\nG0 X1")
    assert problems == []
    reqs = [r for a in actions for r in G.requests(a, 2000.0)]
    assert reqs == [("motion_en", {"servo_id": 8, "enable": 1}), ("motion_en", {"servo_id": 3, "enable": 0}),
                    ("clean_err", {}), ("clean_war", {}), ("set_mode", {"mode": 0, "detection": 0}),
                    ("set_state", {"state": 4}), ("sleep_instt", {"seconds": 1.5}),
                    ("move_line", reqs[-1][1])]
    assert [a.kind for a in actions][-2:] == ["end", "line"]  # the interpreter reads on; callers stop


def test_old_firmware_has_no_sync_byte():
    _, actions, _ = run("M64 P2")
    assert G.requests(actions[0], 2000.0, sync_field=False) == [("cgpio_set_digit", {"word_0_7": 0x0404})]
