"""Streams: decoded reports, servo mode at a steady rate, a report log beside a script.

Each is a context manager, so a `with` block ends it (and the report socket) whatever happens.
The pacing is the CLI's `servo stream` pacer and the log is `lite6 log`'s recorder (app/reportlog.py).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator
from types import TracebackType
from typing import TYPE_CHECKING, Any

from ..app import values as A
from ..protocol.units import Range
from .errors import UsageError, translated
from .pose import Joints, Pose

if TYPE_CHECKING:
    from ..client.streaming import Pacer
    from .arm import Arm

STREAMS = ("develop", "normal", "rich")


class Report:
    """One report in the user's units. `raw` is the decoded report in wire units (mm, rad)."""

    __slots__ = ("stream", "state", "mode", "cmdnum", "joints", "pose", "error_code", "warn_code", "raw")

    def __init__(self, raw: Any) -> None:  # a protocol.reports.Report (a Record: its fields are untyped)
        self.raw = raw
        self.stream: str = raw.stream
        self.state: int = raw.state
        self.mode: int = raw.mode
        self.cmdnum: int = raw.cmdnum
        self.joints = Joints.of(math.degrees(v) for v in raw.joints[:6])
        self.pose = Pose.of(A.pose_from_wire(A.DEGREES, raw.pose))
        self.error_code: int = raw.error_code
        self.warn_code: int = raw.warn_code

    def __repr__(self) -> str:
        return f"Report({self.stream}, state={self.state}, pose={self.pose!r})"


class Reports:
    """`with arm.reports("develop") as r: for rep in r: ...`: reports as the controller sends
    them (develop ~100 Hz, normal/rich ~5 Hz); `count` ends it after that many."""

    def __init__(self, arm: Arm, stream: str, count: int | None) -> None:
        if stream not in STREAMS:
            raise UsageError(f"no report stream {stream!r}: choose {', '.join(STREAMS)}")
        if count is not None and (isinstance(count, bool) or not isinstance(count, int) or count < 1):
            raise UsageError(f"count = {count!r}: a whole number of reports, at least 1")
        self._arm, self._stream, self._count = arm, stream, count
        self._frames: Iterator[bytes] | None = None

    def __enter__(self) -> Reports:
        with translated():
            self._frames = iter(self._arm._client.reports(self._stream, self._count))
        return self

    def __iter__(self) -> Iterator[Report]:
        from ..protocol.reports import decode_report

        if self._frames is None:
            self.__enter__()
        assert self._frames is not None
        with translated():
            for frame in self._frames:
                yield Report(decode_report(frame))

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        close = getattr(self._frames, "close", None)
        if close is not None:
            close()  # the report socket
        self._frames = None


class ServoStream:
    """Servo mode (1) for the with-block. `send(target)` checks the target like any move (joint
    limits, workspace), waits for its slot at `rate` per second and sends it; `jitter` is the
    pacing so far. Leaving the block goes back to position mode (0), ready; an exception in it
    stops the arm first."""

    def __init__(self, arm: Arm, rate: float, kind: str) -> None:
        with translated():
            if kind not in ("joints", "pose"):
                raise UsageError(f"kind = {kind!r}: servo targets are 'joints' or 'pose'")
            self.rate = A.check(Range(1.0, 1000.0, "Hz"), "rate", float(rate))
        self._arm, self.kind = arm, kind
        self._pacer: Pacer | None = None
        self.sent = 0

    def __enter__(self) -> ServoStream:
        from ..client.streaming import Pacer

        with translated():
            self._arm._client.set_mode(1)
        self._pacer = Pacer(1.0 / self.rate)
        return self

    def send(self, target: Iterable[float]) -> None:
        """The next target: six joint angles (degrees) or a pose (mm, degrees)."""
        from ..client.streaming import send_servo
        from .checks import _numbers

        if self._pacer is None:
            raise UsageError("send() inside `with arm.servo_stream(...) as s:` only")
        with translated():
            values = _numbers("servo target", target, 6)
            wire = (A.joints_to_wire(A.DEGREES, values) if self.kind == "joints"
                    else A.pose_to_wire(A.DEGREES, values))
            self._pacer.wait()
            send_servo(self._arm._client, self.kind, wire)
            self.sent += 1

    @property
    def jitter(self) -> dict[str, Any]:
        """Achieved rate (Hz), mean period and p99 period jitter (ms), late restarts."""
        return self._pacer.stats() if self._pacer is not None and self._pacer.ticks else {}

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        with translated():
            if exc is not None:
                self._arm._stop_now()
            else:
                self._arm._client.set_mode(0)


class Log:
    """The report stream written to a file for as long as the with-block (or until stop())."""

    def __init__(self, arm: Arm, path: str, fields: Iterable[str] | str | None) -> None:
        from ..app.reportlog import Recording, parse_fields

        with translated():
            text = fields if isinstance(fields, str) or fields is None else ",".join(fields)
            self.recording = Recording(str(path), parse_fields(text), A.DEGREES)
        self._arm = arm
        self._background: Any = None
        self.rows = 0

    def __enter__(self) -> Log:
        from ..app.reportlog import Background

        with translated():
            frames = self._arm._client.reports(self.recording.stream)
            self._background = Background(self.recording, frames).start()
        return self

    def stop(self) -> None:
        """Stop recording (after a row taken now); raises what stopped it early, if anything did."""
        if self._background is None:
            return
        background, self._background = self._background, None
        writer = background.stop()
        self.rows = getattr(writer, "rows", 0) if writer is not None else 0
        if background.error is not None:
            raise background.error

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.stop()
