"""Trajectory recording, save/load by name, playback (61-65)."""

from __future__ import annotations

import json
import re

from ...protocol.names import name_problem
from .. import motion
from ..dispatch import Refused, Warn, handles

# status codes of GET_TRAJ_RW_STATUS
IDLE, LOADING, LOAD_OK, LOAD_FAILED, SAVING, SAVE_OK, SAVE_FAILED = range(7)
_NAME = re.compile(r"^[\w.\-]{1,80}$")


def _name(raw: str) -> str:
    """The file name field, its NUL padding cut; a name that is no plain file name is refused
    (protocol/names.py: `.`, `..`, separators, control characters, too long)."""
    name = raw.split("\x00", 1)[0].strip()
    problem = name_problem(name)
    if problem is not None or not _NAME.match(name):
        raise Warn(12, f"bad trajectory name {name!r}" + (f": it {problem}" if problem else ""))
    return name


SUCCESS, FAILURE = 0, 1  # an "other command" feedback's code


def _finished(ctl, call, code: int) -> None:
    """The "other command finished" feedback (type 64) the SDKs wait for after SAVE_TRAJ and
    LOAD_TRAJ (they ask for it through 254 around the request; docs/PROTOCOL.md §5.4)."""
    task = motion.Task(call.origin)
    task.register = call.register
    ctl.feedback(task, motion.OTHER_FINISH, code)


@handles("set_traj_record")
def set_traj_record(ctl, p, call):
    if p["on"]:
        ctl.recording = []
    elif ctl.recording is not None:
        ctl.last_recording = ctl.recording
        ctl.recording = None


@handles("save_traj")
def save_traj(ctl, p, call):
    name = _name(p["filename"])
    samples = ctl.last_recording or ctl.recording
    if not samples:
        ctl.traj_status = SAVE_FAILED
        _finished(ctl, call, FAILURE)
        return
    ctl.s.trajectories[name] = [list(q) for q in samples]
    if ctl.traj_dir is not None:
        path = ctl.traj_dir / name
        from ...paths import open_private

        try:
            with open_private(path) as fh:  # 0600 in a 0700 folder, as every file kept for the user
                fh.write(json.dumps({"period": motion.TICK, "joints": ctl.s.trajectories[name]}))
        except OSError:  # a full disk, a folder of that name: the save failed, as a controller says
            ctl.s.trajectories.pop(name, None)
            ctl.traj_status = SAVE_FAILED
            return
    ctl.traj_status = SAVE_OK
    _finished(ctl, call, SUCCESS)


@handles("load_traj")
def load_traj(ctl, p, call):
    name = _name(p["filename"])
    samples = ctl.s.trajectories.get(name)
    if samples is None and ctl.traj_dir is not None and (ctl.traj_dir / name).is_file():
        try:
            samples = json.loads((ctl.traj_dir / name).read_text())["joints"]
        except (OSError, ValueError, KeyError, TypeError):
            samples = None
    if not samples:
        ctl.traj_status = LOAD_FAILED
        _finished(ctl, call, FAILURE)
        return
    ctl.loaded_trajectory = samples
    ctl.traj_status = LOAD_OK
    _finished(ctl, call, SUCCESS)


@handles("get_traj_rw_status")
def get_traj_rw_status(ctl, p, call):
    return {"status": ctl.traj_status}


@handles("play_traj")
def play_traj(ctl, p, call):
    samples = ctl.loaded_trajectory
    if not samples:
        raise Warn(12, "no trajectory loaded")
    if not ctl.ready or ctl.s.mode not in (0, motion.PLAYBACK_MODE):
        raise Refused("not ready to play")
    times = p["times"] if p["times"] > 0 else 1
    factor = p.get("speed_factor", 1)
    if factor not in (1, 2, 4):
        raise Warn(12, "speed factor is 1, 2 or 4")
    task = motion.PlaybackTask(samples, times, factor)
    task.origin = call.origin
    ctl.enqueue(task)
