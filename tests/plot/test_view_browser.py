"""`lite6 view` in a real headless Chromium: the page loads with no network, the arm's pixels move
when the simulated arm moves (a `move joint` from another process), the status shows the new
joints, and a recipe's path is drawn where its projection says.

Skipped only where no Chromium is installed (CI installs Debian's: .ci/run).
"""

from __future__ import annotations

import os
import select
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest

from ..helpers import ROOT, private_env, run_lite6, serving
from ..ports import free_control_port
from . import browser
from .recipes import WALL, recipe

pytest.importorskip("viser", reason="the view extra (viser) is not installed")
pytestmark = [pytest.mark.skipif(browser.find() is None,
                                 reason="no Chromium found: apt-get install -y chromium (CI does)"),
              # one worker, one browser at a time (pyproject's --dist loadgroup): two software-rendered
              # pages beside the rest of the suite on two cores starve each other
              pytest.mark.xdist_group("browser")]

# s: every wait's deadline. A software-rendered page on a loaded machine takes its time; every
# wait is on a condition, so a generous deadline costs nothing when things go well
TIMEOUT = float(os.environ.get("LITE6_BROWSER_TIMEOUT", "300"))
SHOT_POLL = 0.5  # s between screenshots while waiting on pixels: each one costs the renderer


def _url_line(proc: subprocess.Popen, timeout: float) -> str:
    """The `lite6 view: URL` line the command prints (after a check's report, if any)."""
    deadline = time.monotonic() + timeout
    seen = []
    while time.monotonic() < deadline:
        ready, _, _ = select.select([proc.stdout], [], [], max(0.0, min(1.0, deadline - time.monotonic())))
        if not ready:
            if proc.poll() is not None:
                break
            continue
        line = proc.stdout.readline()
        if not line:
            break
        if line.startswith("lite6 view: "):
            return line
        seen.append(line)
    raise AssertionError(f"no URL printed within {timeout:g} s: {''.join(seen)!r}")


class Viewer:
    """`lite6 ...` serving the page (`view`, `recipe check --view`) as a process on a free port, and
    the page in a browser. Whatever fails, close() ends both (each its whole process group)."""

    def __init__(self, args: list[str], env: dict[str, str], log) -> None:
        port = free_control_port()
        self.page: browser.Page | None = None
        self.log = log
        self.proc = subprocess.Popen([sys.executable, "-m", "lite6cli", *args, "--port", str(port)],
                                     env=env, stdout=subprocess.PIPE, stderr=log, text=True, cwd=ROOT,
                                     start_new_session=True)
        try:
            line = _url_line(self.proc, TIMEOUT)
            assert line.startswith("lite6 view: http://127.0.0.1:"), line
            self.url = line.split()[2]
            self.page = browser.Page(self.url, timeout=TIMEOUT)
        except BaseException:
            self.close()
            raise

    def stderr(self) -> str:
        self.log.flush()
        return open(self.log.name).read()

    def close(self) -> bool:
        """End the browser and the command; True once no process of either is left."""
        ended = True
        if self.page is not None:
            self.page.close()
            ended = self.page.ended
            self.page = None
        return browser.end_group(self.proc) and ended


@pytest.fixture
def viewer(tmp_path):
    made: list[Viewer] = []
    logs = []

    def make(args: list[str], env: dict[str, str]) -> Viewer:
        logs.append(open(tmp_path / f"view-{len(logs)}.log", "w"))
        made.append(Viewer(args, env, logs[-1]))
        return made[-1]

    yield make
    left = [v.url for v in made if not v.close()]
    for log in logs:
        log.close()
    assert not left, f"processes of the page or its browser still running: {left}"


def _loaded(page: browser.Page, text: str = "joints") -> None:
    browser.wait_for(lambda: page.evaluate("!!document.querySelector('canvas')"), TIMEOUT, "the 3D canvas")
    browser.wait_for(lambda: text in page.text(), TIMEOUT, f"{text!r} on the page")


def _canvas_box(page: browser.Page) -> tuple[int, int, int, int]:
    """The canvas's box once the layout has settled: the control panel takes its width from the
    canvas a frame or more after its text is there, so the same box twice, half a second apart."""
    seen: list[tuple[int, ...]] = []

    def settled() -> tuple[int, ...] | None:
        r = page.evaluate("(() => { const r = document.querySelector('canvas').getBoundingClientRect();"
                          " return [r.left, r.top, r.width, r.height, window.innerWidth]; })()")
        seen.append(tuple(int(round(v)) for v in r))
        # the panel is beside the canvas: narrower than the window
        return seen[-1] if len(seen) > 1 and seen[-1] == seen[-2] and seen[-1][2] < seen[-1][4] else None

    left, top, width, height, _ = browser.wait_for(settled, TIMEOUT, "the canvas's layout", poll=0.5)
    return left, top, width, height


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


def _shots(condition, what: str, page: browser.Page | None = None):
    """wait_for a condition on screenshots, polled at SHOT_POLL; on a timeout, with `page`, the
    page as it was then is saved (a folder of its own in the temporary directory) and named in
    the failure."""
    try:
        return browser.wait_for(condition, TIMEOUT, what, poll=SHOT_POLL)
    except AssertionError as exc:
        if page is None:
            raise
        shot = Path(tempfile.mkdtemp(prefix="lite6-view-shot-")) / "last.png"  # kept: a failure's evidence
        page.screenshot().save(shot)
        raise AssertionError(f"{exc} (the page then: {shot}; {page.text()[-300:]!r})") from None


def _drawn(page: browser.Page, color: tuple[int, int, int], box, least: int, what: str) -> np.ndarray:
    """The mask of `color` in a screenshot once at least `least` pixels have it."""
    def drawn() -> np.ndarray | None:
        m = _mask(page.screenshot(), color, box)
        return m if m.sum() >= least else None

    return _shots(drawn, what, page)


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
        before = _drawn(page, vs.ARM, box, 500, "the arm drawn")
        assert run_lite6(["-r", sim.target, "enable"], env, timeout=TIMEOUT).returncode == 0
        r = run_lite6(["-r", sim.target, "move", "joint", *map(str, TARGET)], env, timeout=TIMEOUT)
        assert r.returncode == 0, r.stderr
        shown = [f"{v:.2f}" for v in TARGET]
        browser.wait_for(lambda: _joints_line(page).split()[-6:] == shown or None, TIMEOUT,
                         f"the new joints {shown} in the status")

        def moved():
            after = _mask(page.screenshot(), vs.ARM, box)
            changed = (after ^ before).sum()
            return after if after.sum() > 500 and changed > 0.3 * before.sum() else None

        after = _shots(moved, "the arm's pixels to move", page)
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
    plan = load_plan(str(recipe))
    pts = np.concatenate([p for p, _ in path_of(plan, check(plan, trace=True)).lines])
    env = private_env(tmp_path)
    with serving(5.0) as sim:
        v = viewer(["-r", sim.target, "view", str(recipe)], env)
        page = v.page
        _loaded(page, "rehearsal")
        box = _canvas_box(page)
        where = _project(pts, box)
        tol = 0.08 * max(box[2], box[3])
        seen: dict = {}

        def matches() -> bool:
            """The path's pixels where its projection says (coarse): the drawn extent is the
            projection's within 8 % of the canvas, and most projected points have a path pixel
            near them. (A count of pixels alone is no test: the live arm at its zero pose hides
            part of this small path, so how many show varies.)"""
            drawn = _mask(page.screenshot(), vs.PATH, box)
            if drawn.sum() < 50:
                seen.update(pixels=int(drawn.sum()))
                return False
            rows, cols = np.nonzero(drawn)
            ends = max(np.abs([rows.min(), cols.min()] - where.min(axis=0)).max(),
                       np.abs([rows.max(), cols.max()] - where.max(axis=0)).max())
            near = _near(drawn, where, reach=6).mean()
            seen.update(pixels=int(drawn.sum()), ends=float(ends), near=float(near))
            return ends < tol and near > 0.8

        try:
            _shots(matches, "the path drawn where it projects", page)
        except AssertionError as exc:
            raise AssertionError(f"{exc}; last seen: {seen} (extent within {tol:.0f} px, near > 0.8)") from None


def _near(mask: np.ndarray, where: np.ndarray, reach: int = 5) -> np.ndarray:
    """For each projected point (row, column), is a pixel of `mask` within `reach` pixels?"""
    h, w = mask.shape
    return np.array([mask[max(0, int(r) - reach):int(r) + reach + 1, max(0, int(c) - reach):int(c) + reach + 1].any()
                     for r, c in where if 0 <= r < h and 0 <= c < w], dtype=bool)


def _along(seg: np.ndarray, n: int = 40) -> np.ndarray:
    """`n` points evenly along each line segment of (K, 2, 3) (m)."""
    t = np.linspace(0.0, 1.0, n)[:, None]
    return np.concatenate([a + t * (b - a) for a, b in seg])


def _lit(page: browser.Page, box, this: np.ndarray, other: np.ndarray, what: str, keep: Path) -> np.ndarray:
    """The highlight's mask once it lies along `this` step's path and not along `other`'s. Only
    the first 60 % of `this` counts: the arm stands at its end and hides it. Fails with what it
    saw last (its screenshot kept in `keep`)."""
    from lite6cli.plot import viewscene as vs

    here = _project(this[: int(0.6 * len(this))], box)
    there = _project(other, box)
    apart = np.array([np.hypot(*(_project(this, box) - p).T).min() > 25 for p in there])  # not the junction
    last: dict = {}

    def lit() -> np.ndarray | None:
        image = page.screenshot()
        mask = _mask(image, vs.CURRENT, box)
        on, off = _near(mask, here), _near(mask, there[apart])
        last.update(image=image, on=on.mean() if len(on) else 0.0, off=off.mean() if len(off) else 0.0,
                    pixels=int(mask.sum()))
        return mask if last["on"] > 0.5 and last["off"] < 0.15 else None

    try:
        return _shots(lit, what)
    except AssertionError as exc:
        shot = keep / f"{what.replace(' ', '_')}.png"
        last["image"].save(shot)
        raise AssertionError(f"{exc}: last seen {last['pixels']} highlighted pixels, {last['on']:.0%} of the "
                             f"step's path near them, {last['off']:.0%} of the other's; box {box}; {shot}") from None


STOPS = recipe("three stops", "move_joint: a", "move_line: b",
               "wait_for: {input: {controller: 2}, value: 1, timeout: 900}", "move_line: c",
               "wait_for: {input: {controller: 3}, value: 1, timeout: 900}")


def _run_line(page: browser.Page) -> str:
    return next((ln for ln in page.text().splitlines() if ln.startswith(("running", "run:"))), "")


def test_the_step_a_run_is_on_is_highlighted(tmp_path, viewer):
    """`lite6 run` of the recipe drawn, from another process: the page names the step the run is
    on, and the path of the motion step the arm is at turns the highlight's colour; the run's
    progress (two inputs it waits for) is the test's to give, so nothing depends on timing."""
    from lite6cli.plot import viewscene as vs
    from lite6cli.recipe.pathview import view as path_of
    from lite6cli.recipe.simcheck import check
    from lite6cli.recipe.validate import load_plan

    recipe = tmp_path / "stops.yaml"
    recipe.write_text(STOPS)
    plan = load_plan(str(recipe))
    path = path_of(plan, check(plan, trace=True))
    a_to_b, b_to_c = _along(path.step_segments(1)), _along(path.step_segments(3))
    env = private_env(tmp_path)
    with serving(5.0) as sim:
        assert run_lite6(["-r", sim.target, "enable"], env, timeout=TIMEOUT).returncode == 0
        v = viewer(["-r", sim.target, "view", str(recipe)], env)
        page = v.page
        _loaded(page, "none of this recipe")
        box = _canvas_box(page)
        _drawn(page, vs.PATH, box, 150, "the path drawn")
        assert _mask(page.screenshot(), vs.CURRENT, box).sum() < 20  # no run: nothing highlighted
        run = subprocess.Popen([sys.executable, "-m", "lite6cli", "-r", sim.target, "run", str(recipe)], env=env,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=ROOT,
                               start_new_session=True)
        try:
            head = f"running (pid {run.pid}): "
            browser.wait_for(lambda: _run_line(page).startswith(head + "step 3 of 5: wait for controller input 2"),
                             TIMEOUT, "the run waiting at step 3")
            first = _lit(page, box, a_to_b, b_to_c, "step 2's path highlighted", tmp_path)
            r = run_lite6(["sim", "input", "controller", "2", "1", "--target", sim.target], env, timeout=TIMEOUT)
            assert r.returncode == 0, r.stderr
            browser.wait_for(lambda: _run_line(page).startswith(head + "step 5 of 5: wait for controller input 3"),
                             TIMEOUT, "the run waiting at step 5")
            second = _lit(page, box, b_to_c, a_to_b, "step 4's path highlighted", tmp_path)
            assert (first ^ second).sum() > 0.5 * first.sum()  # the highlight moved
            r = run_lite6(["sim", "input", "controller", "3", "1", "--target", sim.target], env, timeout=TIMEOUT)
            assert r.returncode == 0, r.stderr
            assert run.wait(TIMEOUT) == 0
            browser.wait_for(lambda: "the last run completed (5 steps run)" in _run_line(page), TIMEOUT,
                             "the run's end on the page")
            _shots(lambda: _mask(page.screenshot(), vs.CURRENT, box).sum() < 20 or None, "the highlight gone", page)
        finally:
            browser.end_group(run)


THROUGH = recipe("through the wall", "move_joint: a", "move_line: c")


def test_recipe_check_view_draws_the_contacts_red(tmp_path, viewer):
    """`recipe check --view` serves the page `lite6 view` serves, the step that meets the scene's
    wall drawn red where it projects; the command's exit code is still the check's (2)."""
    from lite6cli.app.scene import load
    from lite6cli.plot import viewscene as vs
    from lite6cli.recipe.pathview import view as path_of
    from lite6cli.recipe.simcheck import check
    from lite6cli.recipe.validate import load_plan

    scene, recipe = tmp_path / "wall.yaml", tmp_path / "through.yaml"
    scene.write_text(WALL)
    recipe.write_text(THROUGH)
    env = private_env(tmp_path)
    with serving(5.0) as sim:
        v = viewer(["-r", sim.target, "--scene", str(scene), "recipe", "check", str(recipe), "--view"], env)
        page = v.page
        _loaded(page, "rehearsal")
        assert "would hit 'wall'" in page.text()  # the contact, in words beside the arm
        box = _canvas_box(page)
        red = _drawn(page, vs.FAILED, box, 150, "the contacts drawn red")
        v.close()  # SIGTERM, as Ctrl-C: the page ends, and then the command, with the check's verdict
    assert v.proc.returncode == 2, v.stderr()
    assert "drawn in red on the page" in v.stderr()
    plan = load_plan(str(recipe))
    result = check(plan, trace=True, scene=load(str(scene)))
    assert {i for i, _ in result.contacts} >= {1}  # the line through the wall meets it
    path = path_of(plan, result)
    red_line = _along(np.concatenate([path.step_segments(i) for i in {i for i, _ in result.contacts}]))
    assert _near(red, _project(red_line, box), reach=6).mean() > 0.5  # red where the contact steps project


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

