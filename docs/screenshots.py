"""Regenerate the screenshots of `lite6 view` in docs/ (linked from README.md).

A simulator on free loopback ports, the arm moved to a pose, `lite6 view` served with the example
cell's scene (and then with a recipe, and with a recipe that `lite6 run` is running, waiting
for an input at its third step), photographed in headless Chromium (tests/plot/browser.py).
Needs the view extra and Chromium (apt-get install -y chromium).

Run: python docs/screenshots.py [NAME ...]   (only those, e.g. view_run; default: all)
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from tests.helpers import private_env, run_lite6, serving  # noqa: E402  (after the path is set)
from tests.plot.browser import Page, end_group, wait_for  # noqa: E402
from tests.ports import free_control_port  # noqa: E402

SCENE = ROOT / "recipes" / "data" / "cell_scene.yaml"
POSE = ("20", "35", "75", "0", "40", "20")  # deg: the arm reaching forward over the table
SWING = ("-70", "30", "60", "0", "30", "0")  # deg: where the run's picture starts, swung to one side
# the notification a software-rendered page shows: not part of the view
DISMISS = """(() => { for (const el of document.querySelectorAll('div')) {
  if (el.childElementCount === 0 && el.textContent.startsWith('Software WebGL')) {
    let n = el; while (n && !n.querySelector('button')) n = n.parentElement;
    if (n) n.querySelector('button').click(); return true; } } return false; })()"""


def shoot(args: list[str], env: dict[str, str], out: Path, *wait_text: str,
          meanwhile: list[str] | None = None, still: str | None = None) -> None:
    if sys.argv[1:] and out.stem not in sys.argv[1:]:
        return
    """`lite6 ARGS` photographed once `wait_text` is on the page; `meanwhile`: a lite6 command
    line run from when the page is up until the picture is taken (then stopped); `still`: text
    the page must still show when the picture is taken."""
    port = free_control_port()
    proc = subprocess.Popen([sys.executable, "-m", "lite6cli", *args, "--port", str(port)], env=env,
                            stdout=subprocess.PIPE, text=True, cwd=ROOT, start_new_session=True)
    other = None
    try:
        url = proc.stdout.readline().split()[2]
        page = Page(url, width=1200, height=720)
        try:
            if meanwhile is not None:
                other = subprocess.Popen([sys.executable, "-m", "lite6cli", *meanwhile], env=env, cwd=ROOT,
                                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                         start_new_session=True)
            for text in wait_text:
                wait_for(lambda t=text: t in page.text() or None, 120, repr(text))
            wait_for(lambda: page.evaluate(DISMISS) or None, 60, "the notification")
            wait_for(lambda: "Software WebGL" not in page.text() or None, 60, "the notification to go")
            shots: list = []

            def settled():  # the same picture for 10 s: the labels' text is drawn late, in software
                shots.append(page.screenshot().tobytes())
                return True if len(shots) >= 6 and len(set(shots[-6:])) == 1 else None

            wait_for(settled, 240, "the page to settle", poll=2.0)
            page.screenshot().save(out)
            if still is not None and still not in page.text():
                raise SystemExit(f"{out.name}: {still!r} was no longer on the page")
        finally:
            page.close()
    finally:
        if other is not None:
            end_group(other)  # SIGTERM: the run stops the arm, as on Ctrl-C
        end_group(proc)
    print(f"wrote {out.relative_to(ROOT)}")


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        env = private_env(Path(tmp))
        with serving(4.0) as sim:
            for step in (["enable"], ["move", "joint", *POSE]):
                r = run_lite6(["-r", sim.target, *step], env)
                if r.returncode:
                    raise SystemExit(r.stderr)
            shown = " ".join(f"{float(v):.2f}" for v in POSE)
            scene = ["--scene", str(SCENE), "-r", sim.target]
            shoot([*scene, "view"], env, ROOT / "docs" / "view.png", shown)
            shoot([*scene, "view", "recipes/pick_and_place.yaml"], env, ROOT / "docs" / "view_recipe.png",
                  "rehearsal")
            # a run waiting at its third step, as long as the picture takes (its own 60 s would end it)
            waits = Path(tmp) / "wait_for_part.yaml"
            waits.write_text((ROOT / "recipes" / "rehearsal" / "wait_for_part.yaml").read_text()
                             .replace("timeout: 60", "timeout: 3600"))
            r = run_lite6(["-r", sim.target, "move", "joint", *SWING], env)  # its first move swings into view
            if r.returncode:
                raise SystemExit(r.stderr)
            shoot(["-r", sim.target, "view", str(waits)], env, ROOT / "docs" / "view_run.png",
                  "running (pid", "step 3 of 7: wait for controller input 2", meanwhile=["-r", sim.target, "run", str(waits)],
                  still="running (pid")

if __name__ == "__main__":
    main()
