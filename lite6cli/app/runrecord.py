"""The step a running recipe is on, in a file `lite6 view RECIPE` reads (docs/DESIGN.md §3, "Files").

`lite6 run` (recipe/session.py) writes one small JSON record per recipe file and arm,
`$XDG_STATE_HOME/lite6/runs/<stem>-<tag>.json` (0600, in 0700 folders), each time the step the arm
is on changes, and once more when the run ends: the run's pid, the recipe's path and digest, the
target, the step (1-based) with its label, where it is and its path through loops, and `at`, the
motion step whose end the arm is going to (or last reached). Nothing listens: the view polls the
file, and a record whose pid is gone is a run that ended without a word (killed).

The file is replaced by a rename, so a reader never sees half of one; it is not synced to disk
(losing it in a power cut loses nothing: the checkpoint is what a stopped run continues from).
"""

from __future__ import annotations

import hashlib
import json
import os
import time
from collections.abc import Mapping
from typing import Any

from ..paths import process_alive, state_dir, write_atomically
from ..protocol.names import name_problem

FORMAT = 1


def record_path(environ: Mapping[str, str], recipe: str, target: str) -> str:
    """The record of a run of the recipe file `recipe` on `target` (`sim://NAME`, `tcp://HOST:PORT`)."""
    resolved = os.path.realpath(recipe)
    tag = hashlib.sha256(f"{resolved}\n{target}".encode()).hexdigest()[:10]
    stem = os.path.splitext(os.path.basename(resolved))[0]
    stem = stem if name_problem(stem) is None else "recipe"  # the tag keeps them apart
    return os.path.join(state_dir(environ, "runs"), f"{stem}-{tag}.json")


def write(path: str, data: Mapping[str, Any]) -> None:
    write_atomically(path, json.dumps({"format": FORMAT, **data, "written": time.time()}) + "\n",
                     durable=False)


def read(path: str) -> dict[str, Any] | None:
    """The record at `path`; None when there is none or it is not one (a reader never raises)."""
    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("format") != FORMAT or not isinstance(data.get("pid"), int):
        return None
    return data


def running(data: Mapping[str, Any]) -> bool:
    """Is the run the record describes still running (its state says so and its process lives)?"""
    return data.get("state") == "running" and process_alive(int(data["pid"]))


class Watcher:
    """The record at `path`, read again at each poll (a few hundred bytes, a few times a second:
    cheaper than being wrong when a rename reuses an inode within the file system's clock tick)."""

    def __init__(self, path: str) -> None:
        self.path = path
        self.data: dict[str, Any] | None = None

    def poll(self) -> bool:
        """True when the record changed since the last poll (appeared, was replaced, went away)."""
        data = read(self.path)
        changed = data != self.data
        self.data = data
        return changed
