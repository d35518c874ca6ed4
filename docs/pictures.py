"""Redraw the reference pictures README.md shows (run from the repository's top folder):

    .venv/bin/python docs/pictures.py

docs/pick_and_place.svg: `lite6 recipe plot recipes/pick_and_place.yaml`. docs/keepout_plot.png:
`lite6 --scene recipes/data/cell_scene.yaml recipe plot` of a joint move that sweeps the forearm
through the cell's post (SWEEP: the contact in red; the command exits 2). docs/log_plot.png:
`lite6 plot` of a log that `lite6 run --log` wrote of a square at 120 mm/s which switches two
controller outputs, on a private in-process simulator in real time (about 5 s). Nothing here
touches your own simulators: the state and config folders are temporary.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SQUARE = """\
version: 1
name: Square at 120 mm/s
defaults: {speed: 120, acc: 1200}
steps:
  - move_line: [250, -40, 200, 180, 0, 0]
  - gpio: {controller: 2, value: 1}
  - move_line: [300, -40, 200, 180, 0, 0]
  - gpio: {controller: 3, value: 1}
  - move_line: [300, 40, 200, 180, 0, 0]
  - gpio: {controller: 2, value: 0}
  - move_line: [250, 40, 200, 180, 0, 0]
  - gpio: {controller: 3, value: 0}
  - move_line: [250, -40, 200, 180, 0, 0]
"""


SWEEP = """\
version: 1
name: A sweep through the post
units: {angles: deg}
defaults: {speed: 60, acc: 600}
steps:
  - move_line: {to: {pose: [250, 0, 200, 180, 0, 0]}}
  - move_joint: {to: {joints: [-30, 20, 60, 0, 40, 0]}}
  - move_joint: {to: {joints: [90, 20, 60, 0, 40, 0]}}
"""


def lite6(env: dict[str, str], *args: str, cwd: Path = ROOT, ok: tuple[int, ...] = (0,)) -> None:
    code = subprocess.run([sys.executable, "-m", "lite6cli", *args], env=env, cwd=cwd).returncode
    if code not in ok:
        raise SystemExit(f"lite6 {' '.join(args)}: exit {code}")


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        env = {**os.environ, "XDG_STATE_HOME": str(work / "state"), "XDG_CONFIG_HOME": str(work / "config"),
               "LITE6_SIM_INPROCESS": "1", "LITE6_SIM_SPEED": "1"}
        lite6(env, "recipe", "plot", "recipes/pick_and_place.yaml", "-o", "docs/pick_and_place.svg")
        (work / "sweep.yaml").write_text(SWEEP)
        lite6(env, "--scene", str(ROOT / "recipes" / "data" / "cell_scene.yaml"), "recipe", "plot", "sweep.yaml",
              "-o", str(ROOT / "docs" / "keepout_plot.png"), cwd=work, ok=(2,))  # 2: the contact drawn
        (work / "square.yaml").write_text(SQUARE)
        lite6(env, "enable")
        lite6(env, "run", "square.yaml", "--log", "square.csv", "--log-fields", "joints,pose,tcp_speed,io",
              cwd=work)
        lite6(env, "plot", str(work / "square.csv"), "-o", str(ROOT / "docs" / "log_plot.png"))


if __name__ == "__main__":
    main()
