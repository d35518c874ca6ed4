"""Saved poses: named joints and TCP pose, for the session and in the poses file.

The file ($XDG_STATE_HOME/lite6/poses.json) always holds degrees and mm,
whatever the session's units, so it reads the same tomorrow.
"""

from __future__ import annotations

import json
import re
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from ..errors import BadInput
from ..paths import write_atomically

_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_.-]{0,63}$")
# YAML 1.1 reads these as booleans or null: a pose with such a name would not survive a recipe
_YAML_WORDS = {"y", "yes", "n", "no", "true", "false", "on", "off", "null"}


def check_name(name: str) -> str:
    if not _NAME.match(name) or name.lower() in _YAML_WORDS:
        raise BadInput(f"pose name {name!r}: a letter or '_', then letters, digits, '_', '.' or '-' "
                       "(and not a YAML word such as on/off/yes/no/null)")
    return name


def _clean(v: float) -> float:
    r = round(float(v), 6)
    return 0.0 if r == 0 else r


def _wrap(deg: float) -> float:
    """An angle in (-180, 180]: the arm reports roll 180 as -180.00000x, which no range check accepts."""
    w = (float(deg) + 180.0) % 360.0 - 180.0
    return 180.0 if w <= -180.0 + 1e-6 else w


@dataclass
class Pose:
    joints: list[float]  # degrees
    pose: list[float]  # mm, degrees
    saved: str = ""

    def as_dict(self) -> dict:
        return {"joints": self.joints, "pose": self.pose, "saved": self.saved}


class PoseStore:
    """Poses by name; every change is written to the file (a warning if it cannot be)."""

    def __init__(self, path: Path, warn: Callable[[str], None]):
        self.path, self.warn = path, warn
        self.poses: dict[str, Pose] = {}
        self._load()

    def _load(self) -> None:
        if not self.path.exists():
            return
        try:
            data = json.loads(self.path.read_text())
            for name, p in data.get("poses", {}).items():
                self.poses[name] = Pose([float(v) for v in p["joints"]], [float(v) for v in p["pose"]],
                                        str(p.get("saved", "")))
        except (OSError, ValueError, KeyError, TypeError, AttributeError) as exc:
            self.warn(f"ignoring the poses file {self.path}: {exc}")

    def names(self) -> list[str]:
        return sorted(self.poses)

    def get(self, name: str) -> Pose:
        try:
            return self.poses[name]
        except KeyError:
            known = ", ".join(self.names()) or "none saved yet"
            raise BadInput(f"no pose named {name!r} (known: {known})",
                           hint="`:pose save NAME` stores where the arm is") from None

    def save(self, name: str, joints_deg: list[float], pose: list[float]) -> Pose:
        orientation = [_wrap(v) for v in pose[3:6]]
        p = Pose([_clean(v) for v in joints_deg], [_clean(v) for v in (*pose[:3], *orientation)],
                 time.strftime("%Y-%m-%dT%H:%M:%S"))
        self.poses[check_name(name)] = p
        self._write()
        return p

    def delete(self, name: str) -> None:
        self.get(name)
        del self.poses[name]
        self._write()

    def _write(self) -> None:
        text = json.dumps({"version": 1, "units": {"angles": "deg", "lengths": "mm"},
                           "poses": {n: p.as_dict() for n, p in sorted(self.poses.items())}}, indent=1)
        try:
            write_atomically(self.path, text + "\n")
        except OSError as exc:
            self.warn(f"cannot write the poses file {self.path}: {exc.strerror or exc}; "
                      "the pose is kept for this session only")
