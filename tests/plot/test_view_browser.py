"""`lite6 view` in a real headless Chromium: the page loads with no network, the arm's pixels move
when the simulated arm moves (a `move joint` from another process), the status shows the new
joints, and a recipe's path is drawn where its projection says.

Skipped only where no Chromium is installed (CI installs Debian's: .ci/run).
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from ..helpers import ROOT, private_env, run_lite6, serving
from ..ports import free_control_port
from . import browser

pytest.importorskip("viser", reason="the view extra (viser) is not installed")
pytestmark = pytest.mark.skipif(browser.find() is None,
                                reason="no Chromium found: apt-get install -y chromium (CI does)")

TIMEOUT = 120  # s: a software-rendered page on a loaded machine takes its time


class Viewer:
    """`lite6 view ...` as a process on a free port, and the page it serves in a browser."""

    def __init__(self, args: list[str], env: dict[str, str]) -> None:
        port = free_control_port()
        self.proc = subprocess.Popen([sys.executable, "-m", "lite6cli", *args, "--port", str(port)],
                                     env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                     cwd=ROOT)
        line = self.proc.stdout.readline()
        if not line.startswith("lite6 view: http://127.0.0.1:"):
            self.proc.kill()
            raise AssertionError(f"no URL printed: {line!r} {self.proc.communicate()[1]}")
        self.url = line.split()[2]
        self.page = browser.Page(self.url)

    def close(self) -> None:
        self.page.close()
        self.proc.terminate()
        self.proc.wait(30)


@pytest.fixture
def viewer(tmp_path):
    made: list[Viewer] = []

    def make(args: list[str], env: dict[str, str]) -> Viewer:
        made.append(Viewer(args, env))
        return made[-1]

    yield make
    for v in made:
        v.close()


def _loaded(page: browser.Page, text: str = "joints") -> None:
    browser.wait_for(lambda: page.evaluate("!!document.querySelector('canvas')"), TIMEOUT, "the 3D canvas")
    browser.wait_for(lambda: text in page.text(), TIMEOUT, f"{text!r} on the page")


def _canvas_box(page: browser.Page) -> tuple[int, int, int, int]:
    r = page.evaluate("(() => { const r = document.querySelector('canvas').getBoundingClientRect();"
                      " return [r.left, r.top, r.width, r.height]; })()")
    return tuple(int(round(v)) for v in r)


def _mask(image, color: tuple[int, int, int], box: tuple[int, int, int, int]) -> np.ndarray:
    """Pixels of the canvas (not the panel beside it, not the notification over it) whose hue is
    `color`'s, whatever the shading: the same proportions of red, green and blue."""
    a = np.asarray(image, dtype=float)
    left, top, width, height = box
    a = a[top:top + height, left:left + width]
    ref = np.asarray(color, dtype=float) / max(color)
    peak = a.max(axis=2, keepdims=True)
    ok = (peak[..., 0] > 60) & (np.abs(a / np.maximum(peak, 1) - ref).max(axis=2) < 0.12)
    ok[:170, :330] = False  # the "software WebGL" notification, top left
    return ok


def _drawn(page: browser.Page, color: tuple[int, int, int], box, least: int) -> np.ndarray | None:
    """The mask of `color` in a screenshot once at least `least` pixels have it, else None."""
    m = _mask(page.screenshot(), color, box)
    return m if m.sum() >= least else None


def _gap(mask: np.ndarray, pixel: np.ndarray) -> float:
    """Pixels from `pixel` (row, column) to the nearest pixel of `mask`."""
    return float(np.hypot(*(np.argwhere(mask) - pixel).T).min())


def _joints_line(page: browser.Page) -> str:
    return next((ln for ln in page.text().splitlines() if ln.startswith("joints")), "")


TARGET = (45, 50, 90, 0, 40, 0)  # deg: the arm reaches out to the left of the camera, away from its zero pose


def test_the_arm_moves_in_the_browser(tmp_path, viewer):
    from lite6cli.kinematics.arm import fk
    from lite6cli.plot import viewscene as vs

    env = private_env(tmp_path)
    with serving(5.0) as sim:
        v = viewer(["-r", sim.target, "view"], env)
        page = v.page
        _loaded(page)
        assert "Read-only view" in page.text()
        box = _canvas_box(page)
        before = browser.wait_for(lambda: _drawn(page, vs.ARM, box, 500), TIMEOUT, "the arm drawn")
        assert run_lite6(["-r", sim.target, "enable"], env).returncode == 0
        r = run_lite6(["-r", sim.target, "move", "joint", *map(str, TARGET)], env)
        assert r.returncode == 0, r.stderr
        shown = [f"{v:.2f}" for v in TARGET]
        browser.wait_for(lambda: _joints_line(page).split()[-6:] == shown or None, TIMEOUT,
                         f"the new joints {shown} in the status")

        def moved():
            after = _mask(page.screenshot(), vs.ARM, box)
            changed = (after ^ before).sum()
            return after if after.sum() > 500 and changed > 0.3 * before.sum() else None

        after = browser.wait_for(moved, TIMEOUT, "the arm's pixels to move")
        # the arm's end is drawn where the new TCP projects, and was not before
        tcp = _project(np.asarray(fk(np.radians(TARGET)))[None, :3] / 1000, box)[0]
        assert _gap(after, tcp) < 12
        assert _gap(before, tcp) > 40
        # nothing but the page's own server and inline data was asked for: no CDN, no network
        host = v.url.rstrip("/")
        assert page.requests
        assert all(u.startswith((host, "data:", "blob:" + host)) for u in page.requests), page.requests


def _project(points: np.ndarray, box: tuple[int, int, int, int]) -> np.ndarray:
    """Pixels (row, column in the canvas) of world points (m) through the page's start camera."""
    from lite6cli.plot.viewserver import CAMERA, FOV, LOOK_AT

    eye, at = np.asarray(CAMERA), np.asarray(LOOK_AT)
    f = (at - eye) / np.linalg.norm(at - eye)
    right = np.cross(f, [0, 0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, f)
    d = points - eye
    x, y, z = d @ right, d @ up, d @ f
    _, _, width, height = box
    scale = (height / 2) / np.tan(FOV / 2)
    return np.stack([height / 2 - scale * y / z, width / 2 + scale * x / z], axis=1)


def test_a_recipes_path_is_drawn_where_it_projects(tmp_path, viewer):
    from lite6cli.plot import viewscene as vs
    from lite6cli.recipe.pathview import view as path_of
    from lite6cli.recipe.simcheck import check
    from lite6cli.recipe.validate import load_plan

    recipe = ROOT / "recipes" / "pick_and_place.yaml"
    env = private_env(tmp_path)
    with serving(5.0) as sim:
        v = viewer(["-r", sim.target, "view", str(recipe)], env)
        page = v.page
        _loaded(page, "rehearsal")
        box = _canvas_box(page)
        drawn = browser.wait_for(lambda: _drawn(page, vs.PATH, box, 300), TIMEOUT, "the path drawn")
    plan = load_plan(str(recipe))
    path = path_of(plan, check(plan, trace=True))
    pts = np.concatenate([p for p, _ in path.lines])
    where = _project(pts, box)
    rows, cols = np.nonzero(drawn)
    # coarse: the drawn path's extent is the projection's, within 8 % of the canvas
    tol = 0.08 * np.array([box[3], box[2]])
    assert np.abs([rows.min(), cols.min()] - where.min(axis=0)).max() < tol.max()
    assert np.abs([rows.max(), cols.max()] - where.max(axis=0)).max() < tol.max()
    # and most of the projected points have a path pixel near them
    near = [drawn[max(0, int(r) - 6):int(r) + 7, max(0, int(c) - 6):int(c) + 7].any() for r, c in where
            if 0 <= r < box[3] and 0 <= c < box[2]]
    assert np.mean(near) > 0.8


def test_without_the_extra_it_says_how_to_install(tmp_path):
    env = private_env(tmp_path)
    code = ("import sys; sys.modules['viser'] = None; from lite6cli.cli import main; "
            "sys.argv = ['lite6', 'view']; main()")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=60)
    assert r.returncode == 2, r.stderr
    assert "pip install 'lite6cli[view]'" in r.stderr
    assert r.stdout == ""


def test_a_bad_bind_address_is_exit_2(tmp_path):
    r = run_lite6(["view", "--bind", "not-an-address"], private_env(tmp_path))
    assert r.returncode == 2 and "--bind" in r.stderr

