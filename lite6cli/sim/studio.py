"""The simulator's Studio HTTP API: the trajectory list and delete the SDK asks a controller's
Studio service for (docs/PROTOCOL.md §17), over the trajectories SAVE_TRAJ stored, and the
mounting angles (Studio keeps the angles it was given; the simulator works them out from the
gravity direction it holds, the rotation 0 when untilted).

`answer` is the whole API, bytes in and out; server.py serves it on the shifted Studio port,
sim/embedded.py answers it in place for the in-process simulator.
"""

from __future__ import annotations

import json
import math

from ..protocol import studio
from ..protocol.names import name_problem
from ..protocol.units import gravity_mount
from . import motion
from .guard import loads
from .model import Controller


def trajectory_names(ctl: Controller) -> list[str]:
    """Trajectories this arm saved: in its state, and as files in its directory."""
    names = set(ctl.s.trajectories)
    if ctl.traj_dir is not None and ctl.traj_dir.is_dir():
        names.update(p.name for p in ctl.traj_dir.iterdir() if p.is_file())
    return sorted(n for n in names if name_problem(n) is None)  # one left by an older version: not listed


def _seconds(ctl: Controller, name: str) -> float:
    samples, period = ctl.s.trajectories.get(name), motion.TICK
    if samples is None and ctl.traj_dir is not None:
        try:
            saved = json.loads((ctl.traj_dir / name).read_text())
            samples, period = saved["joints"], float(saved.get("period", motion.TICK))
        except (OSError, ValueError, KeyError, TypeError):
            samples = []
    return len(samples or ()) * period


def _delete(ctl: Controller, name: str) -> bool:
    if name_problem(name) is not None:
        return False  # a path sent raw (`..`, `a/b`) names no trajectory: nothing is touched
    found = ctl.s.trajectories.pop(name, None) is not None
    if ctl.traj_dir is not None:
        path = ctl.traj_dir / name
        if path.is_file():
            path.unlink()
            found = True
    if found:
        ctl.changed()
    return found


def answer(ctl: Controller, path: str, body: bytes) -> tuple[int, bytes]:
    """(HTTP status, JSON reply) for a POST of `body` to `path`."""
    try:
        req = loads(body)
    except (UnicodeDecodeError, ValueError):
        return 400, b'{"code": 1, "data": "not JSON"}'
    cmd = req.get("cmd") if isinstance(req, dict) else None
    if path == studio.LIST_PATH and cmd == studio.LIST_CMD:
        items = [{"name": n, "count": round(_seconds(ctl, n) * studio.SAMPLES_PER_SECOND)}
                 for n in trajectory_names(ctl)]
        return 200, json.dumps({"res": [0, items]}).encode()
    if path == studio.API_PATH and cmd == studio.DELETE_CMD:
        args = req.get("args")
        first = args[0] if isinstance(args, list) and args else None
        name = first.get("filename") if isinstance(first, dict) else None
        if not isinstance(name, str) or not _delete(ctl, name):
            return 200, json.dumps({"code": 1, "data": f"no trajectory named {name!r}"}).encode()
        return 200, json.dumps({"code": 0, "data": name}).encode()
    if path == studio.API_PATH and cmd == studio.MOUNT_CMD:
        tilt, rotation = gravity_mount(ctl.s.settings.gravity_direction)
        return 200, json.dumps({"code": 0, "data": [round(math.degrees(tilt), 4),
                                                    round(math.degrees(rotation), 4)]}).encode()
    return 404, json.dumps({"code": 1, "data": f"unknown command {cmd!r} at {path}"}).encode()
