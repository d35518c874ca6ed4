"""The keep-out check point by point (plain floats) gives the vectorised check's verdict exactly.

Both run the same geometry (contact.Solid.sdf, contact.nearest_on_segment, solids._chain) on
different number kinds; these tests hold the two orchestrations to one answer on random scenes
and paths, so a short path (a one-off command, no numpy import) and a long one (a rehearsal) are
judged alike.
"""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
from hypothesis import event, given, settings
from hypothesis import strategies as st

from lite6cli.kinematics import contact, keepout, solids
from lite6cli.kinematics.contact import FLOATS, Solid

coord = st.floats(-450, 450, allow_nan=False)
height = st.floats(-50, 550, allow_nan=False)
size = st.floats(10, 250, allow_nan=False)
solid = st.one_of(
    st.builds(lambda x, y, z, s, yaw: Solid("box", (x, y, z), size=s, yaw=yaw), coord, coord, height,
              st.tuples(size, size, size), st.floats(-math.pi, math.pi)),
    st.builds(lambda x, y, z, r, h: Solid("cylinder", (x, y, z), radius=r, height=h), coord, coord, height, size, size),
    st.builds(lambda x, y, z, r: Solid("sphere", (x, y, z), radius=r), coord, coord, height, size),
)
obstacles = st.lists(st.tuples(solid, st.booleans()), min_size=1, max_size=6)
joint = st.floats(-2.5, 2.5, allow_nan=False)
joints = st.tuples(*[joint] * 6)
step = st.tuples(*[st.floats(-0.4, 0.4, allow_nan=False)] * 6)
tcp = st.one_of(st.none(), st.tuples(st.floats(-30, 30), st.floats(-30, 30), st.floats(0, 150),
                                     st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1)))


def _scene(obs, margin: float, tool_radius: float | None) -> keepout.Scene:
    # built directly, not parsed: an object in the base is a fine test case here
    return keepout.Scene(tuple(keepout.Obstacle(f"o{i}", s, allow) for i, (s, allow) in enumerate(obs)),
                         margin, tool_radius)


@settings(max_examples=150, deadline=None)
@given(obstacles, st.floats(0, 40), st.one_of(st.none(), st.floats(0, 60)), joints, step, tcp)
def test_pointwise_and_vectorised_checks_agree(obs, margin, tool_radius, start, delta, offset):
    scene = _scene(obs, margin, tool_radius)
    path = keepout.joint_path(start, [a + d for a, d in zip(start, delta)], offset)
    point = keepout.first_contact_pointwise(scene, path, offset)
    found = keepout.contacts(scene, np.asarray(path), offset, first_only=True)
    vector = found[0] if found else None
    event("a contact" if vector is not None else "clear")
    assert (point is None) == (vector is None)
    if point is not None and vector is not None:
        assert (point.sample, point.link, point.obstacle) == (vector.sample, vector.link, vector.obstacle)
        assert abs(point.clearance - vector.clearance) < 1e-9
        assert np.allclose(point.point, vector.point, atol=1e-6)
        assert point.fraction == vector.fraction and point.margin == vector.margin


@settings(max_examples=200, deadline=None)
@given(solid, st.tuples(coord, coord, height), st.tuples(coord, coord, height))
def test_one_segment_search_on_floats_is_the_arrays_search(s, a, b):
    """contact.nearest_on_segment on plain floats and on numpy arrays: the same numbers."""
    d = tuple(y - x for x, y in zip(a, b))
    dist, t = contact.nearest_on_segment(s, a, d, FLOATS)
    arrays, points = contact.segment_distance(s, np.array([a]), np.array([b]))
    assert abs(dist - float(arrays[0])) < 1e-9
    assert np.allclose([x + t * e for x, e in zip(a, d)], points[0], atol=1e-9)
    # and the solid's distance at a point, both ways
    assert abs(s.sdf(*a) - float(s.distance(np.array(a)))) < 1e-9


def test_one_joint_vector_s_capsules_on_floats_are_the_arrays_capsules():
    rng = np.random.default_rng(11)
    q = rng.uniform(-3, 3, (40, 6))
    for offset in (None, [0.0] * 6, [12.0, -7.0, 110.0, 0.2, -0.1, 0.4]):
        assert np.array_equal(np.array([solids.segments_at(row, offset) for row in q]), solids.segments(q, offset))


def test_first_contact_checks_short_paths_point_by_point_and_long_ones_vectorised(monkeypatch):
    """Which form runs: the pointwise on a short path (or without numpy), the vectorised on a long
    one; each finds the same contact (the post a joint move sweeps through)."""
    scene = keepout.parse({"margin": 10, "objects": {
        "post": {"cylinder": {"center": [250, 250, 0], "radius": 40, "height": 600}}}})
    path = keepout.joint_path(np.radians([-30, 20, 60, 0, 40, 0]), np.radians([90, 20, 60, 0, 40, 0]))
    assert len(path) > keepout.POINTWISE_SAMPLES
    calls: list[str] = []
    real_point, real_contacts = keepout.first_contact_pointwise, keepout.contacts
    monkeypatch.setattr(keepout, "first_contact_pointwise", lambda *a: calls.append("pointwise") or real_point(*a))
    monkeypatch.setattr(keepout, "contacts", lambda *a, **k: calls.append("vectorised") or real_contacts(*a, **k))
    long_hit = keepout.first_contact(scene, path)
    short_hit = keepout.first_contact(scene, path[long_hit.sample - 3:long_hit.sample + 3])
    assert calls == ["vectorised", "pointwise"]
    assert long_hit.obstacle == short_hit.obstacle == "post" and long_hit.link == short_hit.link


def test_sampling_and_the_short_check_import_no_numpy():
    """A one-off move's path and check on plain floats (docs/KINEMATICS.md §8): numpy unloaded."""
    probe = (
        "import math, sys\n"
        "from lite6cli.kinematics import keepout\n"
        "scene = keepout.parse({'margin': 10, 'objects': {'table': {'box': {'center': [0, 0, -20],"
        " 'size': [1200, 1200, 40]}}, 'post': {'cylinder': {'center': [250, 250, 0], 'radius': 40, 'height': 600}}}})\n"
        "q0 = [0, math.radians(20), math.radians(60), 0, math.radians(40), 0]\n"
        "start = keepout.pose_of(q0)\n"
        "low = keepout.first_contact(scene, keepout.line_path(q0, start, [300, 0, 45, math.pi, 0, 0]))\n"
        "high = keepout.first_contact(scene, keepout.line_path(q0, start, [300, 0, 100, math.pi, 0, 0]))\n"
        "sweep = keepout.first_contact(scene, keepout.joint_path(q0, [math.radians(90), *q0[1:]]))\n"
        "print(low.obstacle, high, sweep.obstacle, 'numpy' in sys.modules)\n")
    r = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["table", "None", "post", "False"]


@settings(max_examples=100, deadline=None)
@given(st.lists(joints, min_size=1, max_size=8), tcp)
def test_densify_on_arrays_is_the_sampling_on_floats(rows, offset):
    """keepout.densify (numpy rows: a stream's targets) puts in the rows joint_path's sampling
    (plain floats) puts in: one rule, two number kinds."""
    floats = keepout._through([list(r) for r in rows], offset)
    arrays = keepout.densify(np.array(rows, dtype=float), offset)
    assert arrays.shape == (len(floats), 6)
    assert np.array_equal(arrays, np.array(floats))
