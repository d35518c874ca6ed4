"""docs/COVERAGE.md's settings rows (configuration, safety limits, calibration, RS-485, counters)
against the vendor SDK entry each claims.

A `set` row is only worth its line if `lite6 set ...` puts on the wire what the SDK entry puts there
for the same values: the register, every argument, the unit conversions (degrees to radians for the
angles, none for mm) and the byte layout. So each row runs both sides with the same, non-default
values (a dropped or swapped argument shows as a byte) and compares the frames (`Frames`), or, for
the calibrations, also compares the result both show on one simulator (`Shown`). Where lite6 does
more than the entry (the ready state some settings need again, the error read after a clear), the
SDK's frames must appear among lite6's in order (`contains`). Rows neither shape fits (the SDK
reads the serial number or the current baud rate first and acts on it) have tests of their own.
"""

from __future__ import annotations

import inspect
import math
from types import SimpleNamespace

import pytest

from tests.helpers import private_env
from tests.inprocess import invoke

from .row_cases import Frames, Shown, check_frames, check_shown
from .sdk_frames import capture
from .test_sdk_against_sim import Guarded, Sim, arm, make_ready, sim, wait_until  # noqa: F401 (the SDK on a simulator, as fixtures)
from .test_sdk_commands import _mount_direction, ours, same

R = math.radians


def _csv(p: list[float]) -> str:
    return ",".join(f"{v:.10g}" for v in p)


def _rad_rpy(p: list[float]) -> list[float]:
    """A pose as the SDK sends it: mm as given, roll/pitch/yaw in radians."""
    return list(p[:3]) + [R(v) for v in p[3:6]]


# four poses with the tool tip on one point (the TCP 60 mm down the flange's z)
TCP4 = [[250, 0, 160, 180, 0, 0], [250, 20.52, 156.38, 160, 0, 0], [270.52, 0, 156.38, 180, 20, 0],
        [231.55, 1.38, 157.08, 170, -15, 30]]
# a user frame turned 30 deg about z: its origin, a point along its +x, a point towards its +y
USER3 = [[300, -100, 50, 180, 0, 0], [386.6025, -50, 50, 180, 0, 0], [250, -13.3975, 50, 180, 0, 0]]
ORIGIN = [10.0, 20.0, 30.0]
TCP_ARGS = ("calibrate", "tcp", "compute", *[a for p in TCP4 for a in ("--pose", _csv(p))])
USER_ARGS = ("calibrate", "user-frame", "compute", *[a for p in USER3 for a in ("--pose", _csv(p))])

DH = [float(v) for v in range(1, 25)]  # theta offset, d, alpha, a per joint (angles in deg)
DH_WIRE = [R(v) if i % 2 == 0 else v for i, v in enumerate(DH)] + [0.0] * 4
RANGES = [-100, 100, -90, 90, 10, 200, -170, 170, -60, 60, -150, 150]  # deg, inside the Lite 6's own


def _reduced_joint_range(cmd, ranges: list[float]) -> None:
    """The SDK's set_reduced_joint_range (its own ordering, clamping and conversion) on a bare
    command object, as a Lite 6 (six axes, device type 9) connected in degrees."""
    from xarm.x3.xarm import XArm

    body = inspect.unwrap(XArm.set_reduced_joint_range)
    body(SimpleNamespace(_default_is_radian=False, axis=6, sn=None, device_type=9, arm_cmd=cmd,
                         log_api_info=lambda *a, **k: None), ranges)


def _set_rs485_data(cmd, data: list[int], **kwargs) -> None:
    """The SDK's set_rs485_data (its own choice of register, host and CRC) on a bare command object."""
    from xarm.x3.base import Base

    body = inspect.unwrap(Base.set_rs485_data)
    fake = SimpleNamespace(arm_cmd=cmd, _check_modbus_code=lambda ret, length, host_id: ret[0],
                           log_api_info=lambda *a, **k: None)
    try:
        body(fake, list(data), **kwargs)
    except NameError:  # 1.18.4's body ends on an undefined name (`raw`), after the request is written
        pass


def _iden_tcp_load(cmd, estimated_mass: float) -> None:
    """The SDK's iden_tcp_load (its own default for the mass) on a bare command object, fw 2.5.5."""
    from xarm.x3.xarm import XArm

    body = inspect.unwrap(XArm.iden_tcp_load)
    body(SimpleNamespace(arm_cmd=cmd, version_is_ge=lambda *v: (2, 5, 5) >= v, log_api_info=lambda *a, **k: None,
                         _check_code=lambda code: code), estimated_mass)


def _user_frame(cmd, trust: int, origin: list[float] | None) -> None:
    """What the two user-frame entries send for `calibrate user-frame compute`: the orientation from
    the three poses, then the position with that orientation and the origin (the first pose's
    unless given)."""
    rpy = cmd.cali_user_orient([_rad_rpy(p) for p in USER3], 0, trust)[1:4]
    cmd.cali_user_pos(rpy, origin if origin is not None else USER3[0][:3])


CASES = [
    # calibrations: the poses' angles in radians, mm as typed
    Frames("calibrate_tcp_coordinate_offset", TCP_ARGS, lambda c: c.cali_tcp_pose([_rad_rpy(p) for p in TCP4])),
    Frames("calibrate_tcp_orientation_offset", ("calibrate", "tcp", "orientation", "170", "10", "90", "--flange", "180,5,45"),
           lambda c: c.cali_tcp_orient([R(180), R(5), R(45)], [R(170), R(10), R(90)])),
    Frames("calibrate_user_orientation_offset", (*USER_ARGS, "--trust", "y"),
           lambda c: c.cali_user_orient([_rad_rpy(p) for p in USER3], 0, 1), match="contains"),
    Frames("calibrate_user_orientation_offset", (*USER_ARGS, "--trust", "x"),
           lambda c: c.cali_user_orient([_rad_rpy(p) for p in USER3], 0, 0), match="contains"),
    Frames("calibrate_user_coordinate_offset", (*USER_ARGS, "--origin", _csv(ORIGIN)),
           lambda c: _user_frame(c, 0, ORIGIN)),
    Frames("calibrate_user_coordinate_offset", (*USER_ARGS, "--trust", "y"), lambda c: _user_frame(c, 1, None)),
    # configuration file, errors, warnings
    Frames("clean_conf", ("system", "clear-config", "--yes"), lambda c: c.clean_conf()),
    Frames("save_conf", ("system", "save-config"), lambda c: c.save_conf()),
    # clean_error: the clear, then the state the SDK reads; lite6 reads the error code between
    Frames("clean_error", ("errors", "clear"), lambda c: (c.clean_err(), c.get_state()), match="contains"),
    # clean_warn: the clear; lite6 reads the warning back after it
    Frames("clean_warn", ("warnings", "clear"), lambda c: c.clean_war(), match="contains"),
    # IO reset on stop: io_type 0 the controller, 1 the tool
    Frames("config_cgpio_reset_when_stop", ("gpio", "reset-on-stop", "controller", "on"),
           lambda c: c.config_io_stop_reset(0, 1)),
    Frames("config_cgpio_reset_when_stop", ("gpio", "reset-on-stop", "controller", "off"),
           lambda c: c.config_io_stop_reset(0, 0)),
    Frames("config_tgpio_reset_when_stop", ("gpio", "reset-on-stop", "tool", "on"), lambda c: c.config_io_stop_reset(1, 1)),
    Frames("config_tgpio_reset_when_stop", ("gpio", "reset-on-stop", "tool", "off"), lambda c: c.config_io_stop_reset(1, 0)),
    # iden_tcp_load(estimated_mass): type 1, the mass as fp32
    Frames("iden_tcp_load", ("system", "identify-load", "--mass", "0.3", "--yes"), lambda c: _iden_tcp_load(c, 0.3)),
    # estimated_mass=0 (the SDK's default): the SDK sends 0.5 on fw >= 1.9.100 (a Lite 6's), so must lite6
    Frames("iden_tcp_load", ("system", "identify-load", "--mass", "0", "--yes"), lambda c: _iden_tcp_load(c, 0)),
    # on/off settings: one byte each
    Frames("set_allow_approx_motion", ("set", "approx-motion", "on"), lambda c: c.set_allow_approx_motion(1)),
    Frames("set_allow_approx_motion", ("set", "approx-motion", "off"), lambda c: c.set_allow_approx_motion(0)),
    Frames("set_cartesian_velo_continuous", ("set", "cartesian-velocity-continuous", "on"),
           lambda c: c.set_cartesian_velo_continuous(1)),
    Frames("set_collision_rebound", ("set", "collision-rebound", "off"), lambda c: c.set_collis_reb(0)),
    Frames("set_collision_rebound", ("set", "collision-rebound", "on"), lambda c: c.set_collis_reb(1)),
    Frames("set_fence_mode", ("set", "fence", "on"), lambda c: c.set_fense_on(1)),
    Frames("set_reduced_mode", ("set", "reduced-mode", "on"), lambda c: c.set_reduced_mode(1)),
    Frames("set_report_tau_or_i", ("set", "report-currents", "on"), lambda c: c.set_report_tau_or_i(1)),
    Frames("set_self_collision_detection", ("set", "self-collision", "off"), lambda c: c.set_self_collision_detection(0)),
    Frames("set_self_collision_detection", ("set", "self-collision", "on"), lambda c: c.set_self_collision_detection(1)),
    Frames("set_simulation_robot", ("set", "simulation", "on"), lambda c: c.set_simulation_robot(1)),
    # common parameters 2, 3 and 16: i32 values
    Frames("set_cmd_mat_history_num", ("set", "cmd-mat-history", "5"), lambda c: c.set_common_param(2, 5)),
    Frames("set_fdb_mat_history_num", ("set", "fdb-mat-history", "7"), lambda c: c.set_common_param(3, 7)),
    Frames("set_tgpio_monitor_params", ("set", "tgpio-monitor", "on", "50"), lambda c: c.set_common_param(16, [1, 50])),
    # sensitivities: the SDK's set_collision_sensitivity sets state 0 after it; lite6 does after both
    Frames("set_collision_sensitivity", ("set", "collision-sensitivity", "4"),
           lambda c: (c.set_collis_sens(4), c.set_state(0))),
    Frames("set_teach_sensitivity", ("set", "teach-sensitivity", "2"), lambda c: c.set_teach_sens(2), match="contains"),
    # the end effector's collision model: a named one, a cylinder (21), a box (22), with offsets
    *[Frames("set_collision_tool_model", ("set", "tool-model", name), lambda c, t=t: c.set_collision_tool_model(t, []))
      for name, t in (("lite-gripper", 7), ("lite-vacuum", 8), ("pgc-140-50", 10), ("rh56dfx-2l", 11),
                      ("rh56dfx-2r", 12), ("bio-g2", 13))],
    Frames("set_collision_tool_model", ("set", "tool-model", "cylinder", "45", "137", "1", "-2", "3"),
           lambda c: c.set_collision_tool_model(21, [45, 137, 1, -2, 3])),
    Frames("set_collision_tool_model", ("set", "tool-model", "box", "10", "20", "30", "-4", "5", "6"),
           lambda c: c.set_collision_tool_model(22, [10, 20, 30, -4, 5, 6])),
    # counters: no parameters
    Frames("set_counter_increase", ("system", "counter-plus"), lambda c: c.cnter_plus()),
    Frames("set_counter_reset", ("system", "counter-reset"), lambda c: c.cnter_reset()),
    # DH parameters: 28 fp32 (theta offset and alpha in radians) and the flag byte
    Frames("set_dh_params", ("set", "dh", "--yes", *[f"{v:g}" for v in DH]), lambda c: c.set_dh_params(list(DH_WIRE), 0)),
    Frames("set_dh_params", ("set", "dh", "--yes", *[f"{v:g}" for v in DH], "save"),
           lambda c: c.set_dh_params(list(DH_WIRE), 1)),
    Frames("set_dh_params", ("set", "dh", "--yes", *[f"{v:g}" for v in DH], "delete"),
           lambda c: c.set_dh_params(list(DH_WIRE), 2)),
    Frames("set_dh_params", ("set", "dh", "--yes", "default"), lambda c: c.set_dh_params([0.0] * 28, 3)),
    Frames("set_dh_params", ("set", "dh", "--yes", "default", "delete"), lambda c: c.set_dh_params([0.0] * 28, 4)),
    # gravity: a unit vector (lite6 normalises what it is given, the SDK sends it as given)
    Frames("set_gravity_direction", ("set", "gravity", "0.6", "0", "-0.8"),
           lambda c: c.set_gravity_dir([0.6, 0, -0.8]), match="contains"),
    # the SDK's set_mount_direction arithmetic: tilt 90 (a wall), rotation 30
    Frames("set_mount_direction", ("set", "mount", "--tilt", "90", "--rotation", "30"),
           lambda c: _mount_direction(c, 90, 30), match="contains"),
    Frames("set_mount_direction", ("set", "mount", "45", "-60"), lambda c: _mount_direction(c, 45, -60), match="contains"),
    # limits: jerk and acceleration (joint ones in rad), reduced speeds, the boundary box
    Frames("set_joint_jerk", ("set", "joint-jerk", "900"), lambda c: c.set_joint_jerk(R(900))),
    Frames("set_joint_maxacc", ("set", "joint-max-acc", "700"), lambda c: c.set_joint_maxacc(R(700))),
    Frames("set_tcp_jerk", ("set", "tcp-jerk", "9000"), lambda c: c.set_tcp_jerk(9000)),
    Frames("set_tcp_maxacc", ("set", "tcp-max-acc", "7000"), lambda c: c.set_tcp_maxacc(7000)),
    Frames("set_reduced_max_tcp_speed", ("set", "reduced-tcp-speed", "120"), lambda c: c.set_reduced_linespeed(120)),
    Frames("set_reduced_max_joint_speed", ("set", "reduced-joint-speed", "45"), lambda c: c.set_reduced_jointspeed(R(45))),
    Frames("set_reduced_tcp_boundary", ("set", "tcp-boundary", "500", "-400", "300", "-200", "600", "50"),
           lambda c: c.set_xyz_limits([500, -400, 300, -200, 600, 50])),
    # fractions of a mm: the SDK cuts them toward zero (int()), so must lite6
    Frames("set_reduced_tcp_boundary", ("set", "tcp-boundary", "500.7", "-400.7", "300.5", "-200.5", "600.9", "-50.9"),
           lambda c: c.set_xyz_limits([500, -400, 300, -200, 600, -50])),
    Frames("set_reduced_joint_range", ("set", "reduced-joint-ranges", *map(str, RANGES)),
           lambda c: _reduced_joint_range(c, RANGES)),
    # with --radians (the SDK's is_radian=True): the angles as typed
    Frames("set_joint_jerk", ("--radians", "set", "joint-jerk", "15"), lambda c: c.set_joint_jerk(15)),
    Frames("set_joint_maxacc", ("--radians", "set", "joint-max-acc", "12"), lambda c: c.set_joint_maxacc(12)),
    Frames("set_reduced_max_joint_speed", ("--radians", "set", "reduced-joint-speed", "0.7"),
           lambda c: c.set_reduced_jointspeed(0.7)),
    Frames("set_tcp_offset", ("--radians", "set", "tcp-offset", "1", "2", "3", "0.1", "0.2", "0.3"),
           lambda c: c.set_tcp_offset([1, 2, 3, 0.1, 0.2, 0.3]), match="contains"),
    Frames("set_world_offset", ("--radians", "set", "world-offset", "1", "2", "3", "-0.1", "0.2", "-0.3"),
           lambda c: c.set_world_offset([1, 2, 3, -0.1, 0.2, -0.3]), match="contains"),
    Frames("calibrate_tcp_orientation_offset", ("--radians", "calibrate", "tcp", "orientation", "3", "0.1", "1.5",
                                                "--flange", "3.1,0.05,0.7"),
           lambda c: c.cali_tcp_orient([3.1, 0.05, 0.7], [3, 0.1, 1.5])),
    # payload, TCP and world offsets (the offsets' angles in radians; lite6 sets state 0 after them)
    Frames("set_tcp_load", ("set", "tcp-load", "0.3", "10", "-20", "30"), lambda c: c.set_tcp_load(0.3, [10, -20, 30])),
    Frames("set_tcp_offset", ("set", "tcp-offset", "1", "2", "60", "10", "20", "30"),
           lambda c: c.set_tcp_offset([1, 2, 60, R(10), R(20), R(30)]), match="contains"),
    Frames("set_world_offset", ("set", "world-offset", "-5", "7", "60", "10", "-20", "30"),
           lambda c: c.set_world_offset([-5, 7, 60, R(10), R(-20), R(30)]), match="contains"),
    # RS-485: the controller's Modbus-RTU parameters (common parameter 26, the baud as its index)
    Frames("set_modbusrtu_params", ("tool", "rs485", "params", "2", "9600", "--stop-bits", "2", "--parity", "1"),
           lambda c: c.set_common_param(26, [2, 1, 2, 1])),
    Frames("set_modbusrtu_params", ("tool", "rs485", "params", "17", "115200"), lambda c: c.set_common_param(26, [17, 5, 1, 0])),
    # the tool's RS-485 timeouts: Modbus-RTU 123, transparent transmission 240
    Frames("set_rs485_timeout", ("tool", "rs485", "timeout", "100"), lambda c: c.set_modbus_timeout(100)),
    Frames("set_rs485_timeout", ("tool", "rs485", "timeout", "50", "--transparent"), lambda c: c.set_modbus_timeout(50, True)),
    # set_rs485_data(datas)'s default, protocol='modbus_rtu': 124, host 9, no CRC (the controller's)
    Frames("set_rs485_data", ("tool", "rs485", "send", "--rtu", "01", "06", "00", "10", "12", "34"),
           lambda c: _set_rs485_data(c, [0x01, 0x06, 0x00, 0x10, 0x12, 0x34])),
    Frames("set_tgpio_modbus_timeout", ("tool", "rs485", "timeout", "250"), lambda c: c.set_modbus_timeout(250)),
    Frames("set_tgpio_modbus_timeout", ("tool", "rs485", "timeout", "70", "--transparent"),
           lambda c: c.set_modbus_timeout(70, True)),
]


def _ok(ret):
    code, value = ret
    assert code == 0, ret
    return value


SHOWN = [
    # the controller's answers, as lite6 shows them and as the SDK entries return them (degrees)
    Shown("calibrate_tcp_coordinate_offset", TCP_ARGS, lambda d: d["offset"],
          lambda a: _ok(a.calibrate_tcp_coordinate_offset(TCP4, is_radian=False)), tol=2e-3),
    Shown("calibrate_tcp_orientation_offset", ("calibrate", "tcp", "orientation", "170", "10", "90", "--flange", "180,5,45"),
          lambda d: d["rpy"], lambda a: _ok(a.calibrate_tcp_orientation_offset(
              [180, 5, 45], [170, 10, 90], input_is_radian=False, return_is_radian=False)), tol=2e-3),
    Shown("calibrate_user_orientation_offset", (*USER_ARGS, "--trust", "x"), lambda d: d["world_offset"][3:],
          lambda a: _ok(a.calibrate_user_orientation_offset(USER3, 0, 0, input_is_radian=False,
                                                             return_is_radian=False)), tol=2e-3),
    Shown("calibrate_user_coordinate_offset", (*USER_ARGS, "--origin", _csv(ORIGIN)), lambda d: d["world_offset"][:3],
          lambda a: _ok(a.calibrate_user_coordinate_offset(
              _ok(a.calibrate_user_orientation_offset(USER3, 0, 0, input_is_radian=False, return_is_radian=True)),
              ORIGIN, is_radian=True)), tol=2e-3),
]


OWN_TESTS = {
    "iden_joint_friction": "test_identify_friction_sends_the_sdks_request_with_the_arms_serial",
    "set_rs485_baudrate": "test_rs485_baud_reads_then_writes_as_the_sdk_does",
    "set_tgpio_modbus_baudrate": "test_rs485_baud_writes_what_the_sdk_writes",
    "set_rs485_data": "test_rs485_send_is_set_rs485_data_transparent_with_crc",  # and CASES: --rtu
}


@pytest.mark.parametrize("case", CASES, ids=[f"{c.entry}: {' '.join(c.args)}" for c in CASES])
def test_frames(tmp_path, case):
    check_frames(tmp_path, case)


@pytest.mark.parametrize("case", SHOWN, ids=[f"{c.entry}: {' '.join(c.args)}" for c in SHOWN])
def test_shown(arm: Guarded, sim: Sim, tmp_path, case):  # noqa: F811
    check_shown(arm, sim.port, tmp_path, case)


def test_the_calibration_cases_are_not_trivial():
    # the user frame is turned (a yaw both sides must find) and the TCP is off the flange: a zero
    # from a side that dropped the poses cannot pass for the answer
    from lite6cli.kinematics import calibration as cal

    rpy = cal.user_orientation([_rad_rpy(p) for p in USER3], trust_y=False)
    assert abs(math.degrees(rpy[2]) + 30) < 1e-3, rpy  # the base in the user frame: yaw -30
    assert abs(cal.tcp_position([_rad_rpy(p) for p in TCP4])[0][2] - 60) < 0.1


# -- rows with tests of their own -------------------------------------------------------------

def _requests(server: Sim, mark, register: int) -> list[bytes]:
    requests, _ = server.trace.since(mark)
    return [r[3] for r in requests if r[0] == register]


IDEN_FRIC = 115


def test_identify_friction_sends_the_sdks_request_with_the_arms_serial(arm: Guarded, sim: Sim, tmp_path):  # noqa: F811
    # the SDK's iden_joint_friction() reads the arm's serial number (GET_ROBOT_SN) and sends its 14
    # characters with IDEN_FRIC; on one simulator, lite6's identify-friction must send the same
    make_ready(arm)
    mark = sim.trace.mark()
    code, result = arm.iden_joint_friction()
    assert (code, result) == (0, 0)
    theirs = _requests(sim, mark, IDEN_FRIC)
    assert len(theirs) == 1 and theirs[0][:2] == b"LI", theirs  # a Lite 6's serial, not a placeholder

    mark = sim.trace.mark()
    result, env = invoke(["-r", f"tcp://127.0.0.1:{sim.port}", "system", "identify-friction", "--yes"],
                         private_env(tmp_path))
    assert result.exit_code == 0, env.stderr.getvalue()
    assert _requests(sim, mark, IDEN_FRIC) == theirs


TGPIO_W16B = 0x7F


TGPIO_R16B = 0x80


@pytest.mark.parametrize("rate,index", [(2000000, 11), (9600, 1)])
def test_rs485_baud_writes_what_the_sdk_writes(tmp_path, monkeypatch, rate, index):
    # set_rs485_baudrate(baud) / set_tgpio_modbus_baudrate(baud): the SDK reads the tool's current
    # rate index (TGPIO_R16B 0x0A0B) and, when it differs, writes the new index to 0x1A0B and
    # soft-reboots the end board (0x0607 = 1). A dry run has no rate to read, so lite6 writes at
    # once: the writes must be the SDK's (its read answered with another index, so that it writes);
    # the read first is compared on the simulator below
    import struct

    import xarm.x3.base as sdk_base
    from xarm.x3.base import Base

    from .sdk_frames import _SleeplessTime

    # the body waits 0.3 s after the write and 1 s after the reboot on its module's `time`
    monkeypatch.setattr(sdk_base, "time", _SleeplessTime([]))
    other = 5 if index != 5 else 6

    def sdk(cmd):
        body = inspect.unwrap(Base.checkset_modbus_baud)
        fake = SimpleNamespace(arm_cmd=cmd, state=0, error_code=0, tgpio_modbus_baud=0,
                               control_box_modbus_baud=0, get_err_warn_code=lambda: None,
                               log_api_info=lambda *a, **k: None)
        fake._get_modbus_baudrate_inx = lambda host_id: inspect.unwrap(Base._get_modbus_baudrate_inx)(fake, host_id)
        body(fake, rate, check=False)

    theirs = capture(sdk, replies={TGPIO_R16B: struct.pack(">i", other)})
    assert theirs[0][6] == TGPIO_R16B  # the SDK read first ...
    writes = [f for f in theirs if f[6] == TGPIO_W16B]
    assert len(writes) == 2  # ... then wrote the index and the reboot
    same(ours(tmp_path, "tool", "rs485", "baud", str(rate)), writes)


def test_rs485_baud_reads_then_writes_as_the_sdk_does(arm: Guarded, sim: Sim, tmp_path):  # noqa: F811
    # on one simulator, from the same rate (115200) to the same rate (2000000): the SDK reads the
    # index, writes the new one and the reboot, reads the index again; lite6 the same, reading again
    # until the end board has the new rate (once, on the simulator). Already at it, neither writes.
    def tool_regs(mark):
        requests, _ = sim.trace.since(mark)
        return [(r[0], r[3]) for r in requests if r[0] in (TGPIO_R16B, TGPIO_W16B)]

    def lite6(*args):
        result, env = invoke(["-r", f"tcp://127.0.0.1:{sim.port}", "tool", "rs485", "baud", *args],
                             private_env(tmp_path))
        assert result.exit_code == 0, env.stderr.getvalue()

    make_ready(arm)
    assert arm.set_rs485_baudrate(115200) == 0
    mark = sim.trace.mark()
    assert arm.set_rs485_baudrate(2000000) == 0
    theirs = tool_regs(mark)
    assert [r for r, _ in theirs] == [TGPIO_R16B, TGPIO_W16B, TGPIO_W16B, TGPIO_R16B], theirs

    assert arm.set_rs485_baudrate(115200) == 0
    mark = sim.trace.mark()
    lite6("2000000")
    mine = tool_regs(mark)
    assert mine[:4] == theirs and all(r == TGPIO_R16B for r, _ in mine[4:]), mine
    assert arm.get_rs485_baudrate() == (0, 2000000)

    mark = sim.trace.mark()  # unchanged: one read each, no write
    assert arm.set_rs485_baudrate(2000000) == 0
    theirs = tool_regs(mark)
    mark = sim.trace.mark()
    lite6("2000000")
    assert tool_regs(mark) == theirs == theirs[:1] and theirs[0][0] == TGPIO_R16B


def test_rs485_send_is_set_rs485_data_transparent_with_crc(tmp_path):
    # `tool rs485 send` sends the bytes by transparent transmission (241) with the Modbus CRC
    # appended: the SDK's set_rs485_data(datas, protocol='transparent', auto_crc=True)
    data = [0x01, 0x03, 0x00, 0x10, 0x00, 0x02]
    theirs = capture(lambda c: _set_rs485_data(c, data, protocol="transparent", auto_crc=True))
    assert theirs[0][6] == 241 and len(theirs[0]) == 7 + 1 + len(data) + 2
    same(ours(tmp_path, "tool", "rs485", "send", *[f"{b:02x}" for b in data]), theirs)
    # --no-crc: the bytes as typed, their own CRC; the SDK's protocol='transparent' without auto_crc
    typed = list(theirs[0][8:])
    same(ours(tmp_path, "tool", "rs485", "send", "--no-crc", *[f"{b:02x}" for b in typed]),
         capture(lambda c: _set_rs485_data(c, typed, protocol="transparent")))
