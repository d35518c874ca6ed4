"""`arm.trajectory`: record joint samples, save and load them by name, play them back
(the controller's own recorder, as `lite6 traj` and a recipe's `traj:` step use it: app/trajectory.py)."""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

from .errors import translated

if TYPE_CHECKING:
    from .arm import Arm
    from .motion import Motion

UNKNOWN_LENGTH = 300.0  # s per play assumed for the default timeout when the controller lists no length


class Trajectory:
    def __init__(self, arm: Arm) -> None:
        self._arm = arm
        self.loaded: str | None = None

    def start_recording(self) -> None:
        """The controller records joint samples (100 Hz) until stop_recording()."""
        from ..app import trajectory as T

        with translated():
            T.record(self._arm._client, True)

    def stop_recording(self) -> None:
        from ..app import trajectory as T

        with translated():
            T.record(self._arm._client, False)

    def save(self, name: str) -> None:
        """Save the last recording as `name` on the controller."""
        from ..app import trajectory as T

        with translated():
            T.save(self._arm._client, name)

    def load(self, name: str) -> None:
        """Load `name` for play()."""
        from ..app import trajectory as T

        with translated():
            T.load(self._arm._client, name)
            self.loaded = name

    def _seconds(self) -> float:
        """How long the loaded trajectory plays once, as the controller lists it (or a guess)."""
        try:
            for item in self._arm._client.trajectories():
                if item.get("name") == self.loaded:
                    return float(item["seconds"])
        except Exception:  # a controller without the Studio listing: the guess
            pass
        return UNKNOWN_LENGTH

    def play(self, times: int = 1, speed: int = 1, *, wait: bool = True, timeout: float | None = None) -> Motion:
        """Play the loaded trajectory `times` times at speed factor 1, 2 or 4. The arm is in mode
        11 meanwhile; a waited play sets position mode (0) again after it."""
        from ..app import trajectory as T
        from .motion import Motion

        arm = self._arm
        with translated():
            if isinstance(times, bool) or not isinstance(times, int) or isinstance(speed, bool) \
                    or not isinstance(speed, int):
                from .errors import UsageError

                raise UsageError(f"times and speed are whole numbers, not {times!r}, {speed!r}")
            T.check_play(times, speed)
            expected = self._seconds() * times / speed
            T.play(arm._client, times, speed)
        arm._sent += 1
        arm._expected_end = max(time.monotonic(), arm._expected_end) + expected
        arm._shared.live.add(arm._sent)
        motion = Motion(arm, arm._sent, None, arm._expected_end, False)
        if wait:
            motion.wait(timeout)
            with translated():
                arm._client.set_mode(0)  # playback leaves mode 11 behind (docs/PROTOCOL.md §15.13)
        return motion
