"""Redraw the reference pictures README.md shows (run from the repository's top folder):

    .venv/bin/python docs/pictures.py

docs/pick_and_place.svg: `lite6 recipe plot recipes/pick_and_place.yaml`. docs/log_plot.png:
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


def lite6(env: dict[str, str], *args: str, cwd: Path = ROOT) -> None:
    subprocess.run([sys.executable, "-m", "lite6cli", *args], env=env, cwd=cwd, check=True)


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        env = {**os.environ, "XDG_STATE_HOME": str(work / "state"), "XDG_CONFIG_HOME": str(work / "config"),
               "LITE6_SIM_INPROCESS": "1", "LITE6_SIM_SPEED": "1"}
        lite6(env, "recipe", "plot", "recipes/pick_and_place.yaml", "-o", "docs/pick_and_place.svg")
        (work / "square.yaml").write_text(SQUARE)
        lite6(env, "enable")
        lite6(env, "run", "square.yaml", "--log", "square.csv", "--log-fields", "joints,pose,tcp_speed,io",
              cwd=work)
        lite6(env, "plot", str(work / "square.csv"), "-o", str(ROOT / "docs" / "log_plot.png"))


if __name__ == "__main__":
    main()
