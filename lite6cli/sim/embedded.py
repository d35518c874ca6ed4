"""The in-process simulator: the controller model in this process (tests, `recipe check`, and `sim`
where no background simulator can start, docs/DESIGN.md §3).

Requests and replies are the same bytes as on TCP, handed over in memory.
The arm's state persists in $XDG_STATE_HOME/lite6/sim/NAME.json between
invocations; queued motion still pending at exit is completed (time passes
between commands) before the state is saved.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .clock import ManualClock, SimClock
from .model import TICK, Controller
from .motion import SleepTask
from .reports import encode as encode_report
from .store import (
    SimState,
    StateFileError,
    load_state,
    remove_stale_temporaries,
    save_state,
    serials_for,
    set_aside,
    state_path,
)
from .wire import Session, handle_frame

SPEED_ENV = "LITE6_SIM_SPEED"
MAX_RUN_SECONDS = 24 * 3600.0  # run_until_idle's default limit: a simulated day
AHEAD = 2500  # ticks of a move computed at once (10 s)


def speed_from_env(environ: Mapping[str, str] | None = None, default: float = 1.0) -> float:
    raw = (os.environ if environ is None else environ).get(SPEED_ENV)
    if not raw:
        return default
    try:
        value = float(raw)
    except ValueError:
        raise ValueError(f"{SPEED_ENV}={raw!r} is not a number") from None
    if not value > 0:
        raise ValueError(f"{SPEED_ENV} must be positive")
    return value


def open_state(path: Path, warn: Callable[[str], None]) -> SimState:
    """The saved arm, or a freshly powered-on one.

    A file unusable in any way (syntax, types, ranges: sim/store.py) is renamed aside with a
    warning; temporaries left by an interrupted save are removed.
    """
    remove_stale_temporaries(path)
    try:
        state = load_state(path)
    except StateFileError as exc:
        try:
            note = f"; set aside as {set_aside(path).name}"
        except OSError:
            note = ""
        warn(f"{exc}{note}; starting a freshly powered-on simulated arm")
        return SimState()
    return state or SimState()


def _skip_pause(ctl: Controller, most: float) -> float:
    """In a queued pause with nothing else going on (no pending IO, no recording, still arm):
    move its clock on to two ticks before the end, at most `most` seconds; how far it moved.
    A rehearsal then takes no longer for `wait: 3600` than for `wait: 1`."""
    task = ctl.current
    if (not isinstance(task, SleepTask) or ctl.recording is not None or any(ctl.velocity)
            or any(p.fire_at >= 0 for p in ctl.pending_io)):
        return 0.0
    ticks = min(math.floor((task.seconds - task.elapsed) / TICK), math.floor(most / TICK)) - 2
    if ticks <= 0:
        return 0.0
    dt = ticks * TICK
    task.elapsed += dt
    ctl.tick_time += dt
    ctl.s.sim_time = ctl.tick_time
    return dt


class EmbeddedSim:
    """The controller model in process, speaking the same bytes as on TCP.

    By default the arm is the saved one (``$XDG_STATE_HOME/lite6/sim/NAME.json``, or ``path``)
    on a real-time clock scaled by ``speed`` (default LITE6_SIM_SPEED or 1), and ``close()``
    finishes pending motion and saves it. Options for throwaway runs (``recipe check``, tests):
    ``state`` starts from that arm instead of the saved one; ``clock`` replaces the real-time
    clock (a ``ManualClock`` moves only in ``run_until_idle``); ``persist=False`` reads and
    writes no file at all.
    """

    def __init__(self, name: str = "default", speed: float | None = None,
                 environ: Mapping[str, str] | None = None, warn: Callable[[str], None] | None = None,
                 path: Path | None = None, *, state: SimState | None = None,
                 clock: SimClock | ManualClock | None = None, persist: bool = True):
        self.name = name
        self.persist = persist
        self.path = (path or state_path(name, environ)) if persist else None
        self.warnings: list[str] = []
        if clock is None and speed is None:
            speed = speed_from_env(environ)  # a bad setting fails before any file is read
        if state is None:
            state = open_state(self.path, warn or self.warnings.append) if self.path else SimState()
        self.clock = clock if clock is not None else SimClock(speed, start=state.sim_time)
        self.controller = Controller(state, self.clock, traj_dir=traj_dir_for(self.path) if self.path else None)
        self.controller.serials = serials_for(name)
        self.session = Session(send=self._unsolicited)
        self.pushed: list[bytes] = []  # feedback frames waiting for the client to read them
        self.closed = False

    @classmethod
    def throwaway(cls, joints: Sequence[float] | None = None, name: str = "check") -> EmbeddedSim:
        """A freshly powered-on arm in memory (at `joints`, radians, if given) on a ManualClock,
        saved nowhere: `recipe check`'s rehearsal."""
        state = SimState() if joints is None else SimState(joints=tuple(float(q) for q in joints))
        return cls(name, state=state, clock=ManualClock(), persist=False)

    def _unsolicited(self, frame: bytes) -> None:
        self.pushed.append(frame)

    def request(self, frame: bytes) -> bytes | None:
        """One request frame in, its reply out (None when the controller stays silent)."""
        return handle_frame(self.controller, frame, self.session)

    def admin(self, request: dict) -> dict:
        """One admin-channel request (sim/admin.py), answered in place."""
        from .admin import handle

        try:
            return handle(self.controller, request)
        except (ValueError, TypeError) as exc:
            return {"ok": False, "error": str(exc)}

    def studio(self, path: str, body: bytes) -> tuple[int, bytes]:
        """One POST to the Studio HTTP API (sim/studio.py), answered in place."""
        from .studio import answer

        self.controller.advance()
        return answer(self.controller, path, body)

    def report(self, stream: str = "rich") -> bytes:
        self.controller.advance()
        return encode_report(self.controller, stream)

    # -- the in-process interface (docs/ARCHITECTURE.md §1): what a caller above sim/ driving
    # simulated time may use; everything else here (controller, clock, session) is the simulator's own
    @property
    def now(self) -> float:
        """Simulated seconds on the simulator's clock."""
        return self.clock.now()

    @property
    def arm_state(self) -> int:
        """The state number (docs/PROTOCOL.md §8.1): 1 moving, 2 sleeping, 4 stopped..."""
        return self.controller.s.state

    @property
    def error_code(self) -> int:
        return self.controller.s.error_code

    def set_scene(self, scene: Any) -> None:
        """Keep-out volumes (kinematics.keepout.Scene, or None): a move reaching one stops with
        error 31, as `sim serve --scene` does (docs/KINEMATICS.md §8)."""
        self.controller.scene = scene if scene is not None and scene.objects else None
        self.controller.scene_checked_at = None

    @property
    def last_contact(self) -> Any:
        """Where a move last stopped on the scene (kinematics.keepout.Contact), or None."""
        return self.controller.last_contact

    @property
    def cmdnum(self) -> int:
        """Motion commands queued or running."""
        return self.controller.cmdnum

    @property
    def joints(self) -> tuple[float, ...]:
        """The joint angles now (rad)."""
        return self.controller.s.joints

    def tcp_pose(self) -> list[float]:
        """The TCP pose as the controller reports it (mm, rad; user frame, TCP offset applied)."""
        return self.controller.tcp_pose()

    def run_for(self, seconds: float) -> None:
        """Move a manual clock on by `seconds`, then let the controller catch up with it (what is
        due runs: motion, queued IO, scheduled inputs). The caller picks the step: one control
        tick (TICK) to sample the path, or a whole wait at once."""
        clock = self.clock
        if not isinstance(clock, ManualClock):
            raise TypeError("run_for moves a ManualClock (EmbeddedSim(clock=ManualClock()))")
        clock.advance(seconds)
        self.controller.advance()

    def set_input(self, kind: str, pin: int, level: int) -> None:
        """Hold input `pin` of the controller's (kind "controller") or the tool's (kind "tool")
        digital inputs at `level`, as a wired sensor would: the rehearsal's `--input`."""
        if kind not in ("controller", "tool") or not 0 <= pin < 16:
            raise ValueError(f"no digital input {kind} {pin}")
        io, bit = self.controller.s.io, 1 << pin
        if kind == "controller":
            io.controller_inputs = (io.controller_inputs & ~bit) | (bit if level else 0)
        else:
            io.tool_inputs = (io.tool_inputs & ~bit) | (bit if level else 0)

    @property
    def inputs_pending(self) -> bool:
        """Does a scheduled input (an admin `script` or `after`) still wait for its time?"""
        return bool(self.controller.scheduled)

    def run_until_idle(self, on_progress: Callable[[], None] | None = None,
                       limit: float = MAX_RUN_SECONDS, on_tick: Callable[[], None] | None = None,
                       on_moves: Callable[[list[float], np.ndarray], None] | None = None) -> bool:
        """Step a manual clock one control tick at a time until the queued motion is done.

        Stops early when the arm faults or stops (see ``error_code`` / ``arm_state``), or after
        ``limit`` simulated seconds. ``on_progress()`` is called whenever the number of queued
        commands changes, ``on_tick()`` after every round of one control tick. With ``on_moves``
        (or with neither), a stretch of a move in which nothing else happens is computed at once
        (Controller.steady_ticks), and for its rounds ``on_moves(times, joints)`` is told, instead
        of ``on_tick``, the clock after each and the joints (rows) it ended on: a rehearsal
        sampling the path. True when the queue finished, False when it stopped early.
        """
        clock = self.clock
        if not isinstance(clock, ManualClock):
            raise TypeError("run_until_idle steps a ManualClock (EmbeddedSim(clock=ManualClock()))")
        ctl = self.controller
        deadline = clock.now() + limit
        count = ctl.cmdnum
        while True:
            if ctl.s.error_code or ctl.s.state in (4, 5):
                return False
            if not (ctl.cmdnum or ctl.s.state == 1):
                return True
            if ctl.cmdnum != count:
                count = ctl.cmdnum
                if on_progress is not None:
                    on_progress()
            if clock.now() > deadline:
                return False
            clock.advance(_skip_pause(ctl, deadline - clock.now() + TICK))
            if (on_tick is None or on_moves is not None) and self._run_steady(deadline, on_moves):
                continue
            clock.advance(TICK)
            ctl.advance()
            if on_tick is not None:
                on_tick()

    def _run_steady(self, deadline: float, on_moves) -> bool:
        """As many rounds of run_until_idle's loop as a steady stretch of the move fills (the same
        clock sums, so the same ticks in each round); False when there is none."""
        ctl, clock = self.controller, self.clock
        plan = ctl.steady_ticks(AHEAD)
        if plan is None:
            return False
        times, rows = plan
        t, tick_time, used = clock.t, ctl.tick_time, 0
        seen: list[float] = []  # the clock after each round that ran a tick
        last: list[int] = []  # the row that round ended on
        while t <= deadline:
            after, ran = t + TICK, 0
            tt = tick_time
            while after - tt >= TICK:  # Controller.advance's test
                tt += TICK
                ran += 1
            if used + ran > len(rows):
                break
            t, tick_time, used = after, tt, used + ran
            if ran:
                seen.append(t)
                last.append(used - 1)
        if not used:
            return False
        clock.t = t
        ctl.take_ticks(times[:used], rows[:used])
        if on_moves is not None and seen:
            on_moves(seen, rows[last])
        return True

    def tcp_poses(self, joints: np.ndarray) -> np.ndarray:
        """tcp_pose() of each row of joint angles (N, 6) at once."""
        return self.controller.tcp_poses(joints)

    def save(self) -> None:
        """Write the arm's state to its file (nothing when persist=False)."""
        if self.path is not None:
            save_state(self.controller.s, self.path)

    def close(self) -> None:
        """Finish pending motion, then save the arm's state (a throwaway arm is just dropped)."""
        if self.closed:
            return
        self.closed = True
        if not self.persist:
            return
        self.controller.advance()
        self.controller.run_until_idle()
        self.save()


def traj_dir_for(path: Path) -> Path:
    """Where SAVE_TRAJ files of the arm saved at `path` go: NAME.traj beside NAME.json."""
    return path.parent / (path.stem + ".traj")


def reset(name: str = "default", environ: Mapping[str, str] | None = None) -> Path:
    """Restore a freshly powered-on arm."""
    path = state_path(name, environ)
    save_state(SimState(), path)
    return path
