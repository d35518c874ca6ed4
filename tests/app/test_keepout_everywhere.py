"""One keep-out check for every front end (app/scene.py's guard on every motion request): the same
verdict from `move`, the shell, `run`, `recipe check` and `gcode`, and nothing sent when it refuses."""

from __future__ import annotations

import json

import pytest

from tests.helpers import ROOT, private_env, run_lite6, serving

SCENE = """\
margin: 10
objects:
  table:   {box: {center: [0, 0, -20], size: [1200, 1200, 40]}}
  post:    {cylinder: {center: [250, 250, 0], radius: 40, height: 600}}
  fixture: {box: {center: [300, -150, 50], size: [80, 80, 100], yaw: 30}, allow: tool}
"""
START = ["move", "line", "250", "0", "200", "180", "0", "0", "--speed", "200"]


@pytest.fixture(scope="module")
def sim():
    with serving(50) as thread:
        yield thread


@pytest.fixture
def lite6(sim, tmp_path):
    scene = tmp_path / "cell.yaml"
    scene.write_text(SCENE)
    no_post = tmp_path / "no_post.yaml"
    no_post.write_text("\n".join(line for line in SCENE.splitlines() if "post" not in line) + "\n")
    env = private_env(tmp_path)

    def run(*args: str, scene_file=scene, input: str | None = None):
        extra = {"LITE6_SCENE": str(scene_file)} if scene_file else {}
        return run_lite6(["-r", sim.target, *args], {**env, **extra}, input=input, cwd=tmp_path)

    run.no_post = no_post
    assert run("recover", scene_file=None).returncode == 0
    assert run(*START, scene_file=None).returncode == 0
    return run


def pose(lite6) -> list[float]:
    return json.loads(lite6("--json", "get", "position", scene_file=None).stdout)["position"]


def joints(lite6) -> list[float]:
    return json.loads(lite6("--json", "get", "joints", scene_file=None).stdout)["joints"]


def refused(out, obstacle: str) -> None:
    assert out.returncode == 2, (out.stdout, out.stderr)
    assert f"would hit '{obstacle}'" in out.stderr, out.stderr


def test_a_joint_move_sweeping_the_post_is_refused_and_allowed_without_it(lite6):
    assert lite6("move", "joint", "-30", "20", "60", "0", "40", "0", scene_file=None).returncode == 0
    before = joints(lite6)
    out = lite6("--trace", "move", "joint", "90", "20", "60", "0", "40", "0")
    refused(out, "post")
    assert "the forearm" in out.stderr and "nothing was sent" in out.stderr
    assert joints(lite6) == before  # the arm never moved
    ok = lite6("move", "joint", "90", "20", "60", "0", "40", "0", scene_file=lite6.no_post)
    assert ok.returncode == 0, ok.stderr


def test_a_line_grazing_the_table_is_refused_and_a_pick_into_the_fixture_allowed(lite6):
    refused(lite6("move", "line", "300", "0", "45", "180", "0", "0"), "table")
    assert abs(pose(lite6)[2] - 200) < 0.01
    # a 120 mm tool reaches 60 mm into the fixture (top at 100 mm): the tool may enter it
    assert lite6("set", "tcp-offset", "0", "0", "120", "0", "0", "0", scene_file=None).returncode == 0
    try:
        assert lite6("move", "line", "300", "-150", "160", "180", "0", "0").returncode == 0
        out = lite6("move", "line", "300", "-150", "40", "180", "0", "0")
        assert out.returncode == 0, out.stderr
    finally:
        lite6("set", "tcp-offset", "0", "0", "0", "0", "0", "0", scene_file=None)


def test_an_arc_is_checked_along_its_extent(lite6):
    # both ends clear of the post, the arc between them through it
    assert lite6("move", "line", "250", "50", "300", "180", "0", "0", scene_file=None).returncode == 0
    out = lite6("move", "arc", "300", "250", "300", "180", "0", "0", "50", "350", "300", "180", "0", "0")
    refused(out, "post")


def test_a_circle_is_checked_along_its_extent_past_its_points(lite6):
    # the circle through the start (250, 50), (350, 150) and (336.6, 200), centre (250, 150), radius
    # 100: its points and the part up to 30 % are clear of the post at (250, 250); the full circle
    # passes through it (at 90 degrees, beyond both given points)
    assert lite6("move", "line", "250", "50", "300", "180", "0", "0", scene_file=None).returncode == 0
    circle = ["move", "circle", "350", "150", "300", "180", "0", "0", "336.603", "200", "300", "180", "0", "0"]
    refused(lite6(*circle, "--percent", "100"), "post")
    assert abs(pose(lite6)[1] - 50) < 0.01  # nothing was sent
    out = lite6(*circle, "--percent", "30")
    assert out.returncode == 0, out.stderr


@pytest.mark.parametrize("move", [
    ["move", "line", "0", "0", "-155", "0", "0", "0", "--relative"],  # 155 mm down from (250, 0, 200)
    ["move", "line", "0", "0", "155", "0", "0", "0", "--tool"],  # the tool's z points down (roll 180)
    ["move", "line", "250", "0", "45", "3.1416", "0", "0", "--axis-angle", "--radians"],
])
def test_relative_tool_frame_and_axis_angle_targets_are_checked_where_they_go(lite6, move):
    refused(lite6(*move), "table")
    assert abs(pose(lite6)[2] - 200) < 0.01  # nothing was sent


def test_every_front_end_gives_the_same_verdict(lite6, tmp_path):
    line = "move line 300 0 45 180 0 0"
    refused(lite6(*line.split()), "table")
    shell = lite6("shell", input=line + "\n")
    assert shell.returncode != 0 and "would hit 'table'" in shell.stderr, shell.stderr
    recipe = tmp_path / "graze.yaml"
    recipe.write_text("version: 1\nname: graze\nunits: {angles: deg}\n"
                      "steps:\n  - move_line: {to: {pose: [300, 0, 45, 180, 0, 0]}, speed: 100}\n")
    refused(lite6("run", str(recipe)), "table")
    check = lite6("recipe", "check", str(recipe))
    refused(check, "table")
    assert "step 1 of 1" in check.stderr
    gcode = lite6("gcode", "-", input="G90\nG1 X300 Y0 Z45 F6000\n")
    assert gcode.returncode != 0 and "would hit 'table'" in gcode.stderr, gcode.stderr
    assert abs(pose(lite6)[2] - 200) < 0.01  # none of them moved the arm


def test_a_read_never_reads_the_scene(lite6, tmp_path):
    broken = tmp_path / "broken.yaml"
    broken.write_text("objects: [1, 2\n")
    assert lite6("status", scene_file=broken).returncode == 0
    out = lite6("move", "joint", "0", "0", "0", "0", "0", "0", scene_file=broken)
    assert out.returncode == 2 and f"{broken}:" in out.stderr


def test_the_scene_of_the_cell_example_is_valid():
    out = run_lite6(["scene", "show", str(ROOT / "recipes" / "data" / "cell_scene.yaml")], private_env())
    assert out.returncode == 0, out.stderr


def test_a_recipe_brings_its_own_scene_inline_or_as_a_file(lite6, tmp_path):
    inline = tmp_path / "inline.yaml"
    inline.write_text("version: 1\nname: own scene\nunits: {angles: deg}\n"
                      "scene:\n  margin: 5\n  objects:\n    box: {box: {center: [300, 0, 100], size: [60, 60, 60]}}\n"
                      "steps:\n  - move_line: {to: {pose: [300, 0, 200, 180, 0, 0]}}\n"
                      "  - move_line: {to: {pose: [300, 0, 120, 180, 0, 0]}}\n")
    before = pose(lite6)
    out = lite6("run", str(inline), scene_file=None)  # no scene in force: the recipe's own
    refused(out, "box")
    assert "step 2 of 2" in out.stderr
    assert pose(lite6) == before  # refused before the first step moved the arm
    as_file = tmp_path / "as_file.yaml"
    as_file.write_text(inline.read_text().replace(
        "scene:\n  margin: 5\n  objects:\n    box: {box: {center: [300, 0, 100], size: [60, 60, 60]}}\n",
        "scene: own.scene.yaml\n"))
    (tmp_path / "own.scene.yaml").write_text("objects:\n  box: {box: {center: [300, 0, 100], size: [60, 60, 60]}}\n")
    refused(lite6("recipe", "check", str(as_file), scene_file=None), "box")
    # and beside the cell's: both scenes count
    check = lite6("recipe", "check", str(as_file))
    refused(check, "box")


def test_a_mistake_in_a_recipes_scene_is_named_with_line_and_column(lite6, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("version: 1\nname: bad scene\n"
                   "scene:\n  objects:\n    box: {box: {center: [300, 0], size: [60, 60, 60]}}\n"
                   "steps:\n  - move_line: {to: {pose: [300, 0, 200, 180, 0, 0]}}\n")
    out = lite6("--trace", "run", str(bad), scene_file=None)
    assert out.returncode == 2
    assert "bad.yaml:5:25: scene: objects.box.box.center: expected three numbers" in out.stderr, out.stderr
    assert "->" not in out.stderr


def test_gcode_check_and_the_python_api_give_the_verdict_too(lite6, sim, tmp_path, monkeypatch):
    check = lite6("gcode", "--check", "-", input="G90\nG1 X300 Y0 Z45 F6000\n")
    refused(check, "table")
    assert "<stdin>:2" in check.stderr
    import lite6cli as lite6api

    scene = tmp_path / "cell.yaml"
    monkeypatch.setenv("LITE6_SCENE", str(scene))
    with lite6api.connect(sim.target) as arm:
        before = arm.pose
        with pytest.raises(lite6api.UsageError, match="would hit 'table'"):
            arm.move_line(lite6api.Pose(300, 0, 45, 180, 0, 0), speed=100)
        assert arm.pose.distance(before) < 0.01
