"""The vendor SDK (xarm-python-sdk 1.18.4, ``XArmAPI``) drives our simulator over loopback TCP.

The SDK must not be able to tell the simulator from a Lite 6: it connects,
recognises the arm, moves it with ``wait=True`` (register-254 feedback frames),
reads the report stream, streams servo targets, and drives tool and controller IO.

One simulator (``ServerThread``, time factor ``SPEED``) serves the whole module on
free ports P (control), P-502+30001..30003 (reports) and P-502+30010 (admin); the
SDK's hard-coded ports are shifted as docs/PROTOCOL.md §14 shows and restored
afterwards. Every SDK call runs under a watchdog (:func:`guarded`): a simulator
that stops answering fails the test instead of blocking the suite for minutes.
"""

from __future__ import annotations

import contextlib
import math
import random
import socket
import statistics
import struct
import threading
import time
from collections.abc import Callable, Iterator
from typing import Any

import pytest

from lite6cli import kinematics as kin
from lite6cli.protocol.ports import shifted
from lite6cli.sim.admin_client import admin_request
from lite6cli.sim.model import Controller
from lite6cli.sim.server import ServerThread, SimServer

SDK_VERSION = "1.18.4"  # the port patch below relies on this version's internals
SPEED = 10.0  # simulated time factor for everything but servo streaming (which runs at 1)
GUARD = 10.0  # s: longest any single SDK call may take before the test fails
POS_TOL = 0.1  # mm
ANG_TOL = 0.01  # deg
REPORT_LAG = 0.3  # s: a report showing a finished motion may trail the SDK call's return by this

HOME = [250.0, 0.0, 200.0, 180.0, 0.0, 0.0]  # a comfortable TCP pose (mm, deg)
JOINTS_A = [10.0, 20.0, 30.0, 0.0, 10.0, 0.0]  # deg


# -- watchdog ------------------------------------------------------------------------------

def guarded(fn: Callable[..., Any], *args: Any, guard: float = GUARD, what: str = "", **kw: Any) -> Any:
    """fn(*args, **kw) on a daemon thread; fail the test if it has not returned within `guard` s."""
    box: dict[str, Any] = {}

    def run() -> None:
        try:
            box["value"] = fn(*args, **kw)
        except BaseException as exc:  # re-raised in the test's thread
            box["error"] = exc

    t = threading.Thread(target=run, name=f"sdk-call-{what or getattr(fn, '__name__', 'fn')}", daemon=True)
    t.start()
    t.join(guard)
    if t.is_alive():
        pytest.fail(f"SDK call {what or getattr(fn, '__name__', fn)!r} still blocked after {guard:g} s")
    if "error" in box:
        raise box["error"]
    return box.get("value")


class Guarded:
    """An XArmAPI whose every method call runs under :func:`guarded`; attributes read through.

    A call with the SDK's own ``timeout=T`` gets T + 5 s of watchdog.
    """

    def __init__(self, arm: Any):
        self.sdk = arm

    def __getattr__(self, name: str) -> Any:
        value = getattr(self.sdk, name)
        if not callable(value):
            return value

        def call(*args: Any, **kw: Any) -> Any:
            sdk_timeout = kw.get("timeout")
            guard = GUARD if sdk_timeout is None else float(sdk_timeout) + 5.0
            return guarded(value, *args, guard=guard, what=name, **kw)

        return call


def wait_until(pred: Callable[[], Any], timeout: float, step: float = 0.005) -> bool:
    deadline = time.monotonic() + timeout
    while True:
        if pred():
            return True
        if time.monotonic() >= deadline:
            return False
        time.sleep(step)


# -- what the simulator saw -----------------------------------------------------------------

class Trace:
    """Requests reaching the controller and feedback frames it pushes, recorded on the server loop."""

    def __init__(self) -> None:
        self.requests: list[tuple[int, int, int, bytes]] = []  # register, tid, protocol, parameters
        self.feedback: list[bytes] = []

    def watch(self, server: SimServer) -> SimServer:
        inner = server.handle_frame

        def handle(frame: bytes, session=None):
            if session is not None and not getattr(session, "traced", False):
                send = session.send

                def traced_send(data: bytes) -> None:
                    if len(data) > 6 and data[6] == 0xFF:
                        self.feedback.append(bytes(data))
                    if send is not None:
                        send(data)

                session.send, session.traced = traced_send, True
            if len(frame) >= 7:
                tid, protocol = struct.unpack(">HH", frame[:4])
                self.requests.append((frame[6], tid, protocol, bytes(frame[7:])))
            return inner(frame, session)

        server.handle_frame = handle  # type: ignore[method-assign]
        return server

    def mark(self) -> tuple[int, int]:
        return len(self.requests), len(self.feedback)

    def since(self, mark: tuple[int, int]) -> tuple[list[tuple[int, int, int, bytes]], list[bytes]]:
        return self.requests[mark[0]:], self.feedback[mark[1]:]


# -- the simulator and the SDK connected to it ------------------------------------------------

def _ports(p: int) -> list[int]:
    return [p, *shifted(p).values()]


def _free(port: int) -> bool:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        try:
            s.bind(("127.0.0.1", port))
        except OSError:
            return False
    return True


def _start_server(ctl: Controller, trace: Trace) -> tuple[ServerThread, int]:
    rng = random.Random()
    last: Exception | None = None
    for _ in range(50):
        p = rng.randrange(10000, 30000)
        if not all(_free(q) for q in _ports(p)):
            continue
        try:
            return ServerThread(trace.watch(SimServer(ctl, port=p))).start(), p
        except OSError as exc:  # lost a race for one of the ports: try another P
            last = exc
    raise RuntimeError(f"no free port set for the simulator: {last}")


@contextlib.contextmanager
def sdk_ports_shifted(offset: int) -> Iterator[None]:
    """docs/PROTOCOL.md §14: shift XCONF's port constants, undo the shift in the report factory."""
    from xarm.core.config.x_config import XCONF
    from xarm.x3 import report

    names = ("TCP_CONTROL_PORT", "TCP_REPORT_RT_PORT", "TCP_REPORT_NORM_PORT",
             "TCP_REPORT_RICH_PORT", "TCP_REPORT_REAL_PORT")
    saved = {n: getattr(XCONF.SocketConf, n) for n in names}
    cls = report.ReportDataStructure
    saved_create = cls.__dict__["create"]
    create = saved_create.__func__
    try:
        for n in names:
            setattr(XCONF.SocketConf, n, saved[n] + offset)
        cls.create = classmethod(lambda c, port, **kw: create(c, port - offset, **kw))
        yield
    finally:
        for n, v in saved.items():
            setattr(XCONF.SocketConf, n, v)
        cls.create = saved_create


class Sim:
    def __init__(self, thread: ServerThread, port: int, trace: Trace):
        self.thread, self.port, self.trace = thread, port, trace

    def call(self, fn: Callable[[Controller], Any]) -> Any:
        return self.thread.call(fn)

    def admin(self, request: dict[str, Any]) -> dict[str, Any]:
        """One JSON request on the admin port (sim/admin.py), as `lite6 sim fault` sends it."""
        reply = admin_request("127.0.0.1", self.port, request)
        assert reply.get("ok"), reply
        return reply

    def set_speed(self, factor: float) -> None:
        """Change the time factor without a jump in simulated time."""
        self.call(lambda c: c.set_speed(factor))


@pytest.fixture(scope="module")
def sim() -> Iterator[Sim]:
    ctl = Controller(speed=SPEED)
    trace = Trace()
    thread, port = _start_server(ctl, trace)
    try:
        yield Sim(thread, port, trace)
    finally:
        thread.stop()


@pytest.fixture(scope="module")
def arm(sim: Sim) -> Iterator[Guarded]:
    from xarm.version import __version__

    if __version__ != SDK_VERSION:
        pytest.fail(f"xarm-python-sdk {__version__} installed; these tests patch {SDK_VERSION}'s internals")
    from xarm.wrapper import XArmAPI

    with sdk_ports_shifted(sim.port - 502):
        # a silent controller makes the constructor retry GET_VERSION for ~4 minutes: watchdog it
        sdk = guarded(XArmAPI, "127.0.0.1", forbid_uds=True, guard=15.0, what="XArmAPI()")
        try:
            yield Guarded(sdk)
        finally:
            guarded(sdk.disconnect, guard=5.0, what="disconnect")


# -- helpers ---------------------------------------------------------------------------------

def angle_diff(a: float, b: float) -> float:
    return (a - b + 180.0) % 360.0 - 180.0


def pose_error(got, want) -> tuple[float, float]:
    """(max position error mm, max orientation error deg) of two (x, y, z, roll, pitch, yaw) poses."""
    pos = max(abs(g - w) for g, w in zip(got[:3], want[:3]))
    ang = max(abs(angle_diff(g, w)) for g, w in zip(got[3:6], want[3:6]))
    return pos, ang


def joints_error(got, want) -> float:
    return max(abs(g - w) for g, w in zip(got[:6], want[:6]))


def at_pose(got, want) -> bool:
    pos, ang = pose_error(got, want)
    return pos <= POS_TOL and ang <= ANG_TOL


def make_ready(arm: Guarded, mode: int = 0) -> None:
    """Whatever a previous test left: clear errors, enable, mode, state 0, as the manual says."""
    if arm.error_code or arm.warn_code:
        assert arm.clean_error() == 0
        assert arm.clean_warn() == 0
    assert arm.motion_enable(True) == 0
    assert arm.set_mode(mode) == 0
    assert arm.set_state(0) == 0
    assert wait_until(lambda: arm.mode == mode and arm.state in (0, 1, 2) and arm.error_code == 0, 2.0), \
        (arm.mode, arm.state, arm.error_code)


def feedback_fields(frame: bytes) -> dict[str, int]:
    tid, _protocol, length = struct.unpack(">HHH", frame[:6])
    return {"tid": tid, "length": length, "type": frame[8], "register": frame[9], "code": frame[12]}


# -- connect -----------------------------------------------------------------------------------

def test_connect_recognises_a_lite6(arm: Guarded, sim: Sim) -> None:
    assert arm.connected
    assert arm.axis == 6
    assert arm.device_type == 9
    assert arm.version.endswith("v2.5.5"), arm.version
    assert arm.version_number == (2, 5, 5)
    assert arm.version_number >= (2, 0, 102)  # so wait=True uses register-254 feedback frames
    code, sn = arm.get_robot_sn()
    assert (code, sn) == (0, "LI1006SIM00001")
    # the first request is GET_VERSION with protocol 2 and tid 1; every later one carries protocol 3
    register, tid, protocol, _ = sim.trace.requests[0]
    assert (register, tid, protocol) == (1, 1, 2)
    assert sim.trace.requests[1:] and all(r[2] == 3 for r in sim.trace.requests[1:])
    # the rich report (30002) has been parsed (it sets arm type, axis and board ids) and agrees
    assert wait_until(lambda: (arm.master_id, arm.slave_id) == (0xAA, 0x55), 1.0), (arm.master_id, arm.slave_id)
    assert arm.axis == 6 and arm.device_type == 9
    assert len(arm.angles) >= 6 and len(arm.position) == 6


def test_enable_mode_state(arm: Guarded) -> None:
    assert arm.get_state() == (0, 4)  # a fresh simulator is stopped, as after power-on
    assert arm.motion_enable(True) == 0
    assert wait_until(lambda: arm.motor_enable_states[:6] == [1] * 6, 1.0), arm.motor_enable_states
    assert arm.set_mode(0) == 0
    assert arm.get_state()[1] in (4, 5)  # a mode change leaves the arm stopped / reset
    assert arm.set_state(0) == 0
    code, state = arm.get_state()
    assert code == 0 and state in (0, 2)
    assert wait_until(lambda: arm.state in (0, 2) and arm.mode == 0, 1.0), (arm.state, arm.mode)
    assert arm.error_code == 0 and arm.warn_code == 0
    assert arm.get_err_warn_code() == (0, [0, 0])


# -- motion with wait=True -----------------------------------------------------------------------

def test_set_position_wait(arm: Guarded, sim: Sim) -> None:
    make_ready(arm)
    mark = sim.trace.mark()
    assert arm.set_position(*HOME, speed=200, mvacc=2000, wait=True, timeout=10) == 0
    # the motion is over when wait=True returns; the report stream shows it within a push
    assert wait_until(lambda: at_pose(arm.position, HOME), REPORT_LAG), arm.position
    assert arm.state == 2 and arm.mode == 0 and arm.error_code == 0
    code, pose = arm.get_position()
    assert code == 0 and at_pose(pose, HOME), pose
    # it finished on the feedback frame: 254 (mask with "motion finished"), 21, 254 back to 0
    requests, feedback = sim.trace.since(mark)
    regs = [r[0] for r in requests]
    move = next(r for r in requests if r[0] == 21)
    i = regs.index(21)
    assert regs[i - 1] == 254 and requests[i - 1][3][0] & 2 and regs[i + 1] == 254 and requests[i + 1][3] == b"\x00"
    done = [feedback_fields(f) for f in feedback]
    assert {"tid": move[1], "length": 15, "type": 2, "register": 21, "code": 0} in done, done


def test_set_servo_angle_wait(arm: Guarded) -> None:
    make_ready(arm)
    assert arm.set_servo_angle(angle=JOINTS_A, speed=50, mvacc=500, wait=True, timeout=10) == 0
    assert wait_until(lambda: joints_error(arm.angles, JOINTS_A) <= ANG_TOL, REPORT_LAG), arm.angles
    assert arm.state == 2 and arm.mode == 0 and arm.error_code == 0
    code, angles = arm.get_servo_angle()
    assert code == 0 and joints_error(angles, JOINTS_A) <= ANG_TOL, angles
    # and the TCP is where forward kinematics puts it
    want = list(kin.fk([math.radians(a) for a in JOINTS_A]))
    want = [*want[:3], *map(math.degrees, want[3:])]
    assert at_pose(arm.position, want), (arm.position, want)


def test_wait_true_takes_the_motion_time(arm: Guarded) -> None:
    """wait=True returns when the move is done, not before: 100 mm at 100 mm/s is ~1 s simulated."""
    make_ready(arm)
    assert arm.set_position(*HOME, speed=200, wait=True, timeout=10) == 0
    target = [HOME[0], HOME[1] + 100.0, *HOME[2:]]
    t0 = time.monotonic()
    assert arm.set_position(*target, speed=100, mvacc=5000, wait=True, timeout=10) == 0
    elapsed = (time.monotonic() - t0) * SPEED  # simulated seconds
    # the trapezoid lasts 100/100 + 100/5000 = 1.02 s; the SDK's call overhead (and this
    # machine's occasional scheduling stall) is real time, multiplied here by SPEED
    assert 1.02 - 0.01 <= elapsed <= 1.02 + 0.3 * SPEED, elapsed
    assert at_pose(arm.get_position()[1], target)


def test_report_shows_the_end_of_a_motion_at_once(arm: Guarded) -> None:
    """wait=False, nobody polls: the report stream alone tells when the move ends (not 5 Hz later)."""
    make_ready(arm)
    assert arm.set_position(*HOME, speed=200, wait=True, timeout=10) == 0
    duration = (50 / 100 + 100 / 5000) / SPEED  # real s: 50 mm at 100 mm/s, 5000 mm/s^2
    late = []
    for dy in (50.0, -50.0, 50.0, -50.0, 50.0):
        target = [HOME[0], arm.position[1] + dy, *HOME[2:]]
        sent = time.monotonic()  # before the request: its round trip must not count as early
        assert arm.set_position(*target, speed=100, mvacc=5000, wait=False) == 0
        # moving, or (after a scheduling stall longer than the move) already there
        assert wait_until(lambda t=target: arm.state == 1 or at_pose(arm.position, t), 0.5)
        assert wait_until(lambda t=target: arm.state == 2 and at_pose(arm.position, t), duration + 1.0)
        late.append(time.monotonic() - sent - duration)
        assert at_pose(arm.position, target), (arm.position, target)
    # ~10 ms (one develop period) typically; pushed only at 5 Hz it would be 0-200 ms. The median
    # of five keeps a scheduling stall of this machine (tens of ms, now and then) from failing it.
    # Timed from before the request, a move can only seem early by the report's own resolution
    # (one develop period, 10 ms), never by this machine's load, which only makes it later.
    # A report pushed at 5 Hz has a median near 100 ms; 80 ms leaves a loaded machine its stalls.
    assert all(-0.01 <= x <= 0.5 for x in late) and statistics.median(late) <= 0.08, late


# -- kinematics ----------------------------------------------------------------------------------

FK_CASES = [
    [0.0, 30.0, 60.0, 0.0, 30.0, 0.0],
    [20.0, -10.0, 50.0, 30.0, 40.0, -60.0],
    [-45.0, 45.0, 90.0, 10.0, -30.0, 90.0],
    [120.0, 10.0, 20.0, -90.0, 70.0, 45.0],
]


@pytest.mark.parametrize("angles", FK_CASES, ids=lambda a: "_".join(f"{v:g}" for v in a))
def test_forward_and_inverse_kinematics_agree(arm: Guarded, sim: Sim, angles: list[float]) -> None:
    want = list(kin.fk([math.radians(a) for a in angles]))
    want_deg = [*want[:3], *map(math.degrees, want[3:])]
    code, pose = arm.get_forward_kinematics(angles)
    assert code == 0
    pos, ang = pose_error(pose, want_deg)
    assert pos <= 1e-3 and ang <= 1e-3, (pose, want_deg)
    # fw 2.5.5 < 2.7.103: the SDK sends no reference joints; the controller uses its current ones
    reference = sim.call(lambda c: c.joints)
    expect = kin.ik(want, reference=reference, limits=kin.JOINT_LIMITS)
    assert expect is not None
    code, got = arm.get_inverse_kinematics(want_deg)
    assert code == 0
    assert joints_error(got, [math.degrees(q) for q in expect]) <= 1e-3, (got, expect)
    back = list(kin.fk([math.radians(a) for a in got[:6]]))
    assert pose_error([*back[:3], *map(math.degrees, back[3:])], want_deg)[0] <= 1e-3


# -- errors and recovery ---------------------------------------------------------------------------

def test_unreachable_target_then_recovery(arm: Guarded) -> None:
    make_ready(arm)
    assert arm.set_position(*HOME, speed=200, wait=True, timeout=10) == 0
    code = arm.set_position(900, 0, 200, 180, 0, 0, speed=200, wait=True, timeout=5)
    assert code == 1  # APIState.HAS_ERROR: the reply carries the error bit
    assert wait_until(lambda: arm.error_code == 21 and arm.state == 4, 1.0), (arm.error_code, arm.state)
    assert arm.has_error
    assert arm.get_err_warn_code() == (0, [21, 0])
    assert arm.motor_enable_states[:6] == [0] * 6  # an error turns the motors off
    # nothing moves until the error is cleared
    assert arm.set_position(HOME[0], HOME[1] + 20, *HOME[2:], speed=200, wait=True, timeout=5) == 1
    assert at_pose(arm.get_position()[1], HOME)
    # the recovery sequence
    assert arm.clean_error() == 0
    assert arm.motion_enable(True) == 0
    assert arm.set_state(0) == 0
    assert wait_until(lambda: arm.error_code == 0 and arm.state in (0, 2), 1.0), (arm.error_code, arm.state)
    target = [HOME[0], HOME[1] + 30.0, HOME[2] - 20.0, *HOME[3:]]
    assert arm.set_position(*target, speed=200, wait=True, timeout=10) == 0
    assert at_pose(arm.get_position()[1], target)
    assert wait_until(lambda: at_pose(arm.position, target), REPORT_LAG)


# -- tool IO, the Lite 6 gripper and the vacuum gripper ------------------------------------------------

def test_tool_gpio(arm: Guarded, sim: Sim) -> None:
    make_ready(arm)
    sim.admin({"set": {"tool_inputs": 0b10, "tool_analog": [4095, 2048]}})
    assert arm.get_tgpio_digital() == (0, [0, 1, 0, 0])
    assert arm.get_tgpio_digital(1) == (0, 1)
    code, analog = arm.get_tgpio_analog()
    assert code == 0 and analog == pytest.approx([3.3, 2048 * 3.3 / 4095], abs=1e-6)
    assert arm.get_tgpio_analog(1) == (0, pytest.approx(2048 * 3.3 / 4095, abs=1e-6))
    for io, value, outputs in ((0, 1, [1, 0]), (1, 1, [1, 1]), (0, 0, [0, 1]), (1, 0, [0, 0])):
        assert arm.set_tgpio_digital(io, value) == 0
        code, levels = arm.get_tgpio_output_digital()
        assert code == 0 and levels[:2] == outputs, (io, value, levels)
    sim.admin({"set": {"tool_inputs": 0, "tool_analog": [0, 0]}})
    assert arm.get_tgpio_digital() == (0, [0, 0, 0, 0])


def test_lite6_gripper(arm: Guarded, sim: Sim) -> None:
    make_ready(arm)
    for action, outputs, state in ((arm.open_lite6_gripper, [1, 0], "open"),
                                   (arm.close_lite6_gripper, [0, 1], "closed"),
                                   (arm.stop_lite6_gripper, [0, 0], "stopped")):
        assert action() == 0
        assert arm.get_tgpio_output_digital()[1][:2] == outputs
        assert sim.call(lambda c: c.s.io.gripper) == state


def test_vacuum_gripper(arm: Guarded, sim: Sim) -> None:
    make_ready(arm)
    sim.admin({"set": {"object_present": 0}})
    # nothing under the cup: the vacuum sensor never reports, the SDK times out (41)
    assert arm.set_vacuum_gripper(True, wait=True, timeout=0.3) == 41
    assert arm.get_vacuum_gripper() == (0, 0)
    sim.admin({"set": {"object_present": 1}})
    assert arm.get_vacuum_gripper() == (0, 1)
    assert arm.set_vacuum_gripper(False, wait=True, timeout=2) == 0
    assert arm.get_vacuum_gripper() == (0, -1)  # XArmAPI checks TO0/TO1 first: -1 = suction off
    assert arm.get_tgpio_digital(0) == (0, 0)  # and the sensor no longer senses the object
    assert arm.set_vacuum_gripper(True, wait=True, timeout=2) == 0
    assert arm.get_vacuum_gripper() == (0, 1)
    assert sim.call(lambda c: c.s.io.gripper) == "open"
    assert arm.set_vacuum_gripper(False, wait=True, timeout=2) == 0
    sim.admin({"set": {"object_present": 0}})


# -- controller GPIO -------------------------------------------------------------------------------------

def test_controller_gpio(arm: Guarded, sim: Sim) -> None:
    make_ready(arm)
    # digital inputs, as wired to the box (set through the admin port)
    sim.admin({"set": {"controller_inputs": 0b1010_0101}})
    assert arm.get_cgpio_digital() == (0, [1, 0, 1, 0, 0, 1, 0, 1])
    assert arm.get_cgpio_digital(2) == (0, 1) and arm.get_cgpio_digital(3) == (0, 0)
    # digital outputs: read back through register 139 and the rich report
    assert arm.set_cgpio_digital(3, 1) == 0
    assert arm.set_cgpio_digital(6, 1) == 0
    assert arm.set_cgpio_digital(6, 0) == 0
    code, states = arm.get_cgpio_state()
    assert code == 0 and states[5] & 0xFF == 0b1000, states
    assert wait_until(lambda: arm.cgpio_states[5] & 0xFF == 0b1000, 1.0), arm.cgpio_states
    assert sim.call(lambda c: c.s.io.controller_outputs) == 0b1000
    # analog outputs (volts -> raw 0-4095 for 0-10 V) and inputs
    assert arm.set_cgpio_analog(0, 2.5) == 0
    assert arm.set_cgpio_analog(1, 7.5) == 0
    code, states = arm.get_cgpio_state()
    assert code == 0 and states[8:10] == pytest.approx([2.5, 7.5], abs=10 / 4095), states
    sim.admin({"set": {"analog_in": [4095, 1638]}})
    code, analog = arm.get_cgpio_analog()
    assert code == 0 and analog == pytest.approx([10.0, 1638 * 10 / 4095], abs=1e-6)
    assert arm.get_cgpio_analog(0) == (0, pytest.approx(10.0, abs=1e-6))
    assert wait_until(lambda: arm.cgpio_states[6:8] == pytest.approx([10.0, 4.0], abs=0.01), 1.0), \
        arm.cgpio_states
    assert arm.set_cgpio_digital(3, 0) == 0
    sim.admin({"set": {"controller_inputs": 0, "analog_in": [0, 0]}})


# -- the tool's RS-485 and its Modbus-RTU device (docs/PROTOCOL.md §6.15) ---------------------------------

def test_tool_modbus_rtu(arm: Guarded, sim: Sim) -> None:
    make_ready(arm)
    assert arm.get_tgpio_modbus_baudrate() == (0, 2000000)  # the simulator's default, the device's too
    # write three holding registers (16), read them back (3), the device's echo and data as the SDK returns them
    assert arm.getset_tgpio_modbus_data([0x01, 0x10, 0x00, 0x01, 0x00, 0x03, 0x06, 0, 10, 0, 20, 0x12, 0x34]) == \
        (0, [0x01, 0x10, 0x00, 0x01, 0x00, 0x03])
    assert arm.getset_tgpio_modbus_data([0x01, 0x03, 0x00, 0x00, 0x00, 0x04]) == \
        (0, [0x01, 0x03, 0x08, 0, 0, 0, 10, 0, 20, 0x12, 0x34])
    assert sim.call(lambda c: c.s.io.modbus_holding[:4]) == (0, 10, 20, 0x1234)
    # input registers (4), coils (5, then 1), and an exception: address 7 + 2 runs past the map
    assert arm.getset_tgpio_modbus_data([0x01, 0x04, 0x00, 0x00, 0x00, 0x02]) == (0, [1, 4, 4, 0, 100, 0, 200])
    assert arm.getset_tgpio_modbus_data([0x01, 0x05, 0x00, 0x02, 0xFF, 0x00])[0] == 0
    assert arm.getset_tgpio_modbus_data([0x01, 0x01, 0x00, 0x00, 0x00, 0x08]) == (0, [1, 1, 1, 0b100])
    assert arm.getset_tgpio_modbus_data([0x01, 0x03, 0x00, 0x07, 0x00, 0x02]) == (0, [1, 0x83, 2])
    assert arm.getset_tgpio_modbus_data([0x01, 0x2B, 0x0E, 0x01, 0x00]) == (0, [1, 0xAB, 1])
    # transparent transmission: the SDK adds the CRC (auto_crc), the reply carries the device's
    code, reply = arm.getset_tgpio_modbus_data([0x01, 0x04, 0x00, 0x07, 0x00, 0x01],
                                               is_transparent_transmission=True, auto_crc=True)
    assert code == 0 and reply == [1, 4, 2, 0x03, 0x20, *_crc([1, 4, 2, 0x03, 0x20])]
    # the timeouts, Modbus-RTU (123 / common parameter 4) and transparent (240 / 5)
    assert arm.set_tgpio_modbus_timeout(20) == 0
    assert arm.set_tgpio_modbus_timeout(30, is_transparent_transmission=True) == 0
    assert arm.get_tgpio_modbus_timeout() == (0, 20)
    assert arm.get_tgpio_modbus_timeout(is_transparent_transmission=True) == (0, 30)
    assert arm.set_tgpio_modbus_timeout(100) == 0


def _crc(data: list[int]) -> list[int]:
    from lite6cli.protocol.modbus_rtu import with_crc

    return list(with_crc(bytes(data))[-2:])


READ_ONE = [0x01, 0x03, 0x00, 0x00, 0x00, 0x01]  # holding register 0 of unit 1


def _no_reply_then_recover(arm: Guarded, undo: Callable[[], int]) -> None:
    """No reply: the controller's error 19 as the SDK sees it; clear it, undo the cause, read again."""
    assert arm.getset_tgpio_modbus_data(READ_ONE) == (1, [])
    # the SDK learns the error from the report stream, which may arrive after the reply
    assert wait_until(lambda: arm.error_code == 19, 5.0), arm.error_code
    assert arm.clean_error() == 0
    assert undo() == 0
    make_ready(arm)
    assert arm.getset_tgpio_modbus_data(READ_ONE)[0] == 0


def test_tool_modbus_rtu_at_the_wrong_baud_rate_gets_no_reply(arm: Guarded, sim: Sim) -> None:
    make_ready(arm)
    assert arm.set_tgpio_modbus_baudrate(115200) == 0  # index 5 to 0x1A0B, the end board's soft reboot
    assert arm.get_tgpio_modbus_baudrate() == (0, 115200)
    assert sim.call(lambda c: c.s.io.tool_baud_index) == 5
    # the device still listens at 2 Mbit/s
    _no_reply_then_recover(arm, lambda: arm.set_tgpio_modbus_baudrate(2000000))
    # a timeout shorter than the bus time gets no reply either
    assert arm.set_tgpio_modbus_timeout(1) == 0
    _no_reply_then_recover(arm, lambda: arm.set_tgpio_modbus_timeout(100))


# -- servo streaming at the real rate ---------------------------------------------------------------------

STREAM_HZ = 100
STREAM_S = 5.0
SERVO_BASE = [0.0, 20.0, 40.0, 0.0, 20.0, 0.0]  # deg
SERVO_AMPL = [20.0, 10.0, 10.0, 20.0, 10.0, 20.0]  # deg; peak 50 deg/s = 0.5 deg per target, < 180 deg/s
SERVO_PERIOD = 2.5  # s
MATCH_TOL = 0.02  # deg


def servo_target(t: float) -> list[float]:
    s = math.sin(2 * math.pi * t / SERVO_PERIOD)
    return [b + a * s for b, a in zip(SERVO_BASE, SERVO_AMPL)]


def trailing(joints: list[float], t: float, sent: list[tuple[float, list[float]]], n_sent: int,
             window: int = 30) -> float | None:
    """For how long, at time `t`, the arm has been behind the stream (0: at the newest target).

    Joint by joint: a joint is at a recent target or moving (monotonically, at most at the joint
    speed limit) from one target towards the next, so its value lies between two consecutive
    targets a and a+1; it has been trailing since target a+1 was sent. A pause in the stream
    (a stalled sending thread) therefore does not count as lag, and targets sent in a burst
    after a stall are allowed to be approached at the speed limit. None: off the stream.
    """
    worst = 0.0
    for i, q in enumerate(joints[:6]):
        if abs(q - sent[n_sent - 1][1][i]) <= MATCH_TOL:
            continue
        for a in range(n_sent - 2, max(-1, n_sent - 1 - window), -1):
            lo, hi = sorted((sent[a][1][i], sent[a + 1][1][i]))
            if lo - MATCH_TOL <= q <= hi + MATCH_TOL:
                worst = max(worst, t - sent[a + 1][0])
                break
        else:
            return None
    return worst


def test_the_sdk_queues_up_to_its_largest_max_cmdnum(arm: Guarded) -> None:
    """XArmAPI(max_cmdnum=1024) queues without waiting until 1024 commands are buffered: the
    controller must take them all without warning 11 (docs/PROTOCOL.md §15.14)."""
    make_ready(arm)
    saved = arm.sdk._arm._max_cmd_num
    arm.sdk._arm._max_cmd_num = 1024  # what the constructor's max_cmdnum=1024 sets
    try:
        codes = guarded(lambda: [arm.sdk.set_pause_time(1.0) for _ in range(1000)], guard=60.0, what="queue")
        assert set(codes) == {0}
        code, (err, warn) = arm.get_err_warn_code()
        assert (code, err, warn) == (0, 0, 0)
        code, cmdnum = arm.get_cmdnum()
        assert code == 0 and cmdnum > 900  # a few have run meanwhile (1 simulated s each)
    finally:
        arm.sdk._arm._max_cmd_num = saved
        assert arm.set_state(4) == 0
        make_ready(arm)


def test_playback_waits_on_mode_11_without_feedback(arm: Guarded, sim: Sim) -> None:
    """Without register-254 feedback the SDK's playback wait watches the reported mode for 11
    (docs/PROTOCOL.md §15.13): it must return 0 at the end, not time out."""
    make_ready(arm)
    assert arm.set_servo_angle(angle=[0.0] * 6, speed=100, wait=True, timeout=10) == 0
    assert arm.start_record_trajectory() == 0
    assert arm.set_servo_angle(angle=[30.0, 0.0, 10.0, 0.0, 0.0, 0.0], speed=30, wait=True, timeout=10) == 0
    assert arm.stop_record_trajectory() == 0
    assert arm.save_record_trajectory("sdk_mode11", wait=True, timeout=5) == 0
    assert arm.set_servo_angle(angle=[0.0] * 6, speed=100, wait=True, timeout=10) == 0
    sim.set_speed(1.0)  # a playback of about a second: long enough for the SDK's 0.1 s polling
    arm.sdk._arm._support_feedback = False  # what the SDK does with firmware before 2.0.102
    try:
        seen: list[int] = []
        watcher = threading.Thread(target=lambda: [seen.append(arm.sdk.mode) or time.sleep(0.02)
                                                   for _ in range(100)], daemon=True)
        watcher.start()
        t0 = time.monotonic()
        assert arm.playback_trajectory(times=1, filename="sdk_mode11", wait=True) == 0
        assert time.monotonic() - t0 < 4.0  # ended by the arm stopping, not by a 5 s timeout
        watcher.join(3)
        assert 11 in seen
        assert joints_error(arm.angles, [30.0, 0.0, 10.0, 0.0, 0.0, 0.0]) <= ANG_TOL
        assert wait_until(lambda: arm.mode == 0, 1.0)  # the SDK sets mode 0 itself afterwards
    finally:
        arm.sdk._arm._support_feedback = True
        sim.set_speed(SPEED)
        make_ready(arm)


def test_servo_j_stream_followed_in_real_time(arm: Guarded, sim: Sim) -> None:
    """Servo targets come at the wall-clock rate, so the simulator runs at factor 1 meanwhile:
    at factor 10 it would follow any stream ten times too fast and hide a lagging follower."""
    make_ready(arm)
    assert arm.set_servo_angle(angle=SERVO_BASE, speed=100, wait=True, timeout=10) == 0
    sim.set_speed(1.0)
    try:
        make_ready(arm, mode=1)
        sent: list[tuple[float, list[float]]] = []  # send time, target (deg)
        samples: list[tuple[float, int, list[float]]] = []  # time, targets sent so far, report joints
        period = 1.0 / STREAM_HZ

        def stream() -> None:
            sdk = arm.sdk  # the whole stream runs under one watchdog below
            t0 = time.perf_counter()
            for k in range(int(STREAM_S * STREAM_HZ) + 1):
                delay = t0 + k * period - time.perf_counter()  # absolute deadlines: 100 Hz on average
                if delay > 0:
                    time.sleep(delay)
                samples.append((time.perf_counter(), len(sent), list(sdk.angles[:6])))
                target = servo_target(k * period)
                code = sdk.set_servo_angle_j(target, is_radian=False)
                assert code == 0, (k, code)
                sent.append((time.perf_counter(), target))

        t_start = time.perf_counter()
        guarded(stream, guard=STREAM_S + 10, what="servo stream")
        wall = time.perf_counter() - t_start
        assert wall < STREAM_S * 1.1, f"could not stream at {STREAM_HZ} Hz: {wall:.2f} s"

        # the arm ends on the last target
        last = sent[-1][1]
        assert wait_until(lambda: joints_error(arm.angles, last) <= ANG_TOL, 0.2), (arm.angles, last)
        code, angles = arm.get_servo_angle()
        assert code == 0 and joints_error(angles, last) <= ANG_TOL, (angles, last)
        assert arm.mode == 1 and arm.error_code == 0 and arm.state in (1, 2)

        # on the way, every report sample shows the arm at (or just past) a target sent shortly before
        lags = [trailing(joints, t, sent, n) for t, n, joints in samples[10:]]
        off = sum(lag is None for lag in lags)
        assert off <= len(lags) // 100, f"{off} of {len(lags)} report samples are off the stream"
        got = sorted(lag for lag in lags if lag is not None)
        median, p90 = statistics.median(got), got[int(0.9 * (len(got) - 1))]
        # at the newest target when the next one is due, or one period behind (the 100 Hz report
        # push and the stream are not in phase); the few percent of larger lags are scheduling
        # stalls of the machine (a bare sleep loop here oversleeps by 20-100 ms about once in 100).
        # A follower at a quarter of the real rate has ~20 % of samples over 50 ms.
        assert median <= 1.5 * period and p90 <= 0.05 and got[-1] <= 0.5, (median, p90, got[-1])
        # and it really travelled along the stream (a stuck arm matches no moving target anyway)
        j1 = [sample[2][0] for sample in samples]
        assert max(j1) - min(j1) >= 1.9 * SERVO_AMPL[0]
    finally:
        sim.set_speed(SPEED)
        make_ready(arm, mode=0)


# -- calibration (docs/PROTOCOL.md §6.16) ----------------------------------------------------------

def test_sdk_calibrations_recover_a_known_tool_and_frame(arm: Guarded) -> None:
    make_ready(arm)
    tool, tip = [10.0, -5.0, 70.0], [250.0, 20.0, 90.0]
    four = []
    for tilt in [(180, 0, 0), (160, 0, 10), (180, 20, -20), (170, -15, 30)]:
        R = kin.rpy_to_matrix(*map(math.radians, tilt))
        four.append([*(float(v) for v in tip - R @ tool), *tilt])  # the flange's pose, degrees
    code, xyz = arm.calibrate_tcp_coordinate_offset(four)
    assert code == 0 and xyz == pytest.approx(tool, abs=0.01), (code, xyz)
    code, rpy = arm.calibrate_tcp_orientation_offset([180, 0, 0], [180, 0, 90])
    assert code == 0 and [angle_diff(a, b) for a, b in zip(rpy, [0, 0, -90])] == pytest.approx([0, 0, 0], abs=1e-3)
    # a frame turned 90 deg about z at (300, -100, 50): +x along the base's +y
    three = [[300, -100, 50, 180, 0, 0], [300, 0, 50, 180, 0, 0], [250, -100, 50, 180, 0, 0]]
    code, rpy_ub = arm.calibrate_user_orientation_offset(three)
    assert code == 0 and rpy_ub == pytest.approx([0, 0, -90], abs=1e-3), (code, rpy_ub)
    code, xyz = arm.calibrate_user_coordinate_offset(rpy_ub, [300, -100, 50])
    assert code == 0 and xyz == pytest.approx([100, 300, -50], abs=0.01), (code, xyz)


def test_sdk_calibration_from_alike_poses_is_refused(arm: Guarded) -> None:
    make_ready(arm)
    # the SDK passes a warning on a read as code 0: the answer is zeros and the warning is 12
    code, xyz = arm.calibrate_tcp_coordinate_offset([[250, 0, 160, 180, 0, 0]] * 4)
    assert list(xyz) == [0, 0, 0] and wait_until(lambda: arm.warn_code == 12, 1.0), (code, xyz, arm.warn_code)
    assert arm.clean_warn() == 0


# -- what the controller says is executing, and how long a recording is -------------------------

def test_register_69_names_the_executing_motion_command(arm: Guarded, sim: Sim) -> None:
    """GET_MOVEMENT (69) answers the register of the command being executed (the vendor's
    register list: 0x17 a joint move, 0x15 a line), 0 when nothing runs (docs/PROTOCOL.md §6.6)."""
    make_ready(arm)
    # from known joints: a line home from wherever the tests before left the arm may cross a
    # singularity (error 24), and which tests ran before depends on how the suite was split
    assert arm.set_servo_angle(angle=JOINTS_A, speed=60, wait=True, timeout=10) == 0
    assert arm.set_position(*HOME, speed=200, wait=True, timeout=10) == 0
    assert arm.sdk._arm.get_movement() == (0, 0)
    sim.set_speed(1.0)
    try:
        assert arm.set_position(x=HOME[0] + 40, y=HOME[1], z=HOME[2], roll=HOME[3], pitch=HOME[4], yaw=HOME[5],
                                speed=20, wait=False) == 0
        assert wait_until(lambda: arm.sdk._arm.get_movement() == (0, 0x15), 5.0)
        assert arm.set_state(4) == 0
        make_ready(arm)
        q = arm.get_servo_angle()[1][:6]
        assert arm.set_servo_angle(angle=[q[0] + 30, *q[1:6]], speed=10, wait=False) == 0
        assert wait_until(lambda: arm.sdk._arm.get_movement() == (0, 0x17), 5.0)
    finally:
        sim.set_speed(SPEED)
        arm.set_state(4)
        make_ready(arm)
    assert wait_until(lambda: arm.sdk._arm.get_movement() == (0, 0), 2.0)


def test_record_seconds_count_during_and_after_a_recording(arm: Guarded) -> None:
    """get_record_seconds (common info 50) is the recorded duration during a recording and after it."""
    make_ready(arm)
    assert arm.set_servo_angle(angle=[0.0] * 6, speed=100, wait=True, timeout=10) == 0
    assert arm.start_record_trajectory() == 0
    assert arm.set_servo_angle(angle=[30.0, 0.0, 10.0, 0.0, 0.0, 0.0], speed=30, wait=True, timeout=10) == 0
    code, during = arm.get_record_seconds()
    assert code == 0 and during >= 0.9  # a 30° joint move at 30°/s lasts at least a second
    assert arm.stop_record_trajectory() == 0
    code, after = arm.get_record_seconds()
    assert code == 0 and after >= during
    assert arm.set_servo_angle(angle=[0.0] * 6, speed=100, wait=True, timeout=10) == 0
    assert arm.get_record_seconds() == (0, after)  # stopped: it no longer grows


def test_save_and_load_without_a_time_limit_end_on_the_feedback(arm: Guarded) -> None:
    """With feedback the SDK waits for the type-64 frame of SAVE_TRAJ / LOAD_TRAJ, with no time
    limit when it is given none (the C++ SDK's playback load does so): the simulator sends it."""
    make_ready(arm)
    assert arm.start_record_trajectory() == 0
    assert arm.set_servo_angle(angle=[20.0, 0.0, 10.0, 0.0, 0.0, 0.0], speed=60, wait=True, timeout=10) == 0
    assert arm.stop_record_trajectory() == 0
    inner = arm.sdk._arm
    assert inner._support_feedback
    waited: list[tuple[int, int]] = []  # (code, feedback code): -1 when the SDK saw no frame
    original = inner._wait_feedback
    inner._wait_feedback = lambda *a, **kw: waited.append(original(*a, **kw)) or waited[-1]
    try:
        assert arm.save_record_trajectory("sdk_fb", wait=True, timeout=None) == 0
        assert arm.load_trajectory("sdk_fb", wait=True, timeout=None) == 0
        assert arm.load_trajectory("sdk_no_such", wait=True, timeout=None) != 0
        assert arm.playback_trajectory(times=1, filename="sdk_fb", wait=True) == 0
    finally:
        inner._wait_feedback = original
    # the Python SDK gives up after half a second in state 2 (-1); the C++ SDK waits on: the frame
    assert waited == [(0, 0), (0, 0), (0, 1), (0, 0), (0, 0)]
    # the report stream shows where the playback ended (a report may still be on its way)
    assert wait_until(lambda: joints_error(arm.angles, [20.0, 0.0, 10.0, 0.0, 0.0, 0.0]) <= ANG_TOL, 5.0), arm.angles
    make_ready(arm)


def test_the_cpp_sdks_task_feedback_sequence(arm: Guarded, sim: Sim) -> None:
    # the C++ SDK's task-feedback example, through this SDK: each cycle queues a synced output, a
    # line, a position-triggered analog output on the way to the next pose, five more lines, and
    # none waits, so far more than 36 (C36's limit) triggers are sent before the first is reached.
    # A trigger is armed when the queue reaches it (both SDKs hold it back like motion while the
    # buffer is full); feedback (mask 2 | 4 | 8): type 2 as each line ends, type 4 as each queued
    # output is triggered and as each trigger fires, nothing discarded.
    make_ready(arm)
    sim.set_speed(50)
    got: list[tuple[int, int, int]] = []
    base = [250.0, 0.0, 200.0, 180.0, 0.0, 0.0]
    poses = [[250, 0, 200], [250, 60, 200], [300, 60, 200], [300, -60, 200], [250, -60, 200], [250, 0, 200]]
    cycles = 40
    try:
        # from known joints: a line from wherever an earlier test left the arm may meet error 24
        assert arm.set_servo_angle(angle=[0, 10, 40, 0, 30, 0], speed=60, mvacc=500, wait=True) == 0
        assert arm.set_position(*base, speed=200, wait=True) == 0
        assert arm.set_feedback_type(14) == 0
        assert arm.register_feedback_callback(lambda d: got.append((d[8], d[9], d[12])))
        for _ in range(cycles):
            assert arm.set_cgpio_digital(0, 0) == 0
            assert arm.set_position(*poses[0], *base[3:], radius=0, speed=400, mvacc=10000) == 0
            assert arm.set_cgpio_analog_with_xyz(0, 1, [295, 60, 200], 5) == 0
            for p in poses[1:]:
                assert arm.set_position(*p, *base[3:], radius=0, speed=400, mvacc=10000) == 0
        lines = 6 * cycles
        assert wait_until(lambda: sum(1 for t, r, _ in got if (t, r) == (2, 21)) >= lines, 30.0), len(got)
        assert wait_until(lambda: len(got) >= lines + 2 * cycles, REPORT_LAG + 1), len(got)
        assert wait_until(lambda: arm.state == 2, REPORT_LAG + 1) and arm.error_code == 0, (arm.error_code, arm.state)
    finally:
        arm.release_feedback_callback()
        arm.set_feedback_type(0)
        sim.set_speed(SPEED)
    kinds = {k: sum(1 for x in got if x == k) for k in set(got)}
    # the first cycle's output ran at once (nothing was queued before it): triggered all the same
    assert kinds == {(2, 21, 0): lines, (4, 134, 0): cycles, (4, 147, 0): cycles}, kinds
