"""Keep-out volumes: capsule distances against brute force, the scene format, and paths that hit."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lite6cli.kinematics import contact, fk, keepout, solids
from lite6cli.kinematics.contact import Solid, capsule_clearance, segment_distance

SCENE = {
    "margin": 10,
    "objects": {
        "table": {"box": {"center": [0, 0, -20], "size": [1200, 1200, 40]}},
        "post": {"cylinder": {"center": [250, 250, 0], "radius": 40, "height": 600}},
        "fixture": {"box": {"center": [300, -150, 50], "size": [80, 80, 100], "yaw": 30}, "allow": "tool"},
    },
}

coord = st.floats(-300, 300, allow_nan=False)
point = st.tuples(coord, coord, coord)
size = st.floats(1, 300, allow_nan=False)
solid = st.one_of(
    st.builds(lambda c, s, y: Solid("box", c, size=s, yaw=y), point, st.tuples(size, size, size),
              st.floats(-math.pi, math.pi)),
    st.builds(lambda c, r, h: Solid("cylinder", c, radius=r, height=h), point, size, size),
    st.builds(lambda c, r: Solid("sphere", c, radius=r), point, size),
)


def _brute(s: Solid, a: np.ndarray, b: np.ndarray, n: int = 4001) -> float:
    t = np.linspace(0.0, 1.0, n)
    return float(s.distance(a[None, :] + t[:, None] * (b - a)[None, :]).min())


@settings(max_examples=300, deadline=None)
@given(solid, point, point)
def test_segment_distance_is_never_above_dense_sampling(s, a, b):
    """The search finds the minimum: never farther than a dense sampling (no false 'clear'), and
    no nearer than the sampling's own spacing allows."""
    a, b = np.array(a), np.array(b)
    found, nearest = segment_distance(s, a[None, :], b[None, :])
    brute = _brute(s, a, b)
    spacing = np.linalg.norm(b - a) / 4000
    # the search's own precision: the bracket left after its rounds (a distance is 1-Lipschitz)
    precision = np.linalg.norm(b - a) * contact._GOLD ** contact._ITERATIONS
    assert found[0] <= brute + precision + 1e-9
    assert found[0] >= brute - spacing - 1e-6
    # the point it names is on the segment and that far away
    assert abs(float(s.distance(nearest[0])) - found[0]) < 1e-9


@settings(max_examples=200, deadline=None)
@given(solid, point, point, st.floats(1, 80))
def test_capsule_clearance_agrees_with_brute_force_where_it_matters(s, a, b, radius):
    """What the pruned check calls clear (within 25 mm) is clear by dense sampling too."""
    segs = np.array([[[a, b]]], dtype=float)
    clearance, _ = capsule_clearance(s, segs, np.array([radius]), within=25.0)
    a, b = np.array(a, dtype=float), np.array(b, dtype=float)
    brute = _brute(s, a, b) - radius
    length = float(np.linalg.norm(b - a))
    precision = length * contact._GOLD ** contact._ITERATIONS + 1e-9  # the search's own bracket
    spacing = length / 4000 + 1e-9  # the brute force's sampling
    if brute < 25.0:
        assert clearance[0, 0] <= brute + precision
    else:
        assert clearance[0, 0] == math.inf or clearance[0, 0] >= 25.0 - spacing


def test_the_capsules_join_the_dh_frames_origins():
    """The closed-form segments are the literal DH chain's frame origins (arm.link_frames)."""
    from lite6cli.kinematics import link_frames

    rng = np.random.default_rng(3)
    q = rng.uniform(-3, 3, (50, 6))
    segs = solids.segments(q)
    for row, joints in zip(segs, q):
        T = link_frames(joints)
        o = [f[:3, 3] for f in T]
        assert np.allclose(row[1, 1], o[2], atol=1e-9)  # the elbow (frame 3)
        assert np.allclose(row[2, 1], o[2] + 87.0 * T[2][:3, 0], atol=1e-9)  # the forearm's offset
        assert np.allclose(row[3, 1], o[3], atol=1e-9)  # the wrist centre (frame 4)
        assert np.allclose(row[4, 1], o[5], atol=1e-9)  # the flange (frame 6)


def test_the_tool_capsule_ends_at_the_tcp():
    q = np.radians([[10, 20, 50, -30, 40, 15]])
    off = [5, -3, 60, 0, 0, math.radians(30)]
    segs = solids.segments(q, off)
    assert np.allclose(segs[0, solids.TOOL, 1], fk(q[0], off)[:3], atol=1e-9)
    assert np.allclose(segs[0, solids.BASE], [[0, 0, 0], [0, 0, 243.3]])
    # consecutive links join up
    assert np.allclose(segs[0, 1:, 0], segs[0, :-1, 1])


def test_a_joint_move_through_the_post_is_found_and_clear_without_it():
    scene = keepout.parse(SCENE)
    q0, q1 = np.radians([-30, 20, 60, 0, 40, 0]), np.radians([90, 20, 60, 0, 40, 0])
    path = keepout.joint_path(q0, q1)
    hit = keepout.first_contact(scene, path)
    assert hit is not None and hit.obstacle == "post"
    assert hit.link in ("forearm", "elbow", "wrist", "upper arm")
    assert 0 < hit.fraction < 1
    without = {**SCENE, "objects": {k: v for k, v in SCENE["objects"].items() if k != "post"}}
    assert keepout.first_contact(keepout.parse(without), path) is None


def test_the_sampling_bound_holds_between_samples():
    """No point of the arm moves more than STEP_MM between two samples of a path."""
    q0, q1 = np.radians([-170, -50, 10, -150, 20, -300]), np.radians([170, 80, 200, 150, 110, 300])
    off = [0, 0, 120, 0, 0, 0]
    path = keepout.joint_path(q0, q1, off)
    pts = solids.segments(path, off).reshape(len(path), -1, 3)
    moved = np.linalg.norm(np.diff(pts, axis=0), axis=-1).max()
    assert moved <= keepout.STEP_MM + 1e-9
    assert np.abs(np.diff(path, axis=0)).max() <= keepout.STEP_RAD + 1e-12


def test_a_line_grazing_the_table_within_the_margin_is_refused():
    scene = keepout.parse(SCENE)
    q0 = np.radians([0, 20, 60, 0, 40, 0])
    start = fk(q0)
    # the flange 45 mm above the table top: the wrist (38 mm) is 7 mm from it, inside 10
    end = [300, 0, 45, math.pi, 0, 0]
    path = keepout.line_path(q0, start, end)
    assert path is not None
    hit = keepout.first_contact(scene, path)
    assert hit is not None and hit.obstacle == "table" and hit.link in ("wrist", "tool")
    assert 0 <= hit.clearance < 10 + keepout.STEP_MM / 2
    assert "closer than the 11 mm kept clear" in hit.describe()
    higher = keepout.line_path(q0, start, [300, 0, 100, math.pi, 0, 0])
    assert keepout.first_contact(scene, higher) is None


def test_the_tool_may_enter_an_allowed_fixture_but_the_links_may_not():
    scene = keepout.parse(SCENE)
    q0 = np.radians([0, 20, 60, 0, 40, 0])
    start = fk(q0, [0, 0, 120, 0, 0, 0])
    # the TCP 60 mm into the fixture's top (its top is at z = 100)
    path = keepout.line_path(q0, start, [300, -150, 40, math.pi, 0, 0], [0, 0, 120, 0, 0, 0])
    assert path is not None
    assert keepout.first_contact(scene, path, [0, 0, 120, 0, 0, 0]) is None
    strict = {**SCENE, "objects": {**SCENE["objects"], "fixture": {"box": SCENE["objects"]["fixture"]["box"]}}}
    hit = keepout.first_contact(keepout.parse(strict), path, [0, 0, 120, 0, 0, 0])
    assert hit is not None and hit.obstacle == "fixture" and hit.link == "tool"


@pytest.mark.parametrize("data, where", [
    ({"objects": {"a": {"box": {"center": [0, 0, 0]}}}}, "objects.a.box"),
    ({"objects": {"a": {"box": {"center": [0, 0], "size": [1, 1, 1]}}}}, "objects.a.box.center"),
    ({"objects": {"a": {"sphere": {"center": [0, 0, 900], "radius": -1}}}}, "objects.a.sphere.radius"),
    ({"objects": {"a": {"cone": {}}}}, "objects.a.cone"),
    ({"objects": {"a": {"sphere": {"center": [0, 0, 900], "radius": 5}, "allow": "arm"}}}, "objects.a.allow"),
    ({"margin": float("nan")}, "margin"),
    ({"marginn": 3}, "marginn"),
    ({"objects": {"in_base": {"sphere": {"center": [0, 0, 100], "radius": 10}}}}, "objects.in_base"),
])
def test_bad_scenes_name_the_key(data, where):
    with pytest.raises(keepout.SceneError) as err:
        keepout.parse(data)
    assert err.value.path == where


def test_the_base_standing_on_the_table_is_not_a_contact():
    scene = keepout.parse(SCENE)
    still = np.radians([[0, 0, 60, 0, 60, 0]])
    assert keepout.first_contact(scene, still) is None
