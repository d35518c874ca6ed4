"""`lite6 recipe plot` and `lite6 plot`: the picture's data are the rehearsal's, every format opens."""

from __future__ import annotations

import json
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from lite6cli.plot.draw import DIGEST_PREFIX, draw
from lite6cli.recipe.pathplot import TOLERANCE, scene
from lite6cli.recipe.simcheck import check
from lite6cli.recipe.validate import load_plan

from ..helpers import ROOT, private_env, run_lite6

CORNERS = [(250.0, -60.0), (350.0, -60.0), (350.0, 60.0), (250.0, 60.0)]
Z, RADIUS = 200.0, 20.0


def square(tmp_path: Path, radius: float | None = RADIUS, extra: str = "") -> Path:
    c = CORNERS
    steps = [f"  - move_line: {{to: {{pose: [{c[0][0]}, {c[0][1]}, {Z}, 180, 0, 0]}}}}"]
    for x, y in c[1:]:
        blend = f", radius: {radius}" if radius is not None else ""
        steps.append(f"  - move_line: {{to: {{pose: [{x}, {y}, {Z}, 180, 0, 0]}}{blend}}}")
    steps.append(f"  - move_line: {{to: {{pose: [{c[0][0]}, {c[0][1]}, {Z}, 180, 0, 0]}}}}")
    path = tmp_path / "square.yaml"
    path.write_text("version: 1\nname: square\nunits: {angles: deg}\ndefaults: {speed: 100, acc: 1000}\n"
                    "steps:\n" + "\n".join(steps) + "\n" + extra)
    return path


def _to_line(p, a, b) -> float:
    """Distance (mm) from point p to the line segment a-b."""
    p, a, b = (np.asarray(v, dtype=float)[:3] for v in (p, a, b))
    v = b - a
    t = 0.0 if not v.any() else min(1.0, max(0.0, float((p - a) @ v / (v @ v))))
    return float(np.linalg.norm(p - a - t * v))


def _to_path(p, segments) -> float:
    """Distance (mm) from p to the path drawn (the lines between each segment's points)."""
    return min(_to_line(p, a, b) for s in segments for a, b in zip(s.points, s.points[1:] or s.points))


def _near(pic, corner):
    return _to_path((*corner, Z), pic.segments)


def test_a_blended_square_cuts_each_corner_within_the_radius_and_never_through_it(tmp_path):
    plan = load_plan(str(square(tmp_path)))
    result = check(plan, trace=True)
    assert result.failure is None
    pic = scene(plan, result)
    for corner in CORNERS[1:]:  # the three blended corners
        d = _near(pic, corner)
        assert 1.0 < d < RADIUS, (corner, d)
    # the unblended corner where the square starts and ends is passed through
    assert _near(pic, CORNERS[0]) < 0.01
    # and the picture written is of these data: its digest is the scene's
    out = tmp_path / "square.svg"
    draw(pic, str(out))
    assert DIGEST_PREFIX + pic.digest() in out.read_text()


def test_without_a_radius_the_square_goes_through_every_corner(tmp_path):
    plan = load_plan(str(square(tmp_path, radius=None)))
    pic = scene(plan, check(plan, trace=True))
    assert all(_near(pic, c) < 0.01 for c in CORNERS)


@pytest.mark.parametrize("recipe", ["square", "recipes/pick_and_place.yaml", "recipes/draw_square_circle.yaml"])
def test_the_path_drawn_is_the_rehearsals_samples_within_the_tolerance(tmp_path, recipe):
    """Every point drawn is a sample of the rehearsal, and every sample lies within
    pathplot.TOLERANCE of the path drawn: only points a picture cannot show are left out."""
    plan = load_plan(str(square(tmp_path) if recipe == "square" else ROOT / recipe))
    result = check(plan, trace=True)
    pic = scene(plan, result)
    samples = np.asarray(result.trace.pose)[:, :3]
    drawn = np.asarray(pic.points())
    assert np.abs(drawn[:, None, :] - samples[None, :, :]).max(axis=2).min(axis=1).max() == 0.0
    assert len(drawn) < len(samples) / 5  # far fewer than the 250 Hz samples
    by_step = {s.step: s for s in pic.segments}
    for k in range(0, len(samples), 7):  # each sample against the stretch of its own step
        segment = by_step.get(result.trace.step[k])
        if segment is not None:
            assert _to_path(samples[k], [segment]) <= TOLERANCE + 1e-9


def _cli(args, tmp_path, **kw):
    return run_lite6(args, private_env(tmp_path), **kw)


def test_a_failing_step_is_drawn_red_with_its_file_and_line(tmp_path):
    recipe = square(tmp_path, extra="  - move_line: {to: {pose: [430, 0, 600, 180, 0, 0]}}\n")
    out = tmp_path / "fail.svg"
    r = _cli(["recipe", "plot", str(recipe), "-o", str(out)], tmp_path)
    assert r.returncode == 4, r.stderr
    assert "square.yaml:11" in r.stderr and "drawn in red" in r.stderr
    svg = out.read_text()
    assert "square.yaml:11" in svg  # the label beside the red mark
    plan = load_plan(str(recipe))
    pic = scene(plan, check(plan, trace=True))
    fails = [m for m in pic.markers if m.kind == "fail"]
    assert fails and "square.yaml:11" in fails[0].label
    assert any(m.at[2] == pytest.approx(600) for m in fails)  # the target it could not reach


@pytest.mark.parametrize("fmt", ["svg", "png", "pdf"])
def test_every_format_is_written_and_opens(tmp_path, fmt):
    out = tmp_path / f"path.{fmt}"
    r = _cli(["--json", "recipe", "plot", str(ROOT / "recipes/pick_and_place.yaml"), "-o", str(out)], tmp_path)
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    data = out.read_bytes()
    if fmt == "svg":
        root = ET.fromstring(data)
        assert root.tag.endswith("svg")
        assert DIGEST_PREFIX + doc["digest"] in data.decode()
    elif fmt == "png":
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
        width, height = struct.unpack(">II", data[16:24])
        assert (width, height) == (1400, 900)
    else:
        assert data.startswith(b"%PDF-") and data.rstrip().endswith(b"%%EOF")


def test_recipe_plot_sends_nothing(tmp_path):
    """A target nothing listens on: any connection would fail the command."""
    out = tmp_path / "p.png"
    r = _cli(["-r", "tcp://127.0.0.1:9", "recipe", "plot", str(ROOT / "recipes/pick_and_place.yaml"),
              "-o", str(out)], tmp_path)
    assert r.returncode == 0, r.stderr
    assert out.stat().st_size > 1000
    assert not (tmp_path / "state").exists()  # nor was the embedded simulator opened


def test_steps_and_joints(tmp_path):
    plan = load_plan(str(ROOT / "recipes/pick_and_place.yaml"))
    result = check(plan, trace=True)
    part = scene(plan, result, 2, 6)
    assert {s.step for s in part.segments} <= set(range(2, 7)) and part.segments
    whole = scene(plan, result, joints=True)
    assert len(whole.series) == 6 and whole.series[0].limits["j1"][0] == pytest.approx(-360)
    r = _cli(["recipe", "plot", str(ROOT / "recipes/pick_and_place.yaml"), "-o", str(tmp_path / "j.png"),
              "--joints", "--steps", "3-7"], tmp_path)
    assert r.returncode == 0, r.stderr
    r = _cli(["recipe", "plot", str(ROOT / "recipes/pick_and_place.yaml"), "-o", str(tmp_path / "j.png"),
              "--steps", "9-99"], tmp_path)
    assert r.returncode == 2 and "--steps 9-99" in r.stderr


def test_a_missing_matplotlib_names_the_extra(tmp_path):
    code = ("import sys; sys.modules['matplotlib'] = None; "
            f"sys.argv = ['lite6', 'recipe', 'plot', {str(ROOT / 'recipes/pick_and_place.yaml')!r}, "
            f"'-o', {str(tmp_path / 'x.svg')!r}]; from lite6cli.cli import main; main()")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT,
                       env=private_env(tmp_path), timeout=60)
    assert r.returncode == 1
    assert "needs matplotlib" in r.stderr and "pip install 'lite6cli[plot]'" in r.stderr
    assert not (tmp_path / "x.svg").exists()


def test_the_readme_picture_is_of_the_recipe_as_it_is_now():
    """docs/pick_and_place.svg keeps the digest of the path it drew: redraw it when the recipe
    changes (`lite6 recipe plot recipes/pick_and_place.yaml -o docs/pick_and_place.svg`)."""
    plan = load_plan(str(ROOT / "recipes/pick_and_place.yaml"))
    digest = scene(plan, check(plan, trace=True), display="recipes/pick_and_place.yaml").digest()
    svg = (ROOT / "docs" / "pick_and_place.svg").read_text()
    assert DIGEST_PREFIX + digest in svg
    assert "docs/pick_and_place.svg" in (ROOT / "README.md").read_text()


def test_plot_rehearses_with_the_inputs_check_takes(tmp_path):
    """--input sets the rehearsal's inputs for plot as for check: the other branch is drawn."""
    path = "recipes/control/until_input.yaml"
    plan = load_plan(str(ROOT / path))
    digests = {}
    for given in ((), ("--input", "controller.3=1")):
        r = _cli(["--json", "recipe", "plot", path, "-o", str(tmp_path / "p.svg"), *given], tmp_path, cwd=ROOT)
        assert r.returncode == 0, r.stderr
        digests[given] = json.loads(r.stdout)["digest"]
    assert digests[()] != digests[("--input", "controller.3=1")]
    expected = scene(plan, check(plan, inputs={("controller", 3): 1}, trace=True), display=path).digest()
    assert digests[("--input", "controller.3=1")] == expected


def test_plot_refuses_a_bad_input_before_drawing(tmp_path):
    out = tmp_path / "p.svg"
    r = _cli(["recipe", "plot", "recipes/control/until_input.yaml", "-o", str(out), "--input", "controller.99=1"],
             tmp_path, cwd=ROOT)
    assert r.returncode == 2 and "expected controller.N=0|1" in r.stderr, r.stderr
    assert not out.exists()
