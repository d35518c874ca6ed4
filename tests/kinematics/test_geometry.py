"""Three-point circle geometry (lite6cli.kinematics.geometry), with no numpy on its import path."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lite6cli import kinematics as k

ROOT = Path(__file__).resolve().parents[2]


def test_circle_through_three_points_and_arc_percent():
    c = k.circle_through((10.0, 0.0, 5.0), (0.0, 10.0, 5.0), (-10.0, 0.0, 5.0))
    assert c is not None and c.radius == pytest.approx(10.0) and np.allclose(c.center, (0, 0, 5))
    assert c.angle_of((0.0, 10.0, 5.0)) == pytest.approx(math.pi / 2)
    assert np.allclose(c.point(math.pi), (-10.0, 0.0, 5.0))
    assert k.arc_percent((10.0, 0.0, 5.0), (0.0, 10.0, 5.0), (-10.0, 0.0, 5.0)) == pytest.approx(50.0)
    assert k.arc_percent((10.0, 0.0, 5.0), (0.0, 10.0, 5.0), (0.0, -10.0, 5.0)) == pytest.approx(75.0)
    assert k.circle_through((0, 0, 0), (1, 1, 1), (2, 2, 2)) is None


def numpy_circumcentre(p0, p1, p2):
    """The textbook formula with numpy, as an independent reference."""
    p0, p1, p2 = (np.asarray(p, float) for p in (p0, p1, p2))
    a, b = p1 - p0, p2 - p0
    c = np.cross(a, b)
    return p0 + (np.dot(a, a) * np.cross(b, c) + np.dot(b, b) * np.cross(c, a)) / (2.0 * np.dot(c, c))


coord = st.floats(-400, 400, allow_nan=False)
point = st.tuples(coord, coord, coord)


@settings(max_examples=300, deadline=None)
@given(point, point, point)
def test_circle_passes_through_its_three_points_in_order(p0, p1, p2):
    c = k.circle_through(p0, p1, p2)
    if c is None:
        return  # (nearly) collinear: nothing to check
    assert np.allclose(c.center, numpy_circumcentre(p0, p1, p2), rtol=1e-9, atol=1e-6 * c.radius)
    for p in (p0, p1, p2):
        assert math.dist(p, c.center) == pytest.approx(c.radius, rel=1e-9, abs=1e-9)
    assert np.allclose(c.point(0.0), p0, atol=1e-9 * max(1.0, c.radius))
    a1, a2 = c.angle_of(p1), c.angle_of(p2)
    assert 0.0 <= a1 <= a2 + 1e-9  # going round from the first point, the second comes before the third
    assert np.allclose(c.point(a2), p2, atol=1e-6 * max(1.0, c.radius))
    assert k.arc_percent(p0, p1, p2) == pytest.approx(a2 / (2 * math.pi) * 100.0)


def _fresh_interpreter(code: str) -> list[str]:
    """What `code` prints, run in a new interpreter (so sys.modules shows only what it loaded)."""
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert r.returncode == 0, r.stderr
    return r.stdout.split()


def test_importing_geometry_loads_no_numpy():
    assert _fresh_interpreter("import sys, lite6cli.kinematics.geometry as g; "
                              "assert g.arc_percent((1, 0, 0), (0, 1, 0), (-1, 0, 0)) == 50.0; "
                              "print('numpy' in sys.modules)") == ["False"]


def test_the_clients_arc_percentage_loads_no_numpy():
    assert _fresh_interpreter(
        "import sys; from lite6cli.client.arm import Arm; "
        "arm = Arm.__new__(Arm); arm.dry_run = False; arm.pose = lambda: [10.0, 0.0, 5.0, 0.0, 0.0, 0.0]; "
        "print(arm.arc_percent([0.0, 10.0, 5.0], [0.0, -10.0, 5.0]), 'numpy' in sys.modules)") == ["75.0", "False"]
