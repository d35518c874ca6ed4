"""The keep-out scene in pictures: `recipe plot` draws the objects and marks contacts in red at
the link's nearest point; `lite6 scene plot` draws the scene with the arm's capsules."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from lite6cli.plot.draw import figure
from lite6cli.recipe.pathplot import scene as plan_scene
from lite6cli.recipe.simcheck import check
from lite6cli.recipe.validate import load_plan

from ..helpers import ROOT, private_env
from ..inprocess import runner

CELL = str(ROOT / "recipes" / "data" / "cell_scene.yaml")
SCENE = """\
scene:
  margin: 10
  objects:
    table:   {box: {center: [0, 0, -20], size: [1200, 1200, 40]}}
    post:    {cylinder: {center: [250, 250, 0], radius: 40, height: 600}}
    fixture: {box: {center: [300, -150, 50], size: [80, 80, 100], yaw: 30}, allow: tool}
"""
STEPS = """\
steps:
  - move_line: {to: {pose: [250, 0, 200, 180, 0, 0]}}
  - move_joint: {to: {joints: [-30, 20, 60, 0, 40, 0]}}
  - move_joint: {to: {joints: [90, 20, 60, 0, 40, 0]}}
"""
HEAD = "version: 1\nname: sweep\nunits: {angles: deg}\ndefaults: {speed: 100, acc: 1000}\n"


def sweep(tmp_path: Path, scene: bool = True) -> Path:
    """A joint move whose forearm sweeps through the post (step 3, line 14 with the scene)."""
    path = tmp_path / "sweep.yaml"
    path.write_text(HEAD + (SCENE if scene else "") + STEPS)
    return path


def _axes(fig, title: str):
    return next(ax for ax in fig.axes if ax.get_title() == title)


def _patch(ax, gid: str):
    return next(p for p in ax.patches if p.get_gid() == gid)


def test_recipe_plot_marks_the_contact_red_at_the_links_nearest_point_in_every_view(tmp_path):
    plan = load_plan(str(sweep(tmp_path)))
    result = check(plan, trace=True, scene=plan.scene)
    assert [(i, c.link, c.obstacle) for i, c in result.contacts] == [(2, "forearm", "post")]
    contact = result.contacts[0][1]
    pic = plan_scene(plan, result, keepout=plan.scene)
    fig, plt = figure(pic)
    try:
        for title, (i, j) in (("top (x-y)", (0, 1)), ("front (x-z)", (0, 2)), ("side (y-z)", (1, 2))):
            ax = _axes(fig, title)
            marks = [ln for ln in ax.lines if ln.get_gid() == "lite6-contact"]
            assert len(marks) == 1
            assert marks[0].get_color() == "red"
            assert np.allclose(marks[0].get_xydata()[0], (contact.point[i], contact.point[j]), atol=1e-6)
            label = next(t for t in ax.texts if t.get_text().startswith("forearm / post"))
            assert label.get_text() == "forearm / post, step 3 (sweep.yaml:14)"
            assert label.get_color() == "red"
        # the post in the top view: the hull of its mesh, a circle of 40 mm about (250, 250)
        post = _patch(_axes(fig, "top (x-y)"), "lite6-solid:post").get_xy()
        radii = np.hypot(post[:, 0] - 250, post[:, 1] - 250)
        assert np.allclose(radii, 40, atol=1e-3)
        # in the front view a rectangle 80 wide, from the table top to 600 mm
        front = _patch(_axes(fig, "front (x-z)"), "lite6-solid:post").get_xy()
        assert np.allclose([front[:, 0].min(), front[:, 0].max(), front[:, 1].min(), front[:, 1].max()],
                           [210, 290, 0, 600], atol=1e-3)
        # the fixture, turned 30 degrees, is a turned square seen from above, and green (the tool may enter)
        fixture = _patch(_axes(fig, "top (x-y)"), "lite6-solid:fixture")
        corners = fixture.get_xy()[:-1]
        assert len(corners) == 4
        assert np.allclose(sorted(np.hypot(corners[:, 0] - 300, corners[:, 1] + 150)), [40 * 2 ** 0.5] * 4)
        assert fixture.get_facecolor()[:3] != _patch(_axes(fig, "top (x-y)"), "lite6-solid:post").get_facecolor()[:3]
        assert "red" in fig.texts[0].get_color() or fig.texts[0].get_color() == "red"
    finally:
        plt.close(fig)


def test_without_a_scene_the_picture_has_no_solids_and_no_contact(tmp_path):
    plan = load_plan(str(sweep(tmp_path, scene=False)))
    result = check(plan, trace=True)
    pic = plan_scene(plan, result)
    assert not pic.solids and not [m for m in pic.markers if m.kind == "contact"]


def test_the_command_draws_the_scene_says_the_contact_and_exits_2(tmp_path):
    recipe = sweep(tmp_path)
    out = tmp_path / "sweep.svg"
    run = runner(private_env(tmp_path))
    code, stdout, err = run("recipe", "plot", str(recipe), "-o", str(out))
    assert code == 2, err
    assert "step 3 of 3" in err and "the forearm would hit 'post'" in err and f"drawn in red in {out}" in err
    svg = out.read_text()
    for gid in ("lite6-solid:post", "lite6-solid:table", "lite6-solid:fixture", "lite6-contact"):
        assert f'id="{gid}' in svg, gid
    assert "forearm / post, step 3 (sweep.yaml:14)" in svg
    assert os.stat(out).st_mode & 0o777 == 0o600  # a file written for the user


def test_a_clear_recipe_draws_the_scene_and_exits_0(tmp_path):
    path = tmp_path / "clear.yaml"
    path.write_text(HEAD + SCENE + "steps:\n  - move_line: {to: {pose: [250, 0, 200, 180, 0, 0]}}\n")
    out = tmp_path / "clear.svg"
    code, stdout, err = runner(private_env(tmp_path))("--json", "recipe", "plot", str(path), "-o", str(out))
    assert code == 0, err
    doc = json.loads(stdout)
    assert "contacts" not in doc
    svg = out.read_text()
    assert 'id="lite6-solid:table' in svg and 'id="lite6-contact' not in svg


def test_scene_plot_draws_the_arm_and_names_what_it_touches(tmp_path):
    out = tmp_path / "cell.svg"
    run = runner(private_env(tmp_path))
    code, stdout, err = run("--json", "scene", "plot", CELL, "--joints", "45", "60", "120", "0", "0", "0",
                            "-o", str(out))
    assert code == 1, err  # as `scene check`: the arm touches something
    doc = json.loads(stdout)
    assert [(c["link"], c["object"]) for c in doc["contacts"]] == [("forearm", "post")]
    svg = out.read_text()
    for gid in ("lite6-arm:base", "lite6-arm:forearm", "lite6-solid:lamp", "lite6-contact"):
        assert f'id="{gid}' in svg, gid
    assert ">forearm / post<" in svg
    assert os.stat(out).st_mode & 0o777 == 0o600
    code, stdout, err = run("--json", "scene", "plot", CELL, "-o", str(tmp_path / "zero.png"))
    assert code == 0 and json.loads(stdout)["clear"] is True


def test_scene_plot_draws_each_capsule_where_the_check_has_it():
    from lite6cli.kinematics import keepout, solids
    from lite6cli.plot.keepout import standing

    scene = keepout.parse({"objects": {"post": {"cylinder": {"center": [250, 250, 0], "radius": 40,
                                                              "height": 600}}}})
    q = np.radians([45, 60, 120, 0, 0, 0])
    pic = standing(scene, q, None, [], "test")
    seg = solids.segments(q[None, :])[0]
    fig, plt = figure(pic)
    try:
        top = _axes(fig, "top (x-y)")
        for rod, (a, b) in zip(pic.arm, seg):
            xy = _patch(top, f"lite6-arm:{rod.name}").get_xy()
            # the outline is the hull of the discs about both ends: no point of it is farther
            # than the radius from the segment, and the ends' far sides are on it
            d = [_to_segment(p, a[:2], b[:2]) for p in xy[:-1]]
            assert max(d) == pytest.approx(rod.radius, abs=1e-6)
    finally:
        plt.close(fig)
    assert [r.name for r in pic.arm] == ["base", "upper arm", "elbow", "forearm", "wrist"]  # no tool: no TCP offset


def _to_segment(p, a, b) -> float:
    p, a, b = (np.asarray(v, dtype=float) for v in (p, a, b))
    v = b - a
    t = 0.0 if not v.any() else min(1.0, max(0.0, float((p - a) @ v / (v @ v))))
    return float(np.linalg.norm(p - a - t * v))


def test_scene_plot_refuses_bad_joints_before_connecting(tmp_path):
    code, _, err = runner(private_env(tmp_path))("--trace", "scene", "plot", CELL, "--joints", "0", "0", "0",
                                                 "0", "0", "999", "-o", str(tmp_path / "x.svg"))
    assert code == 2 and "->" not in err
    assert not (tmp_path / "x.svg").exists()


def test_the_readme_keepout_picture_is_of_the_sweep_and_the_cell_as_they_are_now(tmp_path):
    """docs/keepout_plot.png keeps the digest of what it drew (the path, the solids, the contact):
    `python docs/pictures.py` redraws it when the recipe, the cell or the drawing changes."""
    import importlib.util

    from lite6cli.app.scene import load
    from lite6cli.plot.draw import DIGEST_PREFIX

    spec = importlib.util.spec_from_file_location("pictures", ROOT / "docs" / "pictures.py")
    pictures = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(pictures)
    (tmp_path / "sweep.yaml").write_text(pictures.SWEEP)
    plan = load_plan(str(tmp_path / "sweep.yaml"))
    cell = load(CELL)
    result = check(plan, trace=True, scene=cell)
    assert [(c.link, c.obstacle) for _, c in result.contacts] == [("forearm", "post")]
    digest = plan_scene(plan, result, keepout=cell).digest()
    assert (DIGEST_PREFIX + digest).encode() in (ROOT / "docs" / "keepout_plot.png").read_bytes()
    assert "docs/keepout_plot.png" in (ROOT / "README.md").read_text()


def test_json_prints_one_document_the_error_with_the_pictures_data(tmp_path):
    recipe = sweep(tmp_path)
    code, stdout, err = runner(private_env(tmp_path))("--json", "recipe", "plot", str(recipe), "-o",
                                                      str(tmp_path / "s.svg"))
    assert code == 2
    (line,) = stdout.splitlines()
    error = json.loads(line)["error"]
    assert error["kind"] == "bad-input" and "would hit 'post'" in error["message"]
    (data,) = error["details"]
    assert data["contacts"] == [{"step": 3, "link": "forearm", "object": "post", "point": data["contacts"][0]["point"]}]
