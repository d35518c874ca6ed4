"""`Arm`: typed operations over the register table, with the checks, waits and recovery
a careful user would do by hand. Values are in wire units (mm, rad); the CLI converts.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

from ..errors import BadInput, ConnectionFailed, ControllerError, ReplyLost
from ..protocol import codes, toolio
from ..protocol.frame import STATE_ERROR, STATE_WARNING, Response
from ..protocol.registers import Register
from .connection import Connection

TYPE_CHECKING = False  # annotations only: importing typing costs a one-off command ~3 ms
if TYPE_CHECKING:
    from collections.abc import Iterator
    from typing import Any

POLL = 0.05  # s between GET_STATE polls while waiting, as the SDK does
STOP_CONFIRM_TIMEOUT = 3.0
JOINT_LIMIT, SPEED_LIMIT = 23, 24  # firmware reports a line winding a joint to its end as 24 (too fast)
AT_LIMIT = 0.01  # rad (0.6 deg): a joint this close to the end of its range stands at its limit
# reads that diagnose an error: an error the arm is already in is what they are asked about
DIAGNOSTIC = frozenset({"get_error", "get_state", "servo_dbmsg", "servo_error", "servo_r16b", "servo_r32b",
                        "get_common_info"})
# only_check_type 1: judge the move from where the arm is now, move nothing; 2 and 3 from the
# controller's planned state (§6.3). A check_only argument is that number (True: 1)
CHECK_ONLY = 1


# motion_type of a Cartesian move (the SDK's kwarg): 0 a straight line; 1 a straight line, or
# a joint-space move to the pose where no line reaches it; 2 a joint-space move to the pose
MOTION_TYPES = {"linear": 0, "linear-else-joint": 1, "joint": 2}


def _motion_type(motion_type: int, check_only: bool | int) -> dict[str, int]:
    """The optional only_check_type / motion_type bytes, sent only when set (as the SDK does)."""
    if not motion_type:
        return _check(check_only)
    return {"only_check_type": int(check_only), "motion_type": motion_type}


def _check(check_only: bool | int) -> dict[str, int]:
    """The optional only_check_type byte, sent only when set (as the SDK leaves it out)."""
    return {"only_check_type": int(check_only)} if check_only else {}


class BadArc(BadInput):
    """Start, via and end of an arc on one line: nothing was sent."""


class WaitTimeout(ConnectionFailed):
    """A wait ran out of time: exit 3 like a connection that stopped answering, its own kind."""

    kind = "timeout"


def describe_error(err: int, warn: int) -> tuple[str, str]:
    """(message, hint) for the controller's current error and warning codes."""
    if err:
        c = codes.error(err)
        return f"controller error {err} ({c.name}): {c.meaning}", f"{c.hint}; then `lite6 recover`"
    c = codes.warning(warn)
    return f"controller warning {warn} ({c.name}): {c.meaning}", c.hint or "`lite6 warnings clear`"


class Arm:
    def __init__(self, conn: Connection, dry_run: bool = False):
        self.conn = conn
        self.dry_run = dry_run
        self._last_flags = 0
        self._start_flags = 0  # the error/warning bits known when this command began
        self.command: str | None = None  # the command as typed ("gripper open"): messages name it
        self.version: dict[str, Any] = {}
        self.target: Any = None  # client.targets.Target, once connected
        self.motion_sent = False  # a motion command went out during this command: a signal must stop it
        # called with (arm, register name, params) before any motion request is sent; raises to
        # refuse it (app/scene.py's keep-out check, installed by app/connect.py)
        self.motion_guard: Callable[[Arm, str, dict[str, Any]], None] | None = None

    # -- plumbing -------------------------------------------------------------------------
    def reset_flags(self) -> None:
        """Forget the last reply's error/warning bits: the next command judges them afresh
        (and an error already there is reported as one from before it)."""
        self._start_flags, self._last_flags = self._last_flags, 0
        self.motion_sent = False

    def connect(self) -> Arm:
        if not self.dry_run:
            self.version = self.conn.handshake()
            self._start_flags = getattr(self.conn, "handshake_state", 0)
        return self

    def request(self, register: int | str | Register, params: dict[str, Any] | None = None, *,
                timeout: float | None = None, variant: int | None = None) -> Response:
        """Send and return the raw response, with no checks (for `raw` and status reads)."""
        rsp = self.conn.request(register, params, timeout=timeout, variant=variant)
        self._last_flags = rsp.state
        return rsp

    def check_motion(self, register: str, params: dict[str, Any]) -> None:
        """The motion guard's verdict on a request (or on a whole stream about to be sent, register
        "servo_stream"): raises to refuse it, nothing sent (app/scene.py's keep-out check)."""
        if not self.dry_run and self.motion_guard is not None:
            self.motion_guard(self, register, params)

    def call(self, register: int | str | Register, params: dict[str, Any] | None = None, *,
             motion: bool = False, timeout: float | None = None, variant: int | None = None) -> dict:
        """Send and check: a motion command must be accepted; any command must not raise a
        new error or warning. Failures raise ControllerError (exit 4) with the code's meaning."""
        previous = self._last_flags
        if motion and isinstance(register, str):
            self.check_motion(register, params or {})
        if motion and not self.dry_run:
            self.motion_sent = True  # before the reply: a signal may come while it is on its way
            try:
                rsp = self.request(register, params, timeout=timeout, variant=variant)
            except ConnectionFailed as exc:
                # silence, garbage, another tid, a bad length: the request may have been carried
                # out, and this stream can no longer be trusted to carry the stop
                self.conn.close()
                raise ReplyLost(f"{exc}: the arm may have started moving", hint=exc.hint) from exc
        else:
            rsp = self.request(register, params, timeout=timeout, variant=variant)
        if self.dry_run:
            return rsp.params
        spec = rsp.spec
        name = self.command or (spec.name if spec else str(rsp.register))
        if rsp.invalid:
            raise ControllerError(f"{name}: the controller rejected the command (invalid)")
        new_error = rsp.has_error and (motion or not previous & STATE_ERROR)
        if new_error and not motion and spec is not None and spec.name in DIAGNOSTIC:
            new_error = not self._start_flags & STATE_ERROR  # only one that arose during this command
        new_warning = rsp.has_warning and not previous & STATE_WARNING
        if new_error or new_warning:
            err, warn = self.codes()
            message, hint = self.describe_codes(err if new_error else 0, warn)
            error = ControllerError(f"{name}: {message}", hint=hint, code=err if new_error else warn)
            error.warning = not new_error  # type: ignore[attr-defined]  # .code is a warning's (the API's .name)
            raise error
        if motion and rsp.not_ready:
            message, hint = self.not_ready_reason(spec)
            raise ControllerError(f"{name}: {message}", hint=hint)
        return rsp.params

    def at_start(self, what: str = "error") -> bool:
        """Whether the arm was already in error (or had a warning) when this command began."""
        return bool(self._start_flags & (STATE_WARNING if what == "warning" else STATE_ERROR))

    def describe_codes(self, err: int, warn: int) -> tuple[str, str]:
        """describe_error, saying so when the code was there before this command began."""
        if err and self._start_flags & STATE_ERROR:
            c = codes.error(err)
            return (f"the arm has been in error {err} ({c.name}) since before this command; "
                    "`lite6 recover` clears it", f"{c.meaning}: {c.hint}")
        if not err and warn and self._start_flags & STATE_WARNING:
            c = codes.warning(warn)
            return (f"the arm has had warning {warn} ({c.name}) since before this command; "
                    "`lite6 warnings clear` clears it", c.meaning)
        at = self._joint_at_limit() if err in (JOINT_LIMIT, SPEED_LIMIT) else None
        if at is not None:  # a line asking a joint past its range (firmware reports it as error 24)
            joint, limit = at
            what = "speed limit" if err == SPEED_LIMIT else codes.error(err).name
            return (f"controller error {err} ({what}) as J{joint} reached its {limit:+g} deg limit: "
                    "a straight line cannot turn it further, whatever the speed",
                    f"turn J{joint} back with a joint move (`lite6 move joint`), or reach the pose with "
                    "the wrist turned the other way; then `lite6 recover`")
        return describe_error(err, warn)

    def _joint_at_limit(self) -> tuple[int, float] | None:
        """(joint, limit in degrees) of a joint standing at its range's end, if one does."""
        from ..protocol.units import JOINT_LIMITS_RAD

        try:
            q = self.joints()
        except (ConnectionFailed, ControllerError):
            return None
        for i, (v, rng) in enumerate(zip(q, JOINT_LIMITS_RAD)):
            for end in (rng.low, rng.high):
                if abs(v - end) <= AT_LIMIT:
                    return i + 1, round(math.degrees(end), 1)
        return None

    def error_details(self, err: int) -> dict[str, Any] | None:
        """What the controller says caused error `err` (which joint, which limit), decoded in wire
        units; None for an error without details or a controller that gives none (§6.12)."""
        from ..protocol import errorinfo

        info = errorinfo.INFO_TYPES.get(err)
        if info is None or self.dry_run:
            return None
        try:
            value = self.call("get_common_info", {"info_type": info})["value"]
        except ControllerError:  # firmware before 2.3.0 refuses the read
            return None
        return errorinfo.decode(info, bytes(value))

    def codes(self) -> tuple[int, int]:
        p = self.request("get_error").params
        return p["error_code"], p["warn_code"]

    def not_ready_reason(self, register: Register | None = None) -> tuple[str, str]:
        """Why a motion command was refused, and what to do about it."""
        state = self.request("get_state").params["state"]
        err, _ = self.codes()
        if err:
            return self.describe_codes(err, 0)
        if state in (4, 5):
            name = codes.STATES[state].name
            return f"the arm is not ready to move (state {state}, {name})", "run `lite6 enable` first"
        mode = self.mode()
        if register is not None and register.modes is not None and mode not in register.modes:
            wanted = " or ".join(codes.MODES[m].name for m in register.modes)
            current = codes.MODES.get(mode)
            return (f"{self.command or register.name} needs {wanted} mode; the arm is in mode {mode} "
                    f"({current.name if current else '?'})", f"`lite6 mode set {codes.MODES[register.modes[0]].name}`")
        return f"the arm is not ready to move (state {state})", "run `lite6 enable` first"

    # -- identity and state -----------------------------------------------------------------
    def info(self) -> dict[str, Any]:
        from .connection import parse_version

        version = parse_version(self.call("get_version")["version"])
        sn = self.call("get_robot_sn")["sn"].split("\x00")
        return {**version, "arm_sn": sn[0].strip(), "box_sn": (sn[1] if len(sn) > 1 else "").strip(),
                "model": "Lite 6" if version.get("device_type") == 9 else f"type {version.get('device_type')}"}

    def versions(self) -> dict[str, str]:
        """Firmware versions of the joints' servos, the tool board and the base board, "major.minor.patch"
        from three 16-bit reads each, "*" for a part that did not answer with a number (§6.8)."""
        def version(register: str, params: dict[str, int]) -> str:
            parts = []
            for addr in toolio.VERSION_ADDRS:
                rsp = self.request(register, {**params, "addr": addr})
                value = rsp.params.get("value")
                ok = not rsp.invalid and isinstance(value, int) and abs(value) < toolio.VERSION_WORD_MAX
                parts.append(str(value) if ok else "*")
            return ".".join(parts)

        out = {f"J{n}": version("servo_r16b", {"axis": n}) for n in range(1, 7)}
        out["tool_board"] = version("tgpio_r16b", {"host_id": toolio.TOOL_HOST})
        out["base_board"] = version("tgpio_r16b", {"host_id": toolio.BASE_BOARD_HOST})
        return out

    def state(self) -> int:
        return self.request("get_state").params["state"]

    def joints(self, real: bool = False) -> list[float]:
        """The six joint angles (rad). `real`: the measured positions, GET_JOINT_POS with num 1 (the
        SDK's get_servo_angle(is_real=True) on fw >= 1.9.110); else the plain request."""
        if real:
            return list(self.request("get_joint_pos", {"num": 1}, variant=1).params["values"][:6])
        return list(self.request("get_joint_pos").params["joints"][:6])

    def pose(self) -> list[float]:
        return list(self.request("get_tcp_pose").params["pose"])

    def status(self) -> dict[str, Any]:
        """State, mode, codes, joints, pose, cmdnum; the TCP offset and payload (mm, rad, kg) and the
        per-joint brake and enable bits (docs/PROTOCOL.md §7.3) from the normal report that also
        gives the mode (None where there is no report: a dry run)."""
        from ..protocol.reports import decode_report

        state = self.state()
        err, warn = self.codes()
        frame = self.report_once("normal")
        rep = decode_report(frame) if frame else None
        return {"state": state, "mode": rep.mode if rep else -1, "error_code": err, "warn_code": warn,
                "joints": self.joints(), "pose": self.pose(),
                "cmdnum": self.request("get_cmdnum").params["cmdnum"],
                "tcp_offset": rep.tcp_offset if rep else None, "tcp_load": rep.tcp_load if rep else None,
                "brake_bits": rep.brake_bits if rep else None, "enable_bits": rep.enable_bits if rep else None}

    def mode(self) -> int:
        # the mode has no getter register: it is in the report's state byte
        from ..protocol.reports import decode_report

        report = self.report_once("normal")
        return decode_report(report).mode if report else -1

    def reports(self, stream: str = "rich", count: int | None = None,
                interval: float | None = None) -> Iterator[bytes]:
        """Report frames from the controller's `stream`, as its transport delivers them."""
        return self.conn.transport.reports(stream, count, interval)

    def report_once(self, stream: str = "normal") -> bytes | None:
        """The next report frame of `stream`; None when there is none (a dry run)."""
        return next(iter(self.reports(stream, count=1)), None)

    # -- trajectories on the Studio HTTP service (not the private protocol: docs/PROTOCOL.md §17) --
    def _studio(self, path: str, body: bytes) -> tuple[int, bytes] | None:
        """POST to the Studio service over the arm's transport; None in a dry run (nothing sent)."""
        if self.dry_run:
            return None
        send = getattr(self.conn.transport, "studio", None)
        if send is None:
            raise ConnectionFailed("this connection has no Studio HTTP service")
        status, raw = send(path, body)
        if status != 200:
            raise ConnectionFailed(f"the Studio service answered HTTP {status} to {path}",
                                   hint="trajectory list and delete need UFACTORY Studio 1.2.0 or later")
        return status, raw

    def trajectories(self) -> list[dict[str, Any]]:
        """The saved trajectories, [{"name", "samples", "seconds"}], as Studio lists them."""
        from ..protocol import studio

        reply = self._studio(studio.LIST_PATH, studio.list_body())
        if reply is None:
            return []
        code, items = studio.parse_list(reply[1])
        if code != 0:
            raise ControllerError(f"the Studio service could not list the trajectories (code {code})")
        return items

    def delete_trajectory(self, name: str) -> None:
        from ..protocol import studio

        reply = self._studio(studio.API_PATH, studio.delete_body(name))
        if reply is None:
            return
        code, data = studio.parse_api(reply[1])
        if code != 0:
            raise ControllerError(f"could not delete trajectory {name!r}: {data or f'code {code}'}",
                                  hint="`lite6 traj list` shows the saved names")

    def mount_degrees(self) -> tuple[float, float] | None:
        """(tilt, rotation) in degrees as Studio keeps them (the SDK's get_mount_direction); None
        where the connection has no Studio service to ask (a dry run)."""
        from ..protocol import studio

        reply = self._studio(studio.API_PATH, studio.mount_body())
        if reply is None:
            return None
        code, angles = studio.parse_mount(reply[1])
        if code != 0:
            raise ControllerError(f"the Studio service could not give the mounting angles (code {code})")
        return angles

    # -- enable, state, mode --------------------------------------------------------------------
    def enable(self, on: bool = True, servo: int = 8) -> None:
        self.call("motion_en", {"servo_id": servo, "enable": 1 if on else 0})
        if on:
            self.call("set_state", {"state": 0})

    def set_state(self, state: int) -> None:
        self.call("set_state", {"state": state})

    def set_mode(self, mode: int, ready: bool = True, detection: int = 0) -> None:
        """SET_MODE with the SDK's detection_param (teach mode: 0 motion detection on, 1 off)."""
        self.call("set_mode", {"mode": mode, "detection": detection})
        if ready:
            self.call("set_state", {"state": 0})

    def stop(self) -> bool:
        """SET_STATE 4, then confirm the arm reports stopped (True) within a few seconds."""
        self.request("set_state", {"state": 4})
        if self.dry_run:
            return True
        deadline = time.monotonic() + STOP_CONFIRM_TIMEOUT
        while time.monotonic() < deadline:
            if self.state() == 4:
                return True
            self.request("set_state", {"state": 4})
            time.sleep(POLL)
        return False

    def recover(self) -> list[dict[str, Any]]:
        """The documented sequence: clean error, clean warning, enable, state 0 — each step's result."""
        steps = []
        for what, register, params in (
            ("clear the error", "clean_err", None),
            ("clear the warning", "clean_war", None),
            ("enable all motors", "motion_en", {"servo_id": 8, "enable": 1}),
            ("set state ready (0)", "set_state", {"state": 0}),
        ):
            rsp = self.request(register, params)
            steps.append({"step": what, "register": register, "state_byte": rsp.state})
        err, warn = self.codes()
        steps.append({"step": "check", "error_code": err, "warn_code": warn, "state": self.state()})
        return steps

    # -- motion ---------------------------------------------------------------------------------
    def move(self, register: str, params: dict[str, Any], *, variant: int | None = None) -> dict:
        return self.call(register, params, motion=True, variant=variant)  # --timeout, as every request

    # The motion registers, with the layouts the vendor SDK sends on current firmware.
    def move_joint(self, joints: list[float], speed: float, acc: float, radius: float = -1.0,
                   check_only: bool | int = False) -> dict:
        """Joint move (23), or with blending (24) when radius >= 0; rad, rad/s, rad/s^2."""
        q = (*joints[:6], 0.0)
        if radius >= 0:
            return self.move("move_jointb", {"joints": q, "speed": speed, "acc": acc, "radius": radius,
                                             **_check(check_only)})
        return self.move("move_joint", {"joints": q, "speed": speed, "acc": acc, "mvtime": 0.0,
                                        **_check(check_only)})

    def move_line(self, pose: list[float], speed: float, acc: float, radius: float = -1.0,
                  tool: bool = False, axis_angle: bool = False, check_only: bool | int = False,
                  motion_type: int = 0) -> dict:
        """Straight line (21, the SDK's common form): absolute, or in the tool frame."""
        return self.move("move_line", {"pose": tuple(pose), "speed": speed, "acc": acc, "mvtime": 0.0,
                                       "radius": radius, "coord": 1 if tool else 0,
                                       "is_axis_angle": 1 if axis_angle else 0,
                                       "only_check_type": int(check_only),
                                       **({"motion_type": motion_type} if motion_type else {})})

    def move_relative(self, delta: list[float], speed: float, acc: float, radius: float = -1.0,
                      joint: bool = False, axis_angle: bool = False, check_only: bool | int = False,
                      motion_type: int = 0) -> dict:
        """Relative move (83): joint offsets, or a Cartesian offset in the base frame."""
        return self.move("move_relative", {"delta": (*delta[:6], 0.0), "speed": speed, "acc": acc,
                                           "mvtime": 0.0, "radius": radius, "is_joint_motion": int(joint),
                                           "is_axis_angle": int(axis_angle),
                                           **_motion_type(motion_type, check_only)})

    def move_home(self, speed: float, acc: float, check_only: bool | int = False) -> dict:
        return self.move("move_home", {"speed": speed, "acc": acc, "mvtime": 0.0, **_check(check_only)})

    def move_circle(self, pose1: list[float], pose2: list[float], speed: float, acc: float,
                    percent: float, check_only: bool | int = False, tool: bool = False,
                    axis_angle: bool = False) -> dict:
        """Circle (27, common form) through the current position, pose1 and pose2: in the base
        frame or the tool frame (the SDK's is_tool_coord), orientations as RPY or axis-angle."""
        return self.move("move_circle", {"pose1": tuple(pose1), "pose2": tuple(pose2), "speed": speed,
                                         "acc": acc, "mvtime": 0.0, "percent": percent, "coord": int(tool),
                                         "is_axis_angle": int(axis_angle), "only_check_type": int(check_only)})

    def arc_percent(self, via: list[float], end: list[float]) -> float:
        """How much of the circle an arc from here through `via` to `end` is (move arc)."""
        from ..kinematics.geometry import arc_percent

        percent = 50.0 if self.dry_run else arc_percent(self.pose()[:3], via[:3], end[:3])
        if percent is None:  # the controller would refuse it too (error 32)
            raise BadArc("the arc's start, via and end points are on one line: no arc passes through them",
                         hint="move the via point off the line")
        return percent

    def wait_motion(self, timeout: float | None = None,
                    on_poll: Callable[[Arm, int], None] | None = None, leave: int = 0) -> None:
        """Until the queue is done (state 2), or holds at most `leave` commands (a sender keeping
        it topped up). An error, a stop or the timeout ends it loudly."""
        if self.dry_run:
            return
        start = time.monotonic()
        poll = POLL / 5  # short moves end soon: look often at first, then every POLL
        while True:
            rsp = self.request("get_state")
            state = rsp.params["state"]
            if rsp.has_error:
                err, warn = self.codes()
                message, hint = self.describe_codes(err, warn)
                raise ControllerError(f"motion stopped: {message}", hint=hint, code=err)
            if state in (4, 5):
                raise ControllerError(f"motion stopped: the arm is {codes.STATES[state].name} (state {state})",
                                      hint="something stopped the arm; `lite6 status` shows why")
            if state == 2 or leave:
                if self.request("get_cmdnum").params["cmdnum"] <= leave:
                    return
            if on_poll is not None:
                on_poll(self, state)
            if timeout is not None and time.monotonic() - start > timeout:
                raise WaitTimeout(f"motion did not finish within {timeout:g} s (state {state})",
                                  hint="raise --wait-timeout, or `lite6 state set stop`")
            time.sleep(poll)
            poll = min(POLL, poll * 1.5)

    # -- tool IO and the Lite 6 grippers ---------------------------------------------------------
    def io_sync_field(self) -> bool:
        """Whether IO writes carry the sync byte (firmware 2.4.101 on): "with the motion" or "now"."""
        return bool(self._sync())

    def _sync(self, now: bool = False) -> dict[str, int]:
        """The sync byte: 1 "with the motion" (the SDK's default), 0 "now, even mid-move"
        (docs/PROTOCOL.md §6.9). Firmware before 2.4.101 has no such byte and always waits."""
        fw = self.version.get("firmware")
        if fw is not None and fw < (2, 4, 101):
            if now:
                raise BadInput(f"firmware {'.'.join(map(str, fw))} cannot switch an output at once "
                               "(that needs 2.4.101 or later)", hint="leave out --now: it then waits for the motion")
            return {}
        return {"sync": 0 if now else 1}

    def set_tool_output(self, pin: int, level: int, now: bool = False) -> None:
        value = float(toolio.tool_output_word(toolio.TOOL_OUTPUT_BITS[pin], level))
        self.call("tgpio_w16b", {"host_id": toolio.TOOL_HOST, "addr": toolio.TOOL_OUT_ADDR, "value": value,
                                 **self._sync(now)})

    def _tool_word(self, addr: int) -> int:
        return self.call("tgpio_r16b", {"host_id": toolio.TOOL_HOST, "addr": addr})["value"]

    def tool_io(self) -> dict[str, Any]:
        inputs, outputs = self._tool_word(toolio.TOOL_IN_ADDR), self._tool_word(toolio.TOOL_OUT_READBACK_ADDR)
        ti2 = self._tool_word(toolio.TOOL_IN2_ADDR) & 1  # its own word, as the SDK reads it (§6.8)
        ai = [self._tool_word(a) for a in toolio.TOOL_AI_ADDRS]
        return {"inputs": [inputs & 1, (inputs >> 1) & 1, ti2], "outputs": [outputs & 1, (outputs >> 1) & 1],
                "gripper": codes.gripper_state(outputs & 1, (outputs >> 1) & 1),
                "analog_raw": ai, "analog_volts": [round(toolio.tool_raw_to_volts(r), 4) for r in ai]}

    def gripper(self, action: str, now: bool = False, delay: float = 0.0) -> None:
        """Lite 6 gripper / vacuum: two TO0/TO1 writes (docs/PROTOCOL.md §11); with a delay, two
        delayed writes instead (143), as the SDK sends them."""
        self._switch_pair((0, 1), toolio.GRIPPER_OUTPUTS[action], now, delay)

    def vacuum(self, on: bool, now: bool = False, delay: float = 0.0, hardware_version: int = 1) -> None:
        """The vacuum gripper on or off: its two outputs (toolio.VACUUM_OUTPUTS: TO0/TO1 or TO3/TO4)."""
        self._switch_pair(toolio.VACUUM_OUTPUTS[hardware_version], toolio.GRIPPER_OUTPUTS["on" if on else "off"],
                          now, delay)

    def _switch_pair(self, pins: tuple[int, int], levels: tuple[int, int], now: bool, delay: float) -> None:
        """Two tool outputs set in the SDK's order; with a delay, two delayed writes (143, which
        numbers the outputs without TO2, §6.10)."""
        for pin, level in zip(pins, levels):
            if delay > 0:
                self.call("delayed_tgpio_set", {"io": toolio.timed_tool_index(pin), "level": level, "delay": delay})
            else:
                self.set_tool_output(pin, level, now)

    def tool_outputs(self) -> list[int]:
        """The levels of TO0, TO1, TO2, TO3, TO4 (read back at 0x0A18)."""
        word = self._tool_word(toolio.TOOL_OUT_READBACK_ADDR)
        return [1 if word & bit else 0 for bit in toolio.TOOL_OUTPUT_BITS]

    def vacuum_state(self, hardware_version: int = 1) -> dict[str, Any]:
        """Suction on (its outputs read on/off's "on" levels) and the object sensor, read as the SDK's
        get_vacuum_gripper reads them: the outputs (0x0A18) first, then the inputs (0x0A14)."""
        outs = self.tool_outputs()
        levels = [outs[p] for p in toolio.VACUUM_OUTPUTS[hardware_version]]
        sensor = self.digital_input("tool", toolio.VACUUM_SENSOR[hardware_version])
        return {"suction": tuple(levels) == toolio.GRIPPER_OUTPUTS["on"], "object_held": bool(sensor),
                "outputs": levels}

    def digital_input(self, io: str, pin: int) -> int:
        """The level of tool input TI<pin> (io "tool": 0, 1, 2, and TI3/TI4 as 3, 4, the SDK's
        numbering) or of controller input <pin> (io "controller")."""
        if io == "tool" and pin == 2:
            return self._tool_word(toolio.TOOL_IN2_ADDR) & 1  # TI2 has a word of its own (§6.8)
        if io == "tool":
            return 1 if self._tool_word(toolio.TOOL_IN_ADDR) & toolio.tool_input_bit(pin) else 0
        return (self.call("cgpio_get_digit")["inputs"] >> pin) & 1

    def wait_tool_input(self, pin: int, level: int, timeout: float) -> bool:
        deadline = time.monotonic() + timeout
        while True:
            if self.digital_input("tool", pin) == level:
                return True
            if time.monotonic() > deadline:
                return False
            time.sleep(0.1)

    # -- controller GPIO -------------------------------------------------------------------------
    def set_controller_output(self, io: int, level: int, now: bool = False) -> None:
        self.call("cgpio_set_digit", {**toolio.controller_output_words(io, level), **self._sync(now)})

    def set_analog_output(self, channel: int, volts: float, now: bool = False) -> int:
        """Controller analog output AO<channel> (0-10 V: 135 or 136), with the motion or at once;
        the raw word sent."""
        raw = toolio.analog_to_raw(volts)
        self.call("cgpio_set_analog1" if channel == 0 else "cgpio_set_analog2", {"raw": raw, **self._sync(now)})
        return raw

    def set_output_delayed(self, io: str, pin: int, level: int, delay: float) -> None:
        """A tool ("tool") or controller digital output that changes `delay` seconds from now."""
        register = "delayed_tgpio_set" if io == "tool" else "delayed_cgpio_set"
        self.call(register, {"io": pin, "level": level, "delay": delay})

    def set_output_at(self, io: str, pin: int, level: int, xyz: tuple[float, float, float],
                      radius: float) -> None:
        """A digital output that changes when the TCP passes within `radius` mm of `xyz` (mm)."""
        register = "position_tgpio_set" if io == "tool" else "position_cgpio_set"
        self.call(register, {"io": pin, "level": level, "xyz": tuple(xyz), "tolerance_radius": radius})

    def set_analog_output_at(self, channel: int, volts: float, xyz: tuple[float, float, float],
                             radius: float) -> int:
        """AO<channel> changes to `volts` when the TCP passes within `radius` mm of `xyz`; the raw word."""
        raw = toolio.analog_to_raw(volts)
        self.call("position_cgpio_set_analog", {"io": channel, "raw": raw, "xyz": tuple(xyz),
                                                "tolerance_radius": radius})
        return raw

    def controller_io(self) -> dict[str, Any]:
        st = self.call("cgpio_get_state")
        return {
            "module_state": st["module_state"], "module_error": st["module_error"],
            "inputs": [(st["di_config_state"] >> i) & 1 for i in range(toolio.CONTROLLER_INPUTS)],
            "outputs": [(st["do_config_state"] >> i) & 1 for i in range(toolio.CONTROLLER_OUTPUTS)],
            # the functional IO words (docs/PROTOCOL.md, register 139), bit by bit as the levels
            "functional_inputs": [(st["di_func_state"] >> i) & 1 for i in range(toolio.CONTROLLER_INPUTS)],
            "functional_outputs": [(st["do_func_state"] >> i) & 1 for i in range(toolio.CONTROLLER_OUTPUTS)],
            "analog_in_raw": list(st["analog_in"]), "analog_out_raw": list(st["analog_out"]),
            "analog_in_volts": [round(toolio.raw_to_analog(v), 3) for v in st["analog_in"]],
            "analog_out_volts": [round(toolio.raw_to_analog(v), 3) for v in st["analog_out"]],
            "input_functions": list(st["input_func_config_ci"]) + list(st.get("input_config_di", ())),
            "output_functions": list(st["output_func_config_co"]) + list(st.get("output_config_do", ())),
        }

    # -- kinematics on the controller ----------------------------------------------------------
    def fk(self, joints: list[float]) -> list[float]:
        return list(self.call("get_fk", {"joints": (*joints[:6], 0.0)})["pose"])

    def joint_limits(self) -> list[tuple[float, float]]:
        """The joint ranges the controller applies now (reduced mode's when it is on), rad."""
        from ..protocol.units import JOINT_LIMITS_RAD

        p = self.call("get_reduced_state")
        r = p.get("joint_ranges")
        if p["reduced_on"] and r:
            return [(r[2 * i], r[2 * i + 1]) for i in range(6)]
        return [(rng.low, rng.high) for rng in JOINT_LIMITS_RAD]

    def joints_outside(self, joints: list[float]) -> list[tuple[int, float, float, float]]:
        """(joint 1-6, value, low, high) for each joint outside those ranges (rad)."""
        tol = 1e-6
        return [(i + 1, q, lo, hi) for i, (q, (lo, hi)) in enumerate(zip(joints[:6], self.joint_limits()))
                if not lo - tol <= q <= hi + tol]

    def pose_outside(self, pose: list[float]) -> str | None:
        """Which limit a pose the controller calls out of limits breaks (None: cannot tell)."""
        if self.ik(pose) is None:
            return "no IK solution within the joint limits (out of reach)"
        p = self.call("get_reduced_state")
        if p["reduced_on"] or p.get("fence_on"):
            xmax, xmin, ymax, ymin, zmax, zmin = p["tcp_boundary"]
            for axis, v, lo, hi in (("x", pose[0], xmin, xmax), ("y", pose[1], ymin, ymax),
                                    ("z", pose[2], zmin, zmax)):
                if not lo <= v <= hi:
                    return f"{axis} = {v:g} mm is outside the TCP boundary {lo:g} .. {hi:g} mm"
        return None

    def ik(self, pose: list[float], reference: list[float] | None = None,
           limited: bool = True) -> list[float] | None:
        # the pose alone means "within the limits"; the limited byte is sent when it is 0 or a
        # reference follows it, as the SDK sends it (docs/PROTOCOL.md: 43 GET_IK)
        params: dict[str, Any] = {"pose": tuple(pose)}
        if not limited or reference is not None:
            params["limited"] = int(limited)
        if reference is not None:
            params["ref_joints"] = (*reference[:6], 0.0)
        rsp = self.request("get_ik", params)
        if rsp.has_warning:
            _, warn = self.codes()
            if warn == 14:
                self.request("clean_war")
                self._last_flags &= ~STATE_WARNING
                return None
        return list(rsp.params["joints"][:6])

