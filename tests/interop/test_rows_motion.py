"""docs/COVERAGE.md's motion, IO, state and trajectory rows against the SDK entries they claim.

Why: the table says `lite6 servo line` is set_servo_cartesian, `lite6 traj save` is
save_record_trajectory, and so on. A row is only true if the command sends what the entry sends,
with the same arguments. So each row here is a `Frames` case (row_cases.py): `lite6 --dry-run
--trace ARGS` against the frames the SDK's own command object writes for the same call, with
non-default values where the entry takes arguments, so a dropped or misencoded argument shows.

Where the SDK entry does arithmetic before it calls its command object (degrees to radians, pin
numbering), the lambda does the same conversion on the values the lite6 arguments carry. Rows that
send nothing on either side (connect, disconnect, set_timeout), live sequences (reset) and the
Studio HTTP service (delete_trajectory) have tests of their own below, listed in OWN_TESTS.

Two ways the SDK's bytes and ours differ on purpose, where the rows count all the same:
- the servo entries (set_servo_angle_j, set_servo_cartesian, set_servo_cartesian_aa) fill the
  speed/acc fields, which the SDK documents as "reserved", with its last-used speed and acc; lite6
  sends 0 there, as the manual says (docs/PROTOCOL.md §6.3). The cases give the SDK's command
  object 0 in those fields and compare every other byte;
- motion_enable, set_state and emergency_stop read GET_STATE after their write to refresh the
  SDK's own cached state (the entry returns only the code). `state set` reads it too; `enable` and
  `disable` do not, so those cases compare the write.
"""

from __future__ import annotations

import json
import math
import socket
import threading
import time

import pytest

from tests.helpers import private_env
from tests.inprocess import invoke

from .row_cases import Frames, Shown, StudioForward, check_frames
from .test_sdk_against_sim import Guarded, Sim, arm, make_ready, sdk_ports_shifted, sim, wait_until  # noqa: F401

R = math.radians
PI = math.pi


def _deg(*joints: float) -> list[float]:
    """Joint angles given in degrees, as the SDK's seven radian values (J7 0 on a six-axis arm)."""
    return [R(j) for j in joints] + [0.0]


CASES = [
    # motion_enable(enable, servo_id): MOTION_EN (11) with the joint and the flag; all joints are 8
    Frames("motion_enable", ("disable", "--joint", "3"), lambda c: c.motion_en(3, 0)),
    Frames("motion_enable", ("enable",), lambda c: c.motion_en(8, 1), match="contains"),  # then SET_STATE 0
    # set_state(state): SET_STATE (12), then the SDK reads GET_STATE, as `state set` reports it
    Frames("set_state", ("state", "set", "pause"), lambda c: (c.set_state(3), c.get_state())),
    Frames("set_state", ("state", "set", "decelerate"), lambda c: (c.set_state(6), c.get_state())),
    # emergency_stop(): set_state(4) (repeated until the report shows state 4, which one does)
    Frames("emergency_stop", ("state", "set", "stop"), lambda c: (c.set_state(4), c.get_state())),
    # move_gohome(speed, mvacc, wait=False): MOVE_HOME (25) with rad/s, rad/s^2, mvtime 0
    Frames("move_gohome", ("move", "home", "--speed", "30", "--acc", "600", "--no-wait"),
           lambda c: c.move_gohome(R(30), R(600), 0)),
    # reset(...): its last step is move_gohome with the same speed and acc (the rest: test below)
    Frames("reset", ("move", "home", "--speed", "25", "--acc", "400", "--no-wait"),
           lambda c: c.move_gohome(R(25), R(400), 0)),
    # set_servo_angle(angle=..., speed, mvacc): MOVE_JOINT (23); with radius: MOVE_JOINTB (24);
    # relative=True: MOVE_RELATIVE (83) with is_joint_motion 1 and the SDK's radius -1
    Frames("set_servo_angle", ("move", "joint", "20", "10", "30", "0", "40", "5", "--speed", "30", "--acc", "600",
                               "--no-wait"),
           lambda c: c.move_joint(_deg(20, 10, 30, 0, 40, 5), R(30), R(600), 0)),
    Frames("set_servo_angle", ("move", "joint", "20", "10", "30", "0", "40", "5", "--radius", "5", "--no-wait"),
           lambda c: c.move_jointb(_deg(20, 10, 30, 0, 40, 5), R(20), R(500), 5)),
    Frames("set_servo_angle", ("move", "joint", "5", "0", "-5", "0", "0", "0", "--relative", "--no-wait"),
           lambda c: c.move_relative(_deg(5, 0, -5, 0, 0, 0), R(20), R(500), 0, -1, True, False)),
    # set_servo_angle_j(angles): MOVE_SERVOJ (29), seven joints; speed, acc, mvtime reserved (0)
    Frames("set_servo_angle_j", ("servo", "joint", "10", "-5", "20", "0", "25", "3"),
           lambda c: c.move_servoj(_deg(10, -5, 20, 0, 25, 3), 0, 0, 0)),
    # set_servo_cartesian(mvpose, is_tool_coord): MOVE_SERVO_CART (30), the tool flag as the 9th fp32
    Frames("set_servo_cartesian", ("servo", "line", "250", "10", "200", "180", "0", "15"),
           lambda c: c.move_servo_cartesian([250, 10, 200, PI, 0, R(15)], 0, 0, 0)),
    Frames("set_servo_cartesian", ("servo", "line", "0", "0", "5", "0", "0", "0", "--tool"),
           lambda c: c.move_servo_cartesian([0, 0, 5, 0, 0, 0], 0, 0, 1)),
    # set_servo_cartesian_aa(pose, is_tool_coord, relative): MOVE_SERVO_CART_AA (93), s32 tool, u8 relative
    Frames("set_servo_cartesian_aa", ("servo", "line-aa", "250", "0", "200", "170", "0", "10"),
           lambda c: c.move_servo_cart_aa([250, 0, 200, R(170), 0, R(10)], 0, 0, 0, 0)),
    Frames("set_servo_cartesian_aa", ("servo", "line-aa", "0", "0", "-5", "0", "0", "2", "--tool", "--relative"),
           lambda c: c.move_servo_cart_aa([0, 0, -5, 0, 0, R(2)], 0, 0, 1, 1)),
    # vc_set_cartesian_velocity(speeds, is_tool_coord, duration): VC_SET_CARTV (82); no duration
    # bytes at the SDK's default -1
    Frames("vc_set_cartesian_velocity", ("velocity", "line", "20", "0", "10", "0", "0", "5", "--tool", "--duration", "1.5"),
           lambda c: c.vc_set_linev([20, 0, 10, 0, 0, R(5)], 1, 1.5)),
    Frames("vc_set_cartesian_velocity", ("velocity", "line", "0", "-15", "0", "3", "0", "0"),
           lambda c: c.vc_set_linev([0, -15, 0, R(3), 0, 0], 0, -1)),
    # set_pause_time(sltime): SLEEP_INSTT (26)
    Frames("set_pause_time", ("pause-for", "1.5", "--no-wait"), lambda c: c.sleep_instruction(1.5)),
    # set_servo_detach(servo_id): SET_BRAKE (18) with value 1
    Frames("set_servo_detach", ("brake", "release", "6", "--yes"), lambda c: c.set_brake(6, 1)),
    # system_control(value): SYSTEM_CONTROL (10), 1 shutdown, 2 reboot
    Frames("system_control", ("system", "reboot", "--yes"), lambda c: c.system_control(2)),
    Frames("system_control", ("system", "shutdown", "--yes"), lambda c: c.system_control(1)),
    # send_hex_cmd(datas): the whole frame as given (tid aside)
    Frames("send_hex_cmd", ("raw", "motion_en", "08", "01"),
           lambda c: c.send_hex_cmd(["00", "01", "00", "02", "00", "03", "0B", "08", "01"])),
    Frames("send_hex_cmd", ("raw", "sleep_instt", "00", "00", "c0", "3f"),
           lambda c: c.send_hex_cmd(["00", "07", "00", "02", "00", "05", "1A", "00", "00", "C0", "3F"])),
    # trajectories: SET_TRAJ_RECORD (61), SAVE_TRAJ (62), LOAD_TRAJ (63), PLAY_TRAJ (64)
    Frames("start_record_trajectory", ("traj", "record", "start"), lambda c: c.set_record_traj(1)),
    Frames("stop_record_trajectory", ("traj", "record", "stop"), lambda c: c.set_record_traj(0)),
    # save_record_trajectory / load_trajectory(name): the SDK adds `.traj` and reads the rw status
    # before and after; the name's 81 bytes are what must agree
    Frames("save_record_trajectory", ("traj", "save", "pick"), lambda c: c.save_traj("pick.traj", wait_time=0),
           match="contains"),
    Frames("save_record_trajectory", ("traj", "save", "place.traj"), lambda c: c.save_traj("place.traj", wait_time=0),
           match="contains"),
    Frames("load_trajectory", ("traj", "load", "pick"), lambda c: c.load_traj("pick.traj", wait_time=0),
           match="contains"),
    # playback_trajectory(times, wait=False, double_speed): PLAY_TRAJ with times and the speed factor
    Frames("playback_trajectory", ("traj", "play", "--times", "3", "--speed", "4", "--no-wait"),
           lambda c: c.playback_traj(3, 4)),
    # controller IO: set_cgpio_digital(ionum, value, delay_sec, sync)
    Frames("set_cgpio_digital", ("gpio", "controller", "set", "5", "1", "--now"),
           lambda c: c.cgpio_set_auxdigit(5, 1, sync=False)),
    Frames("set_cgpio_digital", ("gpio", "controller", "set", "12", "1"), lambda c: c.cgpio_set_auxdigit(12, 1, sync=True)),
    Frames("set_cgpio_digital", ("gpio", "controller", "delayed", "5", "1", "0.5"),
           lambda c: c.cgpio_delay_set_digital(5, 1, 0.5)),
    # set_cgpio_analog(ionum, value, sync)
    Frames("set_cgpio_analog", ("gpio", "controller", "analog-out", "1", "7.5", "--now"),
           lambda c: c.cgpio_set_analog2(7.5, sync=False)),
    Frames("set_cgpio_analog", ("gpio", "controller", "analog-out", "0", "3.3"), lambda c: c.cgpio_set_analog1(3.3, sync=True)),
    # set_cgpio_digital_input_function / output_function(ionum, fun): the function numbers
    Frames("set_cgpio_digital_input_function", ("gpio", "controller", "input-function", "8", "estop"),
           lambda c: c.cgpio_set_infun(8, 1)),
    Frames("set_cgpio_digital_input_function", ("gpio", "controller", "input-function", "3", "reduced"),
           lambda c: c.cgpio_set_infun(3, 13)),
    Frames("set_cgpio_digital_output_function", ("gpio", "controller", "output-function", "10", "in-motion"),
           lambda c: c.cgpio_set_outfun(10, 2)),
    Frames("set_cgpio_digital_output_function", ("gpio", "controller", "output-function", "4", "enabled"),
           lambda c: c.cgpio_set_outfun(4, 17)),
    # positional IO: *_with_xyz(ionum, value, xyz, fault_tolerance_radius)
    Frames("set_cgpio_digital_with_xyz", ("gpio", "controller", "at-position", "9", "1", "250", "20", "200", "--radius", "5"),
           lambda c: c.cgpio_position_set_digital(9, 1, [250, 20, 200], 5)),
    Frames("set_cgpio_analog_with_xyz",
           ("gpio", "controller", "analog-at-position", "1", "7.5", "250", "20", "200", "--radius", "2"),
           lambda c: c.cgpio_position_set_analog(1, 7.5, [250, 20, 200], 2)),
    Frames("set_tgpio_digital_with_xyz", ("gpio", "tool", "at-position", "1", "1", "260", "-10", "180", "--radius", "3"),
           lambda c: c.tgpio_position_set_digital(1, 1, [260, -10, 180], 3)),
    # tool IO: set_tgpio_digital(ionum, value, delay_sec, sync); the SDK's pin N is the arm's N + 1
    Frames("set_tgpio_digital", ("gpio", "tool", "set", "1", "1", "--now"), lambda c: c.tgpio_set_digital(2, 1, sync=False)),
    Frames("set_tgpio_digital", ("gpio", "tool", "set", "0", "1"), lambda c: c.tgpio_set_digital(1, 1, sync=True)),
    Frames("set_tgpio_digital", ("gpio", "tool", "delayed", "1", "1", "0.5"),
           lambda c: c.tgpio_delay_set_digital(1, 1, 0.5)),
    # set_vacuum_gripper(on, delay_sec, sync): TO0 and TO1 set opposite
    Frames("set_vacuum_gripper", ("vacuum", "on", "--delay", "1.5"),
           lambda c: (c.tgpio_delay_set_digital(0, 1, 1.5), c.tgpio_delay_set_digital(1, 0, 1.5))),
    Frames("set_vacuum_gripper", ("vacuum", "off"),
           lambda c: (c.tgpio_set_digital(1, 0, sync=True), c.tgpio_set_digital(2, 1, sync=True))),
    Frames("set_vacuum_gripper", ("vacuum", "off", "--now"),
           lambda c: (c.tgpio_set_digital(1, 0, sync=False), c.tgpio_set_digital(2, 1, sync=False))),
]

SHOWN: list[Shown] = []  # none of these entries is answered from the SDK's report or memory

OWN_TESTS = {
    "connect": "test_connect_is_pings_connection_as_the_sdks",
    "disconnect": "test_disconnect_closes_the_connection_as_the_sdks",
    "set_timeout": "test_timeout_is_the_sdks_reply_timeout",
    "reset": "test_reset_is_recover_then_move_home",
    "delete_trajectory": "test_traj_delete_posts_the_sdks_studio_request",
}


@pytest.mark.parametrize("case", CASES, ids=[f"{c.entry}: {' '.join(c.args)}" for c in CASES])
def test_frames(tmp_path, case):
    check_frames(tmp_path, case)



# -- connect (`lite6 ping`) and disconnect (every command, `lite6 shell`) ----------------------------

def _lite6(port: int, tmp_path, *args: str, stdin: str | None = None):
    """`lite6 -r tcp://127.0.0.1:PORT ARGS` in this process: (exit code, stdout, stderr)."""
    environ = private_env(tmp_path)
    if stdin is not None:  # the shell reads its script from stdin
        import io
        import sys

        saved, sys.stdin = sys.stdin, io.StringIO(stdin)
        try:
            result, env = invoke(["-r", f"tcp://127.0.0.1:{port}", *args], environ)
        finally:
            sys.stdin = saved
    else:
        result, env = invoke(["-r", f"tcp://127.0.0.1:{port}", *args], environ)
    assert result.exception is None, result.exception
    return result.exit_code, env.stdout.getvalue(), env.stderr.getvalue()


class _Sessions:
    """Which control connection each request reaching the simulator came on (wraps its handler)."""

    def __init__(self, server: Sim):
        self.server = server.thread.server
        self.seen: list[int] = []

    def __enter__(self) -> _Sessions:
        self.inner = self.server.handle_frame

        def handle(frame: bytes, session=None):
            self.seen.append(id(session))
            return self.inner(frame, session)

        self.server.handle_frame = handle
        return self

    def __exit__(self, *exc) -> None:
        self.server.handle_frame = self.inner

    def control_clients(self) -> int:
        return len(self.server.control_clients)


def test_connect_is_pings_connection_as_the_sdks(arm: Guarded, sim: Sim, tmp_path) -> None:  # noqa: F811
    # the SDK's connect(port) opens the control socket on 502 of the host and asks GET_VERSION there
    # with protocol 2, then speaks protocol 3; `lite6 -r tcp://HOST` takes the same port, and ping
    # opens its connection the same way before its GET_STATEs
    import inspect
    import re

    from xarm.core.config.x_config import XCONF

    from lite6cli.client.targets import parse_target

    # the SDK's control port as its source sets it (the fixture has moved it to the simulator's)
    sdk_port = int(re.search(r"TCP_CONTROL_PORT = (\d+)", inspect.getsource(XCONF.SocketConf)).group(1))
    target = parse_target("tcp://192.0.2.7")
    assert (target.host, target.port) == ("192.0.2.7", sdk_port) == ("192.0.2.7", 502)
    assert XCONF.SocketConf.TCP_CONTROL_PORT == sim.port  # where the SDK connected, and ping does below
    sdk_first = sim.trace.requests[0]  # the SDK's first request on connecting (GET_VERSION)
    with _Sessions(sim) as sessions:
        assert arm.get_state()[0] == 0
        sdk_session = sessions.seen[-1]  # the SDK's connection: its timed requests are not ping's
        mark = sim.trace.mark()
        code, out, err = _lite6(sim.port, tmp_path, "--json", "ping", "--count", "3")
        assert code == 0, err
        requests, _ = sim.trace.since(mark)
        ours = [r for r, s in zip(requests, sessions.seen[-len(requests):]) if s != sdk_session]
    # as the SDK: GET_VERSION first with protocol 2 (tid 1), then protocol 3; ping's three GET_STATEs
    assert (sdk_first[0], sdk_first[1], sdk_first[2]) == (1, 1, 2)
    assert [(r[0], r[1], r[2]) for r in ours[:1]] == [(sdk_first[0], sdk_first[1], sdk_first[2])]
    assert [(r[0], r[2]) for r in ours[1:]] == [(13, 3)] * 3
    assert arm.connected
    # nothing answers on the port: the SDK's connect fails (an exception) and ping exits 3
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        closed = s.getsockname()[1]  # bound, never listening: connections are refused
        code, _, err = _lite6(closed, tmp_path, "ping", "--count", "1")
        assert code == 3, err
        from xarm.wrapper import XArmAPI

        # (the SDK's ports are moved to the simulator's for this module: move them on to `closed`)
        with sdk_ports_shifted(closed - sim.port), pytest.raises(Exception, match="connect"):
            XArmAPI("127.0.0.1", forbid_uds=True)


def test_disconnect_closes_the_connection_as_the_sdks(arm: Guarded, sim: Sim, tmp_path) -> None:  # noqa: F811
    # the SDK's disconnect() closes its control socket; a lite6 command closes its one connection
    # when it ends, and `lite6 shell` holds one connection for all its lines until it exits
    from xarm.wrapper import XArmAPI

    with _Sessions(sim) as sessions:
        base = sessions.control_clients()  # the module's SDK connection
        other = Guarded(XArmAPI("127.0.0.1", forbid_uds=True))  # the module's fixture has moved its ports
        assert wait_until(lambda: sessions.control_clients() == base + 1, 2.0)
        other.disconnect()
        assert wait_until(lambda: sessions.control_clients() == base, 2.0), sessions.control_clients()

        code, _, err = _lite6(sim.port, tmp_path, "state")
        assert code == 0, err
        assert wait_until(lambda: sessions.control_clients() == base, 2.0), sessions.control_clients()

        assert arm.get_state()[0] == 0
        sdk_session = sessions.seen[-1]  # the module's SDK connection (its timed requests are not ours)
        del sessions.seen[:]
        code, out, err = _lite6(sim.port, tmp_path, "shell", "--no-status", stdin="state\nping --count 2\nstate\n")
        assert code == 0, err
        shell = [s for s in sessions.seen if s != sdk_session]
        assert len(shell) >= 4 and len(set(shell)) == 1, shell  # all its lines on one connection
        assert wait_until(lambda: sessions.control_clients() == base, 2.0), sessions.control_clients()


# -- set_timeout (`lite6 --timeout`) ---------------------------------------------------------------

class _NoReply:
    """The SDK's command-object port for a controller that never answers: reads find nothing."""

    connected = True
    port_type = "main-socket"

    def flush(self, *a) -> int:
        return 0

    def write(self, data: bytes) -> int:
        return 0

    def read(self, timeout=None):
        time.sleep(min(timeout or 0.01, 0.01))  # as a socket read that times out, briefly
        return -1


def _silent_controller():
    """A loopback server that accepts connections and never answers: (port, stop)."""
    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(8)
    srv.settimeout(0.05)
    conns: list[socket.socket] = []
    stop = threading.Event()

    def serve() -> None:
        while not stop.is_set():
            try:
                conns.append(srv.accept()[0])
            except OSError:
                continue

    t = threading.Thread(target=serve, daemon=True)
    t.start()

    def close() -> None:
        stop.set()
        t.join(1.0)
        for c in conns:
            c.close()
        srv.close()

    return srv.getsockname()[1], close


@pytest.mark.parametrize("seconds", [0.4, 1.2])
def test_timeout_is_the_sdks_reply_timeout(tmp_path, seconds) -> None:
    # set_timeout(t) sets how long the SDK's command object waits for a reply (both its set and its
    # get timeout); `lite6 --timeout t` is how long a command waits for one: each gives up after t.
    # On a controller that never answers, a reading and a writing command both give up after t
    # (waiting for the first reply of the connection, GET_VERSION, as the SDK's connect does)
    from xarm.core.wrapper.uxbus_cmd_tcp import UxbusCmdTcp

    cmd = UxbusCmdTcp(_NoReply())
    assert cmd.set_timeout(seconds) == seconds
    timings = {}
    for what, call in (("get", cmd.get_state), ("set", lambda: cmd.set_state(3))):
        t0 = time.monotonic()
        ret = call()
        timings[what] = time.monotonic() - t0
        assert ret[0] != 0  # no reply: a time-out code
    port, close = _silent_controller()
    try:
        for what, args in (("get", ("state",)), ("set", ("state", "set", "pause"))):
            t0 = time.monotonic()
            code, _, err = _lite6(port, tmp_path, "--timeout", str(seconds), *args)
            ours = time.monotonic() - t0
            assert code == 3, err  # no reply
            assert seconds <= timings[what] < seconds + 0.3, timings
            assert seconds <= ours < seconds + 0.8, (what, ours, err)
    finally:
        close()


# -- reset (`lite6 recover`, then `lite6 move home`) -----------------------------------------------

WRITES = {11, 12, 16, 17, 25}  # MOTION_EN, SET_STATE, CLEAN_ERR, CLEAN_WAR, MOVE_HOME


def _in_error(sdk: Guarded, server: Sim) -> None:
    """The arm away from home with an error and a warning, as reset() starts from after a fault."""
    make_ready(sdk)
    assert sdk.set_servo_angle(angle=[20.0, 10.0, 30.0, 0.0, 20.0, 0.0], speed=90, wait=True, timeout=10) == 0
    server.call(lambda c: (c.fault(22), c.warn(11)))
    assert wait_until(lambda: sdk.error_code == 22 and sdk.warn_code == 11, 2.0), (sdk.error_code, sdk.warn_code)


def _writes(server: Sim, mark) -> list[tuple[int, bytes]]:
    requests, _ = server.trace.since(mark)
    return sorted((r[0], r[3]) for r in requests if r[0] in WRITES)


def test_reset_is_recover_then_move_home(arm: Guarded, sim: Sim, tmp_path) -> None:  # noqa: F811
    # reset(speed, mvacc, wait=True) from an error: clean the warning and the error, enable, state
    # ready, then move_gohome; `lite6 recover` and `lite6 move home` with the same speed and acc
    # send the same writes (each of lite6's once) and leave the arm as the SDK does
    _in_error(arm, sim)
    mark = sim.trace.mark()
    arm.reset(speed=40, mvacc=800, wait=True, timeout=20)
    theirs = _writes(sim, mark)
    assert wait_until(lambda: arm.error_code == 0 and arm.warn_code == 0 and arm.state in (0, 2), 2.0)
    assert max(map(abs, arm.angles[:6])) < 0.01, arm.angles

    _in_error(arm, sim)
    mark = sim.trace.mark()
    for args in (("recover",), ("move", "home", "--speed", "40", "--acc", "800")):
        code, _, err = _lite6(sim.port, tmp_path, *args)
        assert code == 0, err
    ours = _writes(sim, mark)
    assert wait_until(lambda: arm.error_code == 0 and arm.warn_code == 0 and arm.state in (0, 2), 2.0)
    assert max(map(abs, arm.angles[:6])) < 0.01, arm.angles
    assert theirs == ours  # the same writes with the same parameters (the order of the two cleans aside)
    assert [r for r, _ in ours] == [11, 12, 16, 17, 25]


# -- delete_trajectory (`lite6 traj delete`, the Studio HTTP service) --------------------------------

def test_traj_delete_posts_the_sdks_studio_request(arm: Guarded, sim: Sim, tmp_path, monkeypatch) -> None:  # noqa: F811
    # delete_trajectory(name) is a POST to Studio's HTTP service on the controller (port 18333),
    # not the arm's protocol: the SDK's request is sent on to the simulator's Studio port, and the
    # request `lite6 traj delete` makes must be the same; each deletes its trajectory

    from lite6cli.protocol.ports import shifted
    from lite6cli.sim import studio

    studio_port = shifted(sim.port)["studio"]
    got: list[tuple[str, bytes]] = []
    answer = studio.answer
    monkeypatch.setattr(studio, "answer", lambda ctl, path, body: got.append((path, body)) or answer(ctl, path, body))


    sim.call(lambda c: c.s.trajectories.update({"sdk_gone.traj": [[0.0] * 6] * 10,
                                                "ours_gone.traj": [[0.0] * 6] * 10}))
    monkeypatch.setattr(arm.sdk._studio, "_Studio__session", StudioForward(studio_port, "/v2/api"))
    assert arm.delete_trajectory("sdk_gone.traj") == 0
    code, _, err = _lite6(sim.port, tmp_path, "traj", "delete", "ours_gone.traj")
    assert code == 0, err
    assert [p for p, _ in got] == ["/v2/api", "/v2/api"]
    sdk_body, our_body = (json.loads(b) for _, b in got)
    assert our_body == {**sdk_body, "args": [{"filename": "ours_gone.traj"}]}
    assert sdk_body["args"] == [{"filename": "sdk_gone.traj"}]
    names = sim.call(lambda c: set(c.s.trajectories))
    assert not names & {"sdk_gone.traj", "ours_gone.traj"}, names


# -- the trajectory names of save_record_trajectory and load_trajectory ------------------------------

@pytest.mark.parametrize("verb,sdk", [("save", "save_traj"), ("load", "load_traj")])
def test_traj_names_are_the_sdks_files(tmp_path, verb, sdk) -> None:
    # the SDK adds `.traj` to a name without it and refuses a file name over 80 characters, sending
    # nothing; lite6 names the same file and refuses the same names (exit 2, nothing sent)
    import contextlib
    import io

    from .sdk_frames import capture
    from .test_sdk_commands import ours

    at_limit, over = "x" * 75, "x" * 76  # 80 and 81 characters with `.traj`
    assert [f[7:].rstrip(b"\0") for f in ours(tmp_path, "traj", verb, at_limit)[:1]] == [at_limit.encode() + b".traj"]
    result, env = invoke(["--dry-run", "--trace", "traj", verb, over], private_env(tmp_path))
    assert result.exit_code == 2 and "longer than 80" in env.stderr.getvalue(), env.stderr.getvalue()
    assert "->" not in env.stderr.getvalue()
    with contextlib.redirect_stdout(io.StringIO()):  # the SDK prints its refusal
        assert capture(lambda c: getattr(c, sdk)(over + ".traj", wait_time=0)) == []
    assert capture(lambda c: getattr(c, sdk)(at_limit + ".traj", wait_time=0))
