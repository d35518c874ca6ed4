"""Trajectories on the controller: record, save and load by name, play (what `lite6 traj` and a
recipe's `traj:` step both do).

Saving and loading run in the background on the controller; GET_TRAJ_RW_STATUS says when they
are done. Playback puts the arm in mode 11 (docs/PROTOCOL.md §15.13): after it, the caller sets
position mode again.
"""

from __future__ import annotations

import time

from ..client.arm import Arm
from ..errors import BadInput, ControllerError
from ..protocol.names import name_problem

STATUS = {0: "idle", 1: "loading", 2: "load ok", 3: "load failed", 4: "saving", 5: "save ok", 6: "save failed"}
LOAD_OK, LOAD_FAILED, SAVE_OK, SAVE_FAILED = 2, 3, 5, 6
SPEEDS = (1, 2, 4)  # the playback speed factors the controller takes
MAX_TIMES = 1000
STATUS_TIMEOUT = 10.0  # s a save or a load may take
SUFFIX = ".traj"


def file_name(name: str) -> str:
    """The file a save or a load of `name` names: `name` with `.traj` added unless it ends so, as
    the SDK's save_record_trajectory and load_trajectory add it (`pick` and `pick.traj` are one)."""
    check_name(name)
    return check_name(name if name.endswith(SUFFIX) else name + SUFFIX)  # the whole name: 80 at most


def check_name(name: str) -> str:
    """A trajectory name the controller stores as a file: one plain file name (protocol/names.py)
    of letters, digits, '.', '_' or '-'; BadInput (exit 2, nothing sent) otherwise."""
    problem = name_problem(name)
    if problem is not None:
        raise BadInput(f"trajectory name {name!r} {problem}: a trajectory is saved as a file of that name")
    if not all(c.isalnum() or c in "._-" for c in name):
        raise BadInput(f"trajectory name {name!r}: 1-80 letters, digits, '.', '_' or '-'")
    return name


def check_play(times: int, speed: int) -> None:
    if not 1 <= times <= MAX_TIMES:
        raise BadInput(f"times = {times} is outside the allowed range 1 .. {MAX_TIMES}")
    if speed not in SPEEDS:
        raise BadInput(f"speed = {speed} is not a playback speed factor (1, 2 or 4)")


def record(arm: Arm, on: bool) -> None:
    arm.call("set_traj_record", {"on": 1 if on else 0})


def record_seconds(arm: Arm) -> float:
    """The seconds recorded: during a recording and after it, before saving (fw >= 2.4.0)."""
    from ..protocol import common

    raw = arm.call("get_common_info", {"info_type": common.RECORD_SECONDS})["value"]
    return round(common.decode_record_seconds(bytes(raw).ljust(4, b"\0")), 3)


def wait_status(arm: Arm, ok: int, failed: int) -> int:
    deadline = time.monotonic() + STATUS_TIMEOUT
    while True:
        status = arm.call("get_traj_rw_status")["status"]
        if status in (ok, failed) or arm.dry_run or time.monotonic() > deadline:
            return status
        time.sleep(0.1)


def save(arm: Arm, name: str) -> int:
    """Save the last recording as `name` (file_name: `.traj` added); the final status. ControllerError
    when nothing was recorded."""
    arm.call("save_traj", {"filename": file_name(name)})
    status = wait_status(arm, SAVE_OK, SAVE_FAILED)
    if status == SAVE_FAILED:
        raise ControllerError("saving failed: nothing was recorded", hint="`lite6 traj record start` first")
    return status


def load(arm: Arm, name: str) -> int:
    """Load `name` (file_name: `.traj` added) for playback; the final status. ControllerError when the
    controller has no such one."""
    arm.call("load_traj", {"filename": file_name(name)})
    status = wait_status(arm, LOAD_OK, LOAD_FAILED)
    if status == LOAD_FAILED:
        raise ControllerError(f"no trajectory named {name!r} on the controller")
    return status


def play(arm: Arm, times: int, speed: int) -> None:
    """Queue the loaded trajectory's playback (the arm goes to mode 11)."""
    check_play(times, speed)
    arm.move("play_traj", {"times": times, "speed_factor": speed})


def loaded_samples(arm: Arm) -> list[list[float]] | None:
    """The joint samples (rad) of the trajectory loaded on `arm`'s target, for the keep-out check
    of a playback (app/scene.py): a lite6 simulator gives them over its admin channel (in process,
    or its admin port on loopback; [] when none is loaded). A controller keeps them to itself:
    neither its protocol nor its Studio service hands a trajectory's samples out (None)."""
    request = {"loaded_trajectory": True}
    transport = arm.conn.transport
    try:
        if hasattr(transport, "admin"):  # the in-process simulator
            reply = transport.admin(request)
        elif getattr(transport, "host", None) in ("127.0.0.1", "localhost", "::1"):
            from ..sim.admin_client import admin_request

            reply = admin_request("127.0.0.1", int(getattr(transport, "port", 0)), request, timeout=2.0)
        else:
            return None
    except (OSError, ValueError):  # no admin port: a controller, or another program
        return None
    if not isinstance(reply, dict) or not reply.get("ok") or "samples" not in reply:
        return None
    return [[float(v) for v in row[:6]] for row in reply["samples"] or []]
