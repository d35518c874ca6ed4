"""What `lite6 view` draws, without a browser: the arm's capsules, scene meshes, a rehearsed path."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lite6cli.kinematics import solids
from lite6cli.kinematics.arm import fk
from lite6cli.kinematics.contact import Solid
from lite6cli.kinematics.rotations import quat_to_matrix
from lite6cli.plot import viewscene as vs
from lite6cli.recipe.pathview import view as path_of
from lite6cli.recipe.simcheck import check
from lite6cli.recipe.validate import load_plan

from ..helpers import ROOT
from .recipes import WALL, recipe


def _rod_end(rod: vs.Rod) -> np.ndarray:
    R = quat_to_matrix(rod.wxyz)
    return np.asarray(rod.position) + R @ np.array([0.0, 0.0, rod.length])


@pytest.mark.parametrize("joints_deg", [(0, 0, 0, 0, 0, 0), (30, -20, 40, 10, 60, -45), (-120, 50, 100, 90, -30, 170)])
def test_the_rods_are_the_keepout_capsules(joints_deg):
    q = np.radians(joints_deg)
    offset = (0, 0, 80, 0, 0, 0)
    rods = vs.arm_rods(q, offset, tool_radius=25)
    seg = solids.segments(q[None, :], offset)[0]
    assert [r.name for r in rods] == list(solids.NAMES)
    for rod, (a, b), r in zip(rods, seg, solids.radii(25)):
        assert np.allclose(rod.position, a / 1000, atol=1e-9)
        assert np.allclose(_rod_end(rod), b / 1000, atol=1e-9)  # the rotation takes +z onto the link
        assert rod.radius == pytest.approx(r / 1000)
    # the tool rod ends at the TCP the kinematics gives
    pose = fk(list(q))
    tcp = _rod_end(rods[-1]) * 1000
    assert tcp == pytest.approx(np.asarray(pose[:3]) + quat_to_matrix(
        vs.tcp_frame(pose)[1]) @ np.array([0, 0, 80]), abs=1e-6)


@pytest.mark.parametrize("d", [(0, 0, 1), (0, 0, -1), (1, 0, 0), (0.3, -0.4, 0.2), (0, 1e-13, -1)])
def test_z_to_turns_z_onto_the_direction(d):
    R = quat_to_matrix(vs.z_to(d))
    v = np.asarray(d, dtype=float)
    assert R @ np.array([0, 0, 1.0]) == pytest.approx(v / np.linalg.norm(v), abs=1e-9)
    assert np.linalg.det(R) == pytest.approx(1.0)


def _closed(verts: np.ndarray, faces: np.ndarray) -> None:
    """Every edge is shared by exactly two faces, in opposite directions; outward normals."""
    edges: dict[tuple[int, int], int] = {}
    for a, b, c in faces:
        for e in ((a, b), (b, c), (c, a)):
            edges[e] = edges.get(e, 0) + 1
    assert all(n == 1 for n in edges.values())
    assert all((b, a) in edges for a, b in edges)
    # the signed volume is positive: the faces wind outward
    v = verts.astype(float)
    vol = np.einsum("ij,ij->i", v[faces[:, 0]], np.cross(v[faces[:, 1]], v[faces[:, 2]])).sum() / 6
    assert vol > 0


def test_solid_meshes_are_closed_and_where_the_scene_says():
    box = Solid("box", (300, -150, 50), size=(80, 40, 100), yaw=math.radians(30))
    v, f = vs.solid_mesh(box)
    _closed(v, f)
    assert v.mean(axis=0) == pytest.approx((0.3, -0.15, 0.05), abs=1e-6)
    assert v[:, 2].min() == pytest.approx(0.0) and v[:, 2].max() == pytest.approx(0.1)
    # the yaw turns the long side 30 degrees off x
    edge = v[1] - v[0]
    assert math.degrees(math.atan2(edge[1], edge[0])) == pytest.approx(30)
    v, f = vs.solid_mesh(Solid("cylinder", (250, 250, 0), radius=40, height=600))
    _closed(v, f)
    assert v[:, 2].min() == pytest.approx(0) and v[:, 2].max() == pytest.approx(0.6)
    assert np.hypot(v[:, 0] - 0.25, v[:, 1] - 0.25).max() == pytest.approx(0.04)
    v, f = vs.solid_mesh(Solid("sphere", (0, -300, 400), radius=60))
    _closed(v, f)
    assert np.linalg.norm(v - [0, -0.3, 0.4], axis=1) == pytest.approx(0.06, abs=1e-6)
    v, f = vs.capsule_mesh(0.2, 0.04)
    _closed(v, f)
    assert v[:, 2].min() == pytest.approx(-0.04) and v[:, 2].max() == pytest.approx(0.24)


def test_a_rehearsed_path_with_a_failing_step():
    plan = load_plan(str(ROOT / "recipes" / "pick_and_place.yaml"))
    result = check(plan, trace=True)
    assert result.failure is None
    path = path_of(plan, result)
    assert len(path.joints) == len(result.trace.joints) and len(path.step_of_sample) == len(path.joints)
    assert path.lines and not any(bad for _, bad in path.lines)
    assert len(path.segments(False)) and not len(path.segments(True))
    # the points are the move steps' ends, labelled with their number (and named pose)
    moves = [i for i, op in enumerate(plan.steps) if op.action.startswith("move_")]
    numbers = [int(n) for p in path.points for n in p.label.replace(",", " ").split() if n.isdigit()]
    assert sorted(numbers) == [i + 1 for i in moves if i in result.trace.ends]  # each move once
    for p in path.points:  # at the end of every step it names
        for n in (int(n) for n in p.label.replace(",", " ").split() if n.isdigit()):
            end = result.trace.ends[n - 1][1]
            assert p.position == pytest.approx(np.asarray(end[:3]) / 1000, abs=1e-3)
    assert any(p.label.endswith(" pick") for p in path.points)


def test_a_failing_step_is_red(tmp_path):
    bad = tmp_path / "far.yaml"
    bad.write_text("version: 1\nname: too far\nunits: {angles: deg}\nsteps:\n"
                   "  - move_line: {to: {pose: [250, 0, 200, 180, 0, 0]}}\n"
                   "  - move_line: {to: {pose: [430, 0, 600, 180, 0, 0]}}\n")
    plan = load_plan(str(bad))
    result = check(plan, trace=True)
    assert result.failure is not None and result.failed_step == 1
    path = path_of(plan, result)
    red = [p for p in path.points if p.failed]
    assert red and any("target of" in p.label for p in red)
    assert any(p.position == pytest.approx((0.43, 0.0, 0.6)) for p in red)
    assert path.notes and "fails" in path.notes[0]


THROUGH = recipe("through the wall", "move_joint: a", "move_line: c")


def test_contacts_with_the_scene_are_red_points_and_their_step_red(tmp_path):
    from lite6cli.app.scene import parse_text

    recipe = tmp_path / "through.yaml"
    recipe.write_text(THROUGH)
    scene = parse_text(WALL, "wall.yaml")
    plan = load_plan(str(recipe))
    result = check(plan, trace=True, scene=scene)
    assert [i for i, _ in result.contacts] == [1]
    path = path_of(plan, result)
    contact = result.contacts[0][1]
    red = [p for p in path.points if p.failed]
    assert [p.label for p in red] == [f"{contact.link} / wall, step 2 (through.yaml:{plan.steps[1].mark.line})"]
    assert red[0].position == pytest.approx(np.asarray(contact.point) / 1000)
    # the contact step's path is red, the step before it is not
    assert [bad for (_, bad), s in zip(path.lines, path.line_steps) if s is not None] == [False, True]
    assert any("would hit 'wall'" in n for n in path.notes)


def test_each_step_has_its_point_and_its_stretch_of_path():
    plan = load_plan(str(ROOT / "recipes" / "pick_and_place.yaml"))
    path = path_of(plan, check(plan, trace=True))
    moves = [i for i, op in enumerate(plan.steps) if op.action.startswith("move_")]
    for i in moves:
        k = path.point_of(i)
        assert k is not None and str(i + 1) in path.points[k].label.replace(",", " ").split()
        assert len(path.step_segments(i))  # every move moves the arm here
    gripper = next(i for i, op in enumerate(plan.steps) if op.action == "gripper")
    assert path.point_of(gripper) is None and not len(path.step_segments(gripper))


def test_status_markdown_lists_every_field():
    text = vs.status_markdown([("state", "2 sleeping"), ("joints (deg)", "1.00  2.00")])
    assert "| state | 2 sleeping |" in text and "| joints (deg) | 1.00  2.00 |" in text
