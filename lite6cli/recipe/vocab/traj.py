"""traj: record, save, load and play the controller's trajectories (app/trajectory.py, as `lite6 traj`).

`{play: NAME, times: N, speed: 1|2|4}` loads NAME and plays it N times; the arm is in mode 11
meanwhile and in position mode again after it. `{record: on|off}`, `{save: NAME}`, `{load: NAME}`.
A trajectory saved on the controller beforehand is not on `recipe check`'s throwaway simulator:
the rehearsal skips its playback and says so.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ...app import trajectory as T
from ...errors import ControllerError
from .. import fields as F
from ..actions import Context
from ..loader import Node, Scalar
from ..model import Op
from ..vocabulary import NOT_RECORDABLE, Action, instant, register

if TYPE_CHECKING:
    from ..validate import Expander, Frame

WHAT = ("play", "record", "save", "load")


def read_traj(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    p = x.problems
    m = F.mapping(p, node, "traj", (), (*WHAT, "times", "speed"))
    if m is None:
        return
    kinds = [k for k in WHAT if k in m.entries]
    if len(kinds) != 1:
        p.add(m.mark, "traj does one of play: NAME, record: on|off, save: NAME, load: NAME")
        return
    kind, value = kinds[0], m.get(kinds[0])
    for option in ("times", "speed"):
        if option in m.entries and kind != "play":
            p.add(m.entries[option][0].mark, f"{option} belongs to play:")
            return
    if kind == "record":
        on = F.switch(p, value, "record")
        if on is not None:
            x.emit(frame, Op("traj", {"record": on}, key.mark, f"traj record {'on' if on else 'off'}"))
        return
    name = F.text(p, value, kind)
    name = F.checked(p, value.mark, T.check_name, name) if name is not None else None
    if kind != "play":
        if name is not None:
            x.emit(frame, Op("traj", {kind: name}, key.mark, f"traj {kind} {name}"))
        return
    times = F.integer(p, m.get("times"), frame.scope, "times", 1, T.MAX_TIMES) if "times" in m.entries else 1
    speed = F.integer(p, m.get("speed"), frame.scope, "speed") if "speed" in m.entries else 1
    if speed is not None and speed not in T.SPEEDS:
        p.add(m.get("speed").mark, f"speed = {speed} is not a playback speed factor (1, 2 or 4)")
        return
    if name is not None and times is not None and speed is not None:
        x.emit(frame, Op("traj", {"play": name, "times": times, "speed": speed}, key.mark,
                         f"traj play {name} x{times}" + (f" at {speed}x" if speed != 1 else "")))


def traj(ctx: Context, op: Op) -> None:
    a, arm = op.args, ctx.arm
    if "record" in a:
        T.record(arm, a["record"])
    elif "save" in a:
        T.save(arm, a["save"])
    elif "load" in a:
        T.load(arm, a["load"])
    else:
        try:
            T.load(arm, a["play"])
        except ControllerError:
            if not ctx.simulated:
                raise
            ctx.note(f"{op.where}: the trajectory {a['play']!r} is on the controller, not on the rehearsal's "
                     "simulator: its playback was skipped (and not timed)")
            return
        T.play(arm, a["times"], a["speed"])
        ctx.wait()
        arm.set_mode(0)  # playback leaves the arm in mode 11 (docs/PROTOCOL.md §15.13)
        ctx.planned = None  # where the arm is now, only the arm knows


# the executor waits for a playback itself; the shell records no trajectories
register(Action("traj", read_traj, traj, instant, queued=False, motion=False, write=NOT_RECORDABLE))
