"""The embedded default target `sim` / `sim://NAME`: the controller model in process.

Requests and replies are the same bytes as on TCP, handed over in memory.
The arm's state persists in $XDG_STATE_HOME/lite6/sim/NAME.json between
invocations; queued motion still pending at exit is completed (time passes
between commands) before the state is saved.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping
from pathlib import Path

from .clock import SimClock
from .controller import Controller, Session
from .reports import encode as encode_report
from .store import SimState, StateFileError, load_state, save_state, state_path

SPEED_ENV = "LITE6_SIM_SPEED"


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
    """The saved arm, or a freshly powered-on one (with a warning if the file was unusable)."""
    try:
        state = load_state(path)
    except StateFileError as exc:
        warn(f"{exc}; starting a freshly powered-on simulated arm")
        return SimState()
    return state or SimState()


class EmbeddedSim:
    def __init__(self, name: str = "default", speed: float | None = None,
                 environ: Mapping[str, str] | None = None, warn: Callable[[str], None] | None = None,
                 path: Path | None = None):
        self.name = name
        self.path = path or state_path(name, environ)
        self.warnings: list[str] = []
        state = open_state(self.path, warn or self.warnings.append)
        factor = speed if speed is not None else speed_from_env(environ)
        self.controller = Controller(state, SimClock(factor, start=state.sim_time),
                                     traj_dir=self.path.parent / f"{name}.traj")
        self.session = Session(send=self._unsolicited)
        self.pushed: list[bytes] = []  # feedback frames waiting for the client to read them
        self.closed = False

    def _unsolicited(self, frame: bytes) -> None:
        self.pushed.append(frame)

    def request(self, frame: bytes) -> bytes | None:
        """One request frame in, its reply out (None when the controller stays silent)."""
        return self.controller.handle_frame(frame, self.session)

    def report(self, stream: str = "rich") -> bytes:
        self.controller.advance()
        return encode_report(self.controller, stream)

    def trajectory_names(self) -> list[str]:
        """The trajectories this arm has saved: in its state, and as files in its directory."""
        ctl = self.controller
        names = set(ctl.s.trajectories)
        if ctl.traj_dir is not None and ctl.traj_dir.is_dir():
            names.update(p.name for p in ctl.traj_dir.iterdir() if p.is_file())
        return sorted(names)

    def save(self) -> None:
        save_state(self.controller.s, self.path)

    def close(self) -> None:
        """Finish pending motion, then save the arm's state."""
        if self.closed:
            return
        self.closed = True
        self.controller.advance()
        self.controller.run_until_idle()
        self.save()


def reset(name: str = "default", environ: Mapping[str, str] | None = None) -> Path:
    """Restore a freshly powered-on arm."""
    path = state_path(name, environ)
    save_state(SimState(), path)
    return path
