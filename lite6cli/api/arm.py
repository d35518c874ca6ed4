"""`lite6.connect(...)` and the `Arm` it returns: the CLI's checks, waits and stops as Python calls.

Everything here goes through the layers the command line uses (docs/API.md): the target is
resolved and opened by app/connect.py, each move is checked and sent by app/moves.py (the code
behind `lite6 move`), stops go through app/stop.py, settings through app/settings.py. What this
module adds is the shape a script wants: exceptions, handles for motion, user units, and a stop on
every way a script ends (docs/API.md §7).
"""

from __future__ import annotations

import math
import os
import sys
import time
import weakref
from collections.abc import Iterable, Mapping
from types import TracebackType
from typing import TYPE_CHECKING, Any

from .. import errors as _e
from ..app import moves as M
from ..app import values as A
from ..app.env import Environment
from ..app.waiting import wait_for_motion
from .checks import _number, _numbers
from .errors import ConnectionLost, ControllerError, Interrupted, UsageError, translated
from .motion import Motion
from .pose import Joints, Pose

if TYPE_CHECKING:
    from ..client.arm import Arm as _ClientArm
    from .streams import Log, Reports, ServoStream

DEFAULT_CONNECT_TIMEOUT = 3.0


def connect(target: str | None = None, *, timeout: float = DEFAULT_CONNECT_TIMEOUT,
            environ: Mapping[str, str] | None = None, serial: str | None = None) -> Arm:
    """Open the arm at `target`: "sim" / "sim://NAME" (the simulator, started if need be),
    "tcp://HOST[:PORT]" or a bare HOST; None: LITE6_ROBOT, else the config file's robot, else
    "sim" (as `lite6 -r`). `timeout` bounds connecting and every request (0.05-3600 s): a silent
    host fails within it (ConnectionLost). `serial`: the arm's serial number, checked as the
    inventory's `lite6_serial` is; another arm there is refused (ConnectionLost), nothing sent."""
    with translated():
        timeout = A.setting_number("timeout", timeout, A.MIN_TIMEOUT, A.MAX_TIMEOUT, "s")
        env = Environment(stdout=sys.stdout, stderr=sys.stderr,
                          environ=os.environ if environ is None else environ)
        env.apply_options(robot=target, timeout=timeout)
        env.timeout = timeout  # the argument wins over LITE6_TIMEOUT and the config file
        client = env.arm()
        if serial is not None:
            from ..app.connect import check_serial

            check_serial(client, target or str(client.target), str(serial).strip(), by="serial=")
        _install_signals()
        return Arm(env)


def _install_signals() -> None:
    """SIGTERM and SIGHUP raise where the script is (as Ctrl-C does), so leaving the with-block
    stops the arm; only where the script has not set handlers of its own (app/signals.py)."""
    from ..app import signals

    signals.install()


class State(int):
    """The controller's state number, with its name: 0 ready, 1 moving, 2 standby, 3 paused, 4 stopped."""

    @property
    def name(self) -> str:
        from ..protocol import codes

        entry = codes.STATES.get(int(self))
        return entry.name if entry is not None else "unknown"

    def __repr__(self) -> str:
        return f"State({int(self)}, {self.name!r})"

    __str__ = __repr__


class _Shared:
    """What the finaliser needs without holding the Arm: the environment and the live motions."""

    def __init__(self, env: Environment) -> None:
        self.env = env
        self.live: set[int] = set()  # indices of motions this connection started, not detached, not done
        self.closed = False


def _release(shared: _Shared) -> None:
    """Close the connection; first stop the arm if motion this connection started may be going
    on. Runs on close(), at garbage collection and at interpreter exit (weakref.finalize)."""
    if shared.closed:
        return
    shared.closed = True
    try:
        if shared.live:
            from ..app.stop import stop_arm

            stop_arm(shared.env.held_arm(), None)
            shared.live.clear()
    finally:
        shared.env.close()


class Arm:
    """A connection to one arm. Use it in a `with` block (or call close()): leaving it, an
    exception, Ctrl-C, SIGTERM or the connection being garbage-collected stops any motion this
    connection started that is still going (docs/API.md §7)."""

    def __init__(self, env: Environment) -> None:
        self._env = env
        self._shared = _Shared(env)
        self._sent = 0
        self._expected_end = 0.0
        self._finalizer = weakref.finalize(self, _release, self._shared)
        from .io import IO, Gripper
        from .trajectory import Trajectory

        self.io = IO(self)
        self.gripper = Gripper(self)
        self.trajectory = Trajectory(self)

    # -- plumbing ---------------------------------------------------------------------------
    @property
    def _client(self) -> _ClientArm:
        if self._shared.closed:
            raise ConnectionLost("this connection is closed")
        return self._env.arm()

    @property
    def target(self) -> str:
        """Where this connection goes ("sim://default", "tcp://HOST:PORT")."""
        return str(self._client.target)

    def _finished(self, index: int) -> None:
        """Motion `index` and every one sent before it are done."""
        self._shared.live = {i for i in self._shared.live if i > index}

    def _stop_now(self) -> bool:
        from ..app.stop import stop_arm

        stopped, _ = stop_arm(self._env.held_arm(), self._env.reconnect)
        if stopped:
            self._shared.live.clear()
        return stopped

    def _wait(self, index: int, timeout: float) -> None:
        """The CLI's wait (app/waiting.py): past the timeout, on Ctrl-C or a signal and on a lost
        link it stops the arm (over a new connection if need be) and says whether it may still move."""
        try:
            with translated():
                wait_for_motion(self._env, self._client, timeout=timeout, leave=self._sent - index)
        except (ConnectionLost, Interrupted) as exc:
            if not exc.may_be_moving:
                self._shared.live.clear()  # stopped and confirmed
            raise
        except _e.ControllerError:
            self._shared.live.clear()  # the controller stopped on its own error
            raise
        self._finished(index)

    def _move(self, move: M.Move, wait: bool, timeout: float | None, detach: bool,
              kind: type[Pose] | type[Joints]) -> Motion:
        if timeout is not None:
            timeout = A.setting_number("timeout", timeout, 0.0, A.MAX_TIMEOUT, "s", low_open=True)
        if detach and wait:
            raise UsageError("detach=True is for wait=False motions that are meant to go on")
        c = self._client
        end = M.resolve(c, move)  # a relative or tool target: resolved from here and checked
        start = (c.joints() if move.kind == "joint" else c.pose()) if end is not None else None
        self._sent += 1
        index = self._sent
        self._shared.live.add(index)  # before the reply: a signal may come while it is on its way
        try:
            M.send(c, move)
        except KeyboardInterrupt:  # sent, perhaps started: stop it before the interruption goes on
            self._stop_now()
            raise
        except BaseException as exc:  # refused, never sent, or stopped after a lost reply: not going on
            if not getattr(exc, "may_be_moving", False):
                self._shared.live.discard(index)
                self._sent -= 1
            raise
        if detach:
            self._shared.live.discard(index)
        now = time.monotonic()
        self._expected_end = max(now, self._expected_end) + M.expected_seconds(move, start, end)
        target: Pose | Joints | None = None
        if end is not None:
            target = (Joints.of(math.degrees(v) for v in end) if kind is Joints
                      else Pose.of(A.pose_from_wire(A.DEGREES, end)))
        motion = Motion(self, index, target, self._expected_end, detach)
        if wait:
            motion.wait(timeout)
        return motion

    # -- motion -----------------------------------------------------------------------------
    def enable(self) -> None:
        """Motors on, position mode, state ready: the arm accepts motion."""
        with translated():
            c = self._client
            c.set_mode(0, ready=False)
            c.enable(True)

    def disable(self) -> None:
        """Motors off (the brakes hold the arm)."""
        with translated():
            self._client.enable(False)

    def recover(self) -> None:
        """Clear an error and a warning, motors on, ready (`lite6 recover`'s sequence)."""
        with translated():
            self._client.recover()
            err, _ = self._client.codes()
            if err:
                raise ControllerError(f"the error {err} did not clear", code=err)

    def stop(self) -> None:
        """Stop the arm now and confirm it (state 4); arm.enable() makes it ready again."""
        with translated():
            if not self._stop_now():
                raise ConnectionLost("the arm did not confirm the stop: check it now!", may_be_moving=True)

    def move_joint(self, joints: Iterable[float], *, speed: float | None = None, acc: float | None = None,
                   radius: float | None = None, relative: bool = False, wait: bool = True,
                   timeout: float | None = None, detach: bool = False) -> Motion:
        """Joint move to six angles in degrees (`relative`: offsets from where the joints are);
        speed deg/s (default 20), acc deg/s^2. Blocks until done unless wait=False."""
        with translated():
            move = M.joint_move(A.DEGREES, _numbers("joints", joints, 6), _number("speed", speed),
                                _number("acc", acc), _number("radius", radius), relative=relative)
            return self._move(move, wait, timeout, detach, Joints)

    def move_line(self, pose: Iterable[float], *, speed: float | None = None, acc: float | None = None,
                  radius: float | None = None, relative: bool = False, tool: bool = False,
                  near_origin_ok: bool = False, wait: bool = True, timeout: float | None = None,
                  detach: bool = False) -> Motion:
        """Straight line to a pose (mm, degrees); `relative`: an offset in the base frame, `tool`:
        in the tool frame (both resolved from where the arm is and checked against the
        workspace). speed mm/s (default 100), acc mm/s^2. Blocks until done unless wait=False.
        A pose within 1 mm of the base's origin on X, Y and Z looks typed in metres and raises
        UsageError unless `near_origin_ok=True` (the CLI's --yes)."""
        with translated():
            try:
                move = M.line_move(A.DEGREES, _numbers("pose", pose, 6), _number("speed", speed),
                                   _number("acc", acc), _number("radius", radius), relative=relative, tool=tool,
                                   near_origin_ok=near_origin_ok)
            except A.TooSmall as exc:  # the API's word for the CLI's --yes
                raise A.TooSmall(str(exc), hint="write the pose in mm; pass near_origin_ok=True if you "
                                 "do mean this point") from None
            return self._move(move, wait, timeout, detach, Pose)

    def move_lines(self, poses: Iterable[Iterable[float]], *, radius: float | Iterable[float] | None = None,
                   times: int = 1, first_pause: float = 0.1, repeat_pause: float = 0.0, calibrate: bool = True,
                   speed: float | None = None, acc: float | None = None, timeout: float | None = None) -> Motion:
        """Lines through a list of poses (mm, degrees), blended with `radius` (mm: one for all or one
        per pose), in `times` rounds (0: until stopped) with the SDK's pauses and calibration (the
        SDK's move_arc_lines, as `lite6 move lines`); every pose is checked before anything is
        sent. Blocks until the last round is done; `timeout` bounds each wait."""
        with translated():
            if timeout is not None:
                timeout = A.setting_number("timeout", timeout, 0.0, A.MAX_TIMEOUT, "s", low_open=True)
            radii = [] if radius is None else [radius] if isinstance(radius, (int, float)) else list(radius)
            plan = M.lines_move(A.DEGREES, [_numbers("pose", p, 6) for p in poses],
                                _numbers("radius", radii, len(radii)), _number("speed", speed), _number("acc", acc),
                                times=times, first_pause=_number("first_pause", first_pause) or 0.0,
                                repeat_pause=_number("repeat_pause", repeat_pause) or 0.0, calibrate=calibrate)
            c = self._client
            M.check_lines(c, plan, self._env.scene())
            self._sent += 1
            index = self._sent
            self._shared.live.add(index)  # stopped however the script ends, until it is done
            try:
                M.send_lines(c, plan, lambda leave: wait_for_motion(self._env, c, timeout=timeout, leave=leave))
            except KeyboardInterrupt:
                self._stop_now()
                raise
            motion = Motion(self, index, Pose.of(A.pose_from_wire(A.DEGREES, plan.poses[-1])), time.monotonic(),
                            False)
            motion.wait(timeout)
            return motion

    def move_home(self, *, speed: float | None = None, wait: bool = True, timeout: float | None = None,
                  detach: bool = False) -> Motion:
        """Every joint to zero (a joint move)."""
        return self.move_joint([0.0] * 6, speed=speed, wait=wait, timeout=timeout, detach=detach)

    def wait(self, timeout: float | None = None) -> None:
        """Until every motion this connection sent is done (see Motion.wait)."""
        if self._sent:
            Motion(self, self._sent, None, self._expected_end, False).wait(timeout)

    # -- fresh reads (each one asks the controller) -------------------------------------------
    @property
    def pose(self) -> Pose:
        """The TCP pose now, mm and degrees."""
        with translated():
            return Pose.of(A.pose_from_wire(A.DEGREES, self._client.pose()))

    @property
    def joints(self) -> Joints:
        """The joint angles now, degrees."""
        with translated():
            return Joints.of(math.degrees(v) for v in self._client.joints())

    @property
    def state(self) -> State:
        with translated():
            return State(self._client.state())

    @property
    def codes(self) -> tuple[int, int]:
        """(error code, warning code) now; 0 is none."""
        with translated():
            return self._client.codes()

    @property
    def tcp_offset(self) -> Pose:
        """The TCP offset from the flange (mm, degrees), from the normal report."""
        with translated():
            offset = self._client.status()["tcp_offset"]
            return Pose.of(A.pose_from_wire(A.DEGREES, offset))

    @tcp_offset.setter
    def tcp_offset(self, offset: Iterable[float]) -> None:
        """As `lite6 set tcp-offset`: the same checks; the arm is made ready again after it."""
        self.set("tcp-offset", *_numbers("tcp_offset", offset, 6))

    def set(self, setting: str, *values: Any) -> bool:
        """Any `lite6 set WHAT VALUES` setting, with the same checks (app/settings.py), read first
        and written only when it differs, as `lite6 set` (app/converge.py): True when it changed."""
        from ..app import converge

        with translated():
            typed = [v if isinstance(v, (str, bool)) else float(v) for v in values]
            change = converge.compare(converge.Reading(lambda: self._client, A.DEGREES), A.DEGREES,
                                      setting, typed, check=False)
            converge.write(self._client, change)
            return bool(change.changed)

    def apply(self, config: Mapping[str, Any] | str, *, check: bool = False) -> dict[str, Any]:
        """`lite6 apply`: a configuration (a mapping of `set` settings to values, or the path of
        such a YAML file) checked whole, then made true, writing only what differs; check=True
        reads and writes nothing. Returns `lite6 apply --json`'s document ("changed", "settings")."""
        from ..app import armconfig, converge

        with translated():
            if isinstance(config, str):
                entries, source = armconfig.load(config, A.DEGREES), config
            else:
                entries, source = armconfig.from_mapping(config, "configuration", A.DEGREES), "configuration"
            reading = converge.Reading(lambda: self._client, A.DEGREES)
            changes = armconfig.apply(reading, A.DEGREES, entries, check, lambda: self._client)
            return armconfig.document(source, changes, check, diff=True)

    def facts(self) -> dict[str, Any]:
        """`lite6 facts`: versions, serial, state, mode, errors, settings, limits, reduced mode,
        IO in one mapping (mm and degrees); reads only."""
        from ..app.facts import gather

        with translated():
            return gather(self._client, A.DEGREES)

    # -- streams --------------------------------------------------------------------------------
    def reports(self, stream: str = "rich", count: int | None = None) -> Reports:
        """`with arm.reports("develop") as r: for rep in r: ...` (mm and degrees, see Report)."""
        from .streams import Reports

        return Reports(self, stream, count)

    def servo_stream(self, rate: float = 100.0, kind: str = "joints") -> ServoStream:
        """Servo mode for the with-block: `s.send(target)` paced at `rate` per second; `s.jitter`."""
        from .streams import ServoStream

        return ServoStream(self, rate, kind)

    def log(self, path: str, fields: Iterable[str] | str | None = None) -> Log:
        """Record the report stream to `path` (CSV, or JSON lines for .jsonl) meanwhile, as `lite6 log`."""
        from .streams import Log

        return Log(self, path, fields)

    # -- the end ------------------------------------------------------------------------------
    def close(self) -> None:
        """Stop motion this connection started that may still be going (not detached), and close."""
        with translated():
            self._finalizer()

    def __enter__(self) -> Arm:
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()
        from ..app import signals

        if isinstance(exc, signals.Terminated):  # SIGTERM/SIGHUP: end as the signal would have
            raise SystemExit(128 + exc.signum) from None
        if isinstance(exc, Interrupted) and exc.exit_code != 130:  # ... also when it came during a wait
            raise SystemExit(exc.exit_code) from None

    def __repr__(self) -> str:
        return f"<lite6 Arm {self._client.target if not self._shared.closed else 'closed'}>"
