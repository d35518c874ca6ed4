"""docs/COVERAGE.md's getter rows against the SDK entries they claim.

A getter row holds only if the command asks the controller what the SDK entry asks: the same
register with the same arguments (a rate, a parameter or info type, joints or poses converted
the SDK's way), byte for byte; and shows what the entry returns. The requests are compared as
dry-run frames (`Frames`, tests/interop/row_cases.py); the values on one simulator (`Shown`),
with the arm posed and its IO, timeouts and settings away from their defaults (`posed`), so
that a value shown from the wrong bit, pin or unit cannot pass as a default on both sides.

Three kinds are tests of their own (`OWN_TESTS`): the error details, which `lite6 errors` reads
only while the controller is in the error that has them; the servo versions, where the SDK
reads each servo's debug message between the version registers to choose its reads; and the
Studio trajectory list, asked over HTTP (no frame).
"""

from __future__ import annotations

import json
import math

import pytest

from lite6cli.protocol import errorinfo
from tests.helpers import private_env
from tests.inprocess import invoke

from .row_cases import Frames, Shown, StudioForward, check_frames, check_shown, close, sdk_value
from .sdk_frames import capture
from .test_sdk_against_sim import Guarded, Sim, arm, make_ready, sim, wait_until  # noqa: F401 (the SDK on a simulator, as fixtures)

PI = math.pi
J = [10.0, 20.0, 30.0, 0.0, 10.0, 0.0]  # deg
J_RAD = [math.radians(v) for v in J] + [0.0]
POSE = [250.0, 50.0, 200.0, PI, 0.0, 0.0]  # mm, rad
POSE2 = [200.0, 0.0, 250.0, PI, 0.0, math.radians(10)]
NUM = tuple(str(v) for v in J)
POSE_OUT = [250.0, 50.0, 200.0, 180.0, 0.0, 0.0]  # deg, as lite6's arguments: POSE and POSE2
POSE_OUT2 = [200.0, 0.0, 250.0, 180.0, 0.0, 10.0]


def _tgpio(addr: int, bid: int = 9):
    return lambda c: c.tgpio_addr_r16(addr, bid=bid)


def _getset_tgpio_modbus_data(cmd, datas: list[int], **kwargs) -> None:
    """The SDK's XArmAPI.getset_tgpio_modbus_data (its own bodies, through set_rs485_data, which
    picks the register and adds the CRC) on a bare command object."""
    import inspect
    from types import SimpleNamespace

    from xarm.wrapper.xarm_api import XArmAPI
    from xarm.x3.xarm import XArm

    body = SimpleNamespace(arm_cmd=cmd, connected_503=False, log_api_info=lambda *a, **k: None,
                           _check_modbus_code=lambda ret, *a, **k: ret[0])
    body.set_rs485_data = lambda *a, **k: inspect.unwrap(XArm.set_rs485_data)(body, *a, **k)
    api = SimpleNamespace(_arm=body)
    api.set_rs485_data = lambda *a, **k: inspect.unwrap(XArmAPI.set_rs485_data)(api, *a, **k)
    inspect.unwrap(XArmAPI.getset_tgpio_modbus_data)(api, datas, **kwargs)


def _some(ret):
    """The SDK's value of a (code, value) answer, which must be a success with something in it."""
    code, value = ret
    assert code == 0 and value, ret
    return value


READ_INPUTS = [0x01, 0x04, 0x00, 0x00, 0x00, 0x02]  # unit 1, input registers 0-1
RTU = tuple(f"{b:02x}" for b in READ_INPUTS)

CASES = [
    # the SDK's default: Modbus-RTU (124), the bytes as given, the controller frames them
    Frames("getset_tgpio_modbus_data", ("tool", "rs485", "send", "--rtu", *RTU),
           lambda c: _getset_tgpio_modbus_data(c, READ_INPUTS)),
    # transparent transmission (241): the CRC the SDK adds (auto_crc), or the one typed
    Frames("getset_tgpio_modbus_data", ("tool", "rs485", "send", *RTU),
           lambda c: _getset_tgpio_modbus_data(c, READ_INPUTS, is_transparent_transmission=True, auto_crc=True)),
    Frames("getset_tgpio_modbus_data", ("tool", "rs485", "send", "--no-crc", *RTU, "71", "cb"),
           lambda c: _getset_tgpio_modbus_data(c, READ_INPUTS + [0x71, 0xCB], is_transparent_transmission=True)),
    Frames("check_verification", ("get", "verification"), lambda c: c.check_verification()),
    Frames("get_allow_approx_motion", ("get", "approx-motion"), lambda c: c.get_allow_approx_motion()),
    # the base board (board_id 10): its three version registers, among the other boards' in `info --versions`
    Frames("get_base_board_version", ("info", "--versions"),
           lambda c: [c.tgpio_addr_r16(a, bid=10) for a in (0x0801, 0x0802, 0x0803)], "contains"),
    Frames("get_tgpio_version", ("info", "--versions"),
           lambda c: [c.tgpio_addr_r16(a) for a in (0x0801, 0x0802, 0x0803)], "contains"),
    Frames("get_cgpio_state", ("gpio", "controller", "get"), lambda c: c.cgpio_get_state()),
    Frames("get_cgpio_digital", ("gpio", "controller", "inputs"), lambda c: c.cgpio_get_auxdigit(), "contains"),
    Frames("get_cgpio_analog", ("gpio", "controller", "inputs"),
           lambda c: (c.cgpio_get_analog1(), c.cgpio_get_analog2()), "contains"),
    Frames("get_cmd_mat_history_num", ("get", "cmd-mat-history"), lambda c: c.get_common_param(2)),
    Frames("get_fdb_mat_history_num", ("get", "fdb-mat-history"), lambda c: c.get_common_param(3)),
    Frames("get_cmdnum", ("get", "cmdnum"), lambda c: c.get_cmdnum()),
    Frames("get_dh_params", ("get", "dh"), lambda c: c.get_dh_params()),
    Frames("get_err_warn_code", ("errors",), lambda c: c.get_err_code(), "contains"),
    Frames("get_servo_debug_msg", ("errors",), lambda c: c.servo_get_dbmsg(), "contains"),
    # degrees in, the SDK's radians on the wire (seven joints, the seventh 0)
    Frames("get_forward_kinematics", ("kin", "fk", *NUM), lambda c: c.get_fk(J_RAD)),
    Frames("get_hd_types", ("get", "hardware-types"), lambda c: c.get_hd_types()),
    Frames("get_iden_status", ("get", "iden-status"), lambda c: c.get_common_info(2)),
    Frames("get_poe_status", ("get", "poe-status"), lambda c: c.get_common_info(1)),
    # limited=True and no reference: the pose alone; a reference: the limited byte and seven joints
    Frames("get_inverse_kinematics", ("kin", "ik", "250", "50", "200", "180", "0", "0"), lambda c: c.get_ik(POSE)),
    Frames("get_inverse_kinematics", ("kin", "ik", "250", "50", "200", "180", "0", "0", "--seed", *NUM),
           lambda c: c.get_ik(POSE, limited=True, ref_angles=J_RAD)),
    Frames("get_inverse_kinematics", ("kin", "ik", "250", "50", "200", "180", "0", "0", "--no-limits"),
           lambda c: c.get_ik(POSE, limited=False)),
    Frames("get_inverse_kinematics", ("kin", "ik", "250", "50", "200", "180", "0", "0", "--seed", *NUM, "--no-limits"),
           lambda c: c.get_ik(POSE, limited=False, ref_angles=J_RAD)),
    Frames("get_joint_states", ("get", "joint-states"), lambda c: c.get_joint_states(num=3)),
    Frames("get_joints_torque", ("get", "joint-torques"), lambda c: c.get_joint_tau()),
    Frames("get_modbusrtu_params", ("tool", "rs485", "params"), lambda c: c.get_common_param(26)),
    Frames("get_pose_offset", ("kin", "pose-offset", "250", "50", "200", "180", "0", "0", "200", "0", "250", "180", "0", "10"),
           lambda c: c.get_pose_offset(POSE, POSE2, 0, 0)),
    # axis-angle in and out: orient types 1, 1 (the SDK still takes the rotation in degrees)
    Frames("get_pose_offset", ("kin", "pose-offset", "250", "50", "200", "3", "0.1", "0", "200", "0", "250", "3", "0", "0.2",
                               "--axis-angle-in", "--axis-angle-out"),
           lambda c: c.get_pose_offset([250, 50, 200, math.radians(3), math.radians(0.1), 0],
                                       [200, 0, 250, math.radians(3), 0, math.radians(0.2)], 1, 1)),
    Frames("get_pose_offset", ("kin", "pose-offset", "250", "50", "200", "3", "0.1", "0", "200", "0", "250", "3", "0", "0.2",
                               "--axis-angle-in"),
           lambda c: c.get_pose_offset([250, 50, 200, math.radians(3), math.radians(0.1), 0],
                                       [200, 0, 250, math.radians(3), 0, math.radians(0.2)], 1, 0)),
    Frames("get_pose_offset", ("kin", "pose-offset", *(str(v) for v in POSE_OUT + POSE_OUT2), "--axis-angle-out"),
           lambda c: c.get_pose_offset(POSE, POSE2, 0, 1)),
    Frames("get_position", ("get", "position"), lambda c: c.get_tcp_pose()),
    Frames("get_position_aa", ("get", "position-aa"), lambda c: c.get_position_aa()),
    Frames("get_reduced_mode", ("get", "reduced-mode"), lambda c: c.get_reduced_mode()),
    # fw >= 1.2.11: the 79-byte answer (the request is the register alone either way)
    Frames("get_reduced_states", ("get", "reduced-state"), lambda c: c.get_reduced_states(79)),
    Frames("get_report_tau_or_i", ("get", "report-content"), lambda c: c.get_report_tau_or_i()),
    Frames("get_robot_sn", ("info",), lambda c: c.get_robot_sn(), "contains"),
    Frames("get_version", ("info",), lambda c: c.get_version(), "contains"),
    # the tool's RS-485 (host id 9): its baud-rate register 0x0A0B
    Frames("get_rs485_baudrate", ("tool", "rs485", "baud"), _tgpio(0x0A0B)),
    Frames("get_tgpio_modbus_baudrate", ("tool", "rs485", "baud"), _tgpio(0x0A0B)),
    # Modbus-RTU timeout: common parameter 4; transparent transmission: 5
    Frames("get_rs485_timeout", ("tool", "rs485", "timeout"), lambda c: c.get_common_param(4)),
    Frames("get_rs485_timeout", ("tool", "rs485", "timeout", "--transparent"), lambda c: c.get_common_param(5)),
    Frames("get_tgpio_modbus_timeout", ("tool", "rs485", "timeout"), lambda c: c.get_common_param(4)),
    Frames("get_tgpio_modbus_timeout", ("tool", "rs485", "timeout", "--transparent"), lambda c: c.get_common_param(5)),
    Frames("get_servo_angle", ("get", "joints"), lambda c: c.get_joint_pos()),
    Frames("get_state", ("state",), lambda c: c.get_state()),
    # the tool's pins: digital inputs 0x0A14, outputs 0x0A18, the Lite 6's third input 0x0A12, analog 0x0A16/7
    Frames("get_tgpio_digital", ("gpio", "tool", "get"), lambda c: c.tgpio_get_digital(), "contains"),
    Frames("get_tgpio_analog", ("gpio", "tool", "get"), lambda c: (c.tgpio_get_analog1(), c.tgpio_get_analog2()),
           "contains"),
    Frames("get_tgpio_output_digital", ("gpio", "tool", "get"), _tgpio(0x0A18), "contains"),
    Frames("get_tool_digital_input", ("gpio", "tool", "get"), lambda c: (c.tgpio_get_digital(), c.tgpio_addr_r16(0x0A12)),
           "contains"),
    Frames("get_tgpio_monitor_params", ("get", "tgpio-monitor"), lambda c: c.get_common_param(16)),
    Frames("get_traj_speeding", ("traj", "speeding", "--speed", "2"), lambda c: c.get_traj_speeding(2)),
    Frames("get_traj_speeding", ("traj", "speeding", "--speed", "4"), lambda c: c.get_traj_speeding(4)),
    Frames("get_trajectory_rw_status", ("traj", "status"), lambda c: c.get_traj_rw_status()),
    # the vacuum gripper's state is the tool's digital input (hardware version 1: input 0)
    Frames("get_vacuum_gripper", ("vacuum", "status"), lambda c: c.tgpio_get_digital(), "contains"),
    Frames("is_joint_limit", ("kin", "check-joints", *NUM), lambda c: c.is_joint_limit(J_RAD)),
    Frames("is_tcp_limit", ("kin", "check-pose", "250", "50", "200", "180", "0", "0"), lambda c: c.is_tcp_limit(POSE)),
]

# the joints the controller solves for (the SDK's XArmAPI on one simulator, degrees): from the
# arm's current joints, from a seed, without the limits
IK_POSE = ["250", "50", "200", "180", "0", "0"]
# what the arm and its IO show while the SHOWN cases run (the `posed` fixture): nothing at a default
J_AT = [12.0, 25.0, 40.0, 5.0, 20.0, -15.0]  # deg
IO = {"tool_inputs": 0b101, "tool_outputs": 0b01, "tool_analog": (1000, 3000), "controller_inputs": 0b10100101,
      "controller_outputs": 0b01000010,
      "analog_in": (1234, 3000), "analog_out": (500, 4000), "input_functions": (3, 0, 5, 0, 0, 0, 0, 0) + (0,) * 8,
      "output_functions": (0, 2, 0, 0, 0, 0, 0, 1) + (0,) * 8, "tool_rtu_timeout": 37, "tool_tt_timeout": 41}
SERVO_CODES = {3: 22, 5: 11}  # joint -> the code its servo's debug message reports


def _tool_inputs(d):
    return d["inputs"]


def _cgpio_state(a):
    """The SDK's get_cgpio_state in lite6's terms: input and output levels of the functional
    registers, analog volts, each pin's function (an 8-pin box: the first eight)."""
    code, st = a.get_cgpio_state()
    assert code == 0
    return {"inputs": [st[2] >> i & 1 for i in range(8)], "outputs": [st[4] >> i & 1 for i in range(8)],
            "analog_in_volts": st[6:8], "analog_out_volts": st[8:10],
            "input_functions": list(st[10]), "output_functions": list(st[11])}


def _first8(d):
    return {k: (v[:8] if k.endswith(("inputs", "outputs", "functions")) else v) for k, v in d.items()
            if k in ("inputs", "outputs", "analog_in_volts", "analog_out_volts", "input_functions", "output_functions")}


def _reduced(a):
    code, r = a.get_reduced_states()
    assert code == 0
    return [r[0], list(r[1]), r[2], r[3], list(r[4])[:12], r[5], r[6]]


def _ours_reduced(d):
    r = d["reduced_state"]
    return [r["reduced_mode"], r["tcp_boundary"], r["max_tcp_speed"], r["max_joint_speed"], r["joint_ranges"],
            r["fence"], r["collision_rebound"]]


_v = sdk_value  # the SDK entry's value, code 0 asserted


SHOWN = [
    Shown("get_servo_angle", ("get", "joints"), lambda d: d["joints"], lambda a: _v("get_servo_angle")(a)[:6]),
    Shown("get_joint_states", ("get", "joint-states"),
          lambda d: [d["joint_states"][k] for k in ("positions", "speeds", "torques")],
          lambda a: [v[:6] for v in _v("get_joint_states")(a)]),
    Shown("get_position", ("get", "position"), lambda d: d["position"], _v("get_position")),
    Shown("get_position_aa", ("get", "position-aa"), lambda d: d["position_aa"], _v("get_position_aa")),
    Shown("get_joints_torque", ("get", "joint-torques"), lambda d: d["joint_torques"],
          lambda a: _v("get_joints_torque")(a)[:6]),
    # the SDK rounds the joint speed to 0.1 deg/s and the ranges to 0.01 deg; seven joints' ranges
    Shown("get_reduced_states", ("get", "reduced-state"), _ours_reduced, _reduced, tol=0.01),
    Shown("get_reduced_mode", ("get", "reduced-mode"), lambda d: d["reduced_mode"], _v("get_reduced_mode")),
    Shown("get_report_tau_or_i", ("get", "report-content"), lambda d: d["report_content"], _v("get_report_tau_or_i")),
    Shown("get_hd_types", ("get", "hardware-types"), lambda d: d["hardware_types"], _v("get_hd_types")),
    Shown("get_state", ("state",), lambda d: d["state"], _v("get_state")),
    Shown("get_version", ("info",), lambda d: d["version"], _v("get_version")),
    Shown("get_robot_sn", ("info",), lambda d: d["arm_sn"], _v("get_robot_sn")),
    Shown("get_rs485_baudrate", ("tool", "rs485", "baud"), lambda d: d["baud"], _v("get_rs485_baudrate")),
    Shown("get_tgpio_modbus_baudrate", ("tool", "rs485", "baud"), lambda d: d["baud"], _v("get_tgpio_modbus_baudrate")),
    Shown("get_rs485_timeout", ("tool", "rs485", "timeout"), lambda d: d["timeout_ms"], _v("get_rs485_timeout")),
    Shown("get_rs485_timeout", ("tool", "rs485", "timeout", "--transparent"), lambda d: d["timeout_ms"],
          _v("get_rs485_timeout", protocol="transparent")),
    Shown("get_tgpio_modbus_timeout", ("tool", "rs485", "timeout", "--transparent"), lambda d: d["timeout_ms"],
          _v("get_tgpio_modbus_timeout", is_transparent_transmission=True)),
    Shown("get_modbusrtu_params", ("tool", "rs485", "params"),
          lambda d: [d["slave_id"], d["baud"], d["stop_bits"], d["parity"]], _v("get_modbusrtu_params")),
    # the tool's pins: TI0, TI1 and the Lite 6's TI2 (0x0A12); TO0, TO1; the analog inputs in volts
    Shown("get_tgpio_digital", ("gpio", "tool", "get"), lambda d: d["inputs"][:2], lambda a: _v("get_tgpio_digital")(a)[:2]),
    Shown("get_tool_digital_input", ("gpio", "tool", "get"), _tool_inputs, _v("get_tool_digital_input")),
    Shown("get_tgpio_output_digital", ("gpio", "tool", "get"), lambda d: d["outputs"],
          lambda a: _v("get_tgpio_output_digital")(a)[:2]),
    Shown("get_tgpio_analog", ("gpio", "tool", "get"), lambda d: d["analog_volts"], _v("get_tgpio_analog"), tol=0.01),
    Shown("get_vacuum_gripper", ("vacuum", "status"), lambda d: int(d["object_held"]), _v("get_vacuum_gripper")),
    Shown("get_cgpio_digital", ("gpio", "controller", "inputs"), lambda d: d["inputs"][:8], _v("get_cgpio_digital")),
    Shown("get_cgpio_analog", ("gpio", "controller", "inputs"), lambda d: d["analog_in_volts"],
          _v("get_cgpio_analog"), tol=0.01),
    Shown("get_cgpio_state", ("gpio", "controller", "get"), _first8, _cgpio_state, tol=0.01),
    Shown("get_forward_kinematics", ("kin", "fk", *(str(v) for v in J_AT)), lambda d: d["pose"],
          _v("get_forward_kinematics", J_AT)),
    Shown("is_joint_limit", ("kin", "check-joints", *(str(v) for v in J_AT)), lambda d: not d["within_limits"],
          _v("is_joint_limit", J_AT)),
    Shown("is_tcp_limit", ("kin", "check-pose", *(str(v) for v in POSE_OUT)), lambda d: not d["reachable"],
          _v("is_tcp_limit", POSE_OUT)),
    Shown("get_pose_offset", ("kin", "pose-offset", *(str(v) for v in POSE_OUT + POSE_OUT2)), lambda d: d["offset"],
          _v("get_pose_offset", POSE_OUT, POSE_OUT2)),
    Shown("get_trajectory_rw_status", ("traj", "status"), lambda d: d["status"], _v("get_trajectory_rw_status")),
    # DH: per joint theta offset, d, alpha, a (the SDK's radians), the seventh joint's left out
    Shown("get_dh_params", ("get", "dh"),
          lambda d: [v for j in range(1, 7) for v in (lambda p: [math.radians(p["theta_offset"]), p["d"],
                                                                 math.radians(p["alpha"]), p["a"]])(d["dh"][f"J{j}"])],
          lambda a: _v("get_dh_params")(a)[:24]),
    # the joints whose servo reports a code (lite6 lists those; the SDK all eight, the gripper's too)
    Shown("get_servo_debug_msg", ("errors",), lambda d: [(s["joint"], s["status"], s["code"]) for s in d["servo"]],
          lambda a: [(m["servo_id"], m["status"], m["code"]) for m in _v("get_servo_debug_msg")(a)
                     if m["servo_id"] <= 7 and (m["code"] or m["status"] not in (0, 1))]),
    Shown("get_cmdnum", ("get", "cmdnum"), lambda d: d["cmdnum"], _v("get_cmdnum")),
    Shown("get_iden_status", ("get", "iden-status"), lambda d: d["iden_status"], _v("get_iden_status")),
    Shown("get_poe_status", ("get", "poe-status"), lambda d: d["poe_status"], _v("get_poe_status")),
    Shown("get_allow_approx_motion", ("get", "approx-motion"), lambda d: d["approx_motion"], _v("get_allow_approx_motion")),
    Shown("check_verification", ("get", "verification"), lambda d: d["verification"], _v("check_verification")),
    Shown("get_cmd_mat_history_num", ("get", "cmd-mat-history"), lambda d: d["cmd_mat_history"], _v("get_cmd_mat_history_num")),
    Shown("get_fdb_mat_history_num", ("get", "fdb-mat-history"), lambda d: d["fdb_mat_history"], _v("get_fdb_mat_history_num")),
    Shown("get_tgpio_monitor_params", ("get", "tgpio-monitor"), lambda d: [d["tgpio_monitor"]["on"], d["tgpio_monitor"]["frequency"]],
          _v("get_tgpio_monitor_params")),
    # the device's reply on the simulated tool bus (its input registers hold 100, 200)
    Shown("getset_tgpio_modbus_data", ("tool", "rs485", "send", "--rtu", *RTU), lambda d: list(bytes.fromhex(d["reply"])),
          lambda a: _some(a.getset_tgpio_modbus_data(READ_INPUTS))),
    Shown("getset_tgpio_modbus_data", ("tool", "rs485", "send", *RTU), lambda d: list(bytes.fromhex(d["reply"])),
          lambda a: _some(a.getset_tgpio_modbus_data(READ_INPUTS, is_transparent_transmission=True, auto_crc=True))),
    Shown("get_inverse_kinematics", ("kin", "ik", *IK_POSE), lambda d: d["joints"],
          lambda a: a.get_inverse_kinematics([float(v) for v in IK_POSE])[1][:6]),
    Shown("get_inverse_kinematics", ("kin", "ik", *IK_POSE, "--seed", *NUM), lambda d: d["joints"],
          lambda a: a.get_inverse_kinematics([float(v) for v in IK_POSE], ref_angles=J)[1][:6]),
    Shown("get_inverse_kinematics", ("kin", "ik", *IK_POSE, "--no-limits"), lambda d: d["joints"],
          lambda a: a.get_inverse_kinematics([float(v) for v in IK_POSE], limited=False)[1][:6]),
]

OWN_TESTS = {
    **{entry: "test_errors_reads_and_shows_the_sdks_error_details" for entry in (
        "get_c23_error_info", "get_c24_error_info", "get_c31_error_info", "get_c37_error_info",
        "get_c38_error_info", "get_c60_error_info")},
    "get_servo_version": "test_info_versions_reads_and_shows_the_sdks_servo_versions",
    "get_trajectories": "test_traj_list_shows_the_sdks_get_trajectories",
    "get_mount_direction": "test_get_mount_asks_studio_as_the_sdks_get_mount_direction",
}


@pytest.mark.parametrize("case", CASES, ids=[f"{c.entry}: {' '.join(c.args)}" for c in CASES])
def test_frames(tmp_path, case):
    check_frames(tmp_path, case)


@pytest.mark.parametrize("case", SHOWN, ids=[f"{c.entry}: {' '.join(c.args)}" for c in SHOWN])
def test_shown(arm: Guarded, sim: Sim, tmp_path, case, posed):  # noqa: F811
    check_shown(arm, sim.port, tmp_path, case)


@pytest.fixture
def posed(arm: Guarded, sim: Sim):  # noqa: F811
    """The arm at J_AT, its IO and RS-485 timeouts at IO's values, reduced mode on, the report
    carrying currents (1), the tool IO monitor on at 50, two servos reporting codes; all but the
    joints put back afterwards."""
    if max(abs(a - b) for a, b in zip(arm.get_servo_angle()[1], J_AT)) > 0.01:
        make_ready(arm)
        assert arm.set_servo_angle(angle=J_AT, speed=60, mvacc=500, wait=True, timeout=10) == 0
    saved = sim.call(lambda c: {k: getattr(c.s.io, k) for k in IO})
    servo_codes = sim.call(lambda c: c.s.servo_codes)
    sim.call(lambda c: [setattr(c.s.io, k, v) for k, v in IO.items()])
    sim.call(lambda c: setattr(c.s, "servo_codes", tuple(SERVO_CODES.get(j + 1, 0) for j in range(len(servo_codes)))))
    assert arm.set_reduced_mode(True) == 0 and arm.set_report_tau_or_i(1) == 0
    assert arm.set_tgpio_monitor_params(1, 50) == 0
    yield
    assert arm.set_reduced_mode(False) == 0 and arm.set_report_tau_or_i(0) == 0
    assert arm.set_tgpio_monitor_params(0, 0) == 0
    sim.call(lambda c: [setattr(c.s.io, k, v) for k, v in saved.items()])
    sim.call(lambda c: setattr(c.s, "servo_codes", servo_codes))


def _lite6_json(sim: Sim, tmp_path, *args: str):  # noqa: F811
    result, env = invoke(["-r", f"tcp://127.0.0.1:{sim.port}", "--json", *args], private_env(tmp_path))
    assert result.exception is None or result.exit_code != 0, result.exception
    return result.exit_code, json.loads(env.stdout.getvalue()), env


def _requests(sim: Sim, mark) -> list[tuple[int, bytes]]:  # noqa: F811
    requests, _ = sim.trace.since(mark)
    return [(r[0], r[3]) for r in requests]


def _sdk_requests(call) -> list[tuple[int, bytes]]:
    return [(f[6], bytes(f[7:])) for f in capture(call)]


def _in_order(theirs: list, mine: list) -> bool:
    it = iter(mine)
    return all(any(t == m for m in it) for t in theirs)


# -- the error details: `lite6 errors` reads the info type of the error the controller is in -------

DEG = math.degrees
ERRORS = [
    # entry, error, info type, the simulator's details (wire units), the SDK's value for them
    ("get_c23_error_info", 23, 103, errorinfo.joint_angles({2: 2.5, 5: -2.2}), [(2, DEG(2.5)), (5, DEG(-2.2))]),
    ("get_c38_error_info", 38, 106, errorinfo.joint_angles({3: 2.8}), [(3, DEG(2.8))]),
    ("get_c24_error_info", 24, 104, (4, 3.5), [4, DEG(3.5)]),
    ("get_c31_error_info", 31, 101, (6, 1.25, 9.75), [6, 1.25, 9.75]),
    ("get_c37_error_info", 37, 102, (2, 0.75), [2, DEG(0.75)]),
    ("get_c60_error_info", 60, 105, (250.0, 312.5), [250.0, 312.5]),
]


def _shown_details(doc) -> list:
    """lite6's details of the error, in the SDK's shape (degrees, as the SDK's default)."""
    d = doc["error_details"]
    kind = d["kind"]
    if kind in ("joint-limit", "joint-hard-limit"):
        return [(j["joint"], j["angle"]) for j in d["joints"]]
    return {"collision": lambda: [d["joint"], d["expected_torque"], d["actual_torque"]],
            "payload": lambda: [d["joint"], d["angle"]],
            "joint-speed": lambda: [d["joint"], d["speed"]],
            "tcp-speed": lambda: [d["max_speed"], d["speed"]]}[kind]()


@pytest.mark.parametrize("entry,code,info_type,values,expected", ERRORS, ids=[e[0] for e in ERRORS])
def test_errors_reads_and_shows_the_sdks_error_details(arm: Guarded, sim: Sim, tmp_path,  # noqa: F811
                                                       entry, code, info_type, values, expected):
    make_ready(arm)
    sim.call(lambda c: c.fault(code, (info_type, errorinfo.encode(info_type, *values))))
    try:
        mark = sim.trace.mark()
        _, doc, _ = _lite6_json(sim, tmp_path, "errors")
        mine = _requests(sim, mark)
        mark = sim.trace.mark()
        ret, theirs = getattr(arm, entry)()
        assert ret == 0
        # the SDK's request for the details (GET_COMMON_INFO with the info type) is among lite6's
        sdk = _requests(sim, mark)
        assert sdk == _sdk_requests(lambda c: c.get_common_info(info_type)) == [(234, bytes([info_type]))]
        assert _in_order(sdk, mine), mine
        assert close(_shown_details(doc), theirs, 1e-3), (_shown_details(doc), theirs)
        assert close(theirs, expected, 1e-3), theirs  # and both are the simulator's details
        assert [doc["error_code"], doc["warn_code"]] == arm.get_err_warn_code()[1] == [code, 0]
    finally:
        assert arm.clean_error() == 0  # at once: the SDK's report may not show the error yet
        make_ready(arm)


# -- the servo versions: the SDK reads each joint's 0x0801, its debug message, 0x0802, 0x0803 ------

def test_info_versions_reads_and_shows_the_sdks_servo_versions(arm: Guarded, sim: Sim, tmp_path):  # noqa: F811
    # the debug message tells the SDK whether the servo answers its normal registers (it does
    # unless in error); lite6 reads them directly: the SDK's other requests are lite6's, in order
    make_ready(arm)
    mark = sim.trace.mark()
    _, doc, _ = _lite6_json(sim, tmp_path, "info", "--versions")
    mine = _requests(sim, mark)
    mark = sim.trace.mark()
    ret, theirs = arm.get_servo_version(servo_id=8)  # above the axis count: every joint's
    assert ret == 0
    sdk = _requests(sim, mark)
    dbmsg = 106
    assert [r for r, _ in sdk].count(dbmsg) == 6
    assert _in_order([r for r in sdk if r[0] != dbmsg], mine), (sdk, mine)
    shown = doc["versions"]
    assert [shown[f"J{n}"] for n in range(1, 7)] == theirs and len(theirs) == 6
    # and the boards' versions, whose frames test_frames compares
    assert shown["tool_board"] == arm.get_tgpio_version()[1]
    assert shown["base_board"] == arm.get_base_board_version()[1]


# -- the trajectory list: Studio's HTTP service (18333, shifted for the simulator), no frame -------

def test_traj_list_shows_the_sdks_get_trajectories(arm: Guarded, sim: Sim, tmp_path):  # noqa: F811
    from lite6cli.protocol.ports import shifted
    from lite6cli.sim.motion import TICK

    names = {"pick": 250, "place-2": 40}  # samples
    sim.call(lambda c: c.s.trajectories.update({n: [[0.1 * i] * 6 for i in range(k)] for n, k in names.items()}))
    try:
        _, doc, _ = _lite6_json(sim, tmp_path, "traj", "list")
        # the XArmAPI entry's own body (XArm.get_trajectories) with the `ip` it takes: the SDK
        # asks http://IP:18333/cmd; the simulator's port with the rest as a fragment is that URL
        ip = f"127.0.0.1:{shifted(sim.port)['studio']}/cmd#"
        ret, theirs = arm.sdk._arm.get_trajectories(ip=ip)
        assert ret == 0
        assert close(theirs, [{"name": n, "duration": k * TICK} for n, k in sorted(names.items())], 1e-6)
        assert close([{"name": t["name"], "duration": t["seconds"]} for t in doc["trajectories"]], theirs, 1e-6)
    finally:
        sim.call(lambda c: [c.s.trajectories.pop(n, None) for n in names])


# -- the mounting angles: Studio's HTTP service, as the SDK asks it -----------------------------------

def test_get_mount_asks_studio_as_the_sdks_get_mount_direction(arm: Guarded, sim: Sim, tmp_path,  # noqa: F811
                                                              monkeypatch):
    # get_mount_direction() is a POST to Studio's HTTP service (port 18333), not the arm's protocol:
    # the SDK's request goes on to the simulator's shifted Studio port; `lite6 get mount` must
    # post the same body and show the same angles

    from lite6cli.protocol.ports import shifted
    from lite6cli.sim import studio

    studio_port = shifted(sim.port)["studio"]
    got: list[tuple[str, bytes]] = []
    answer = studio.answer
    monkeypatch.setattr(studio, "answer", lambda ctl, path, body: got.append((path, body)) or answer(ctl, path, body))


    monkeypatch.setattr(arm.sdk._studio, "_Studio__session", StudioForward(studio_port, "/v2/api"))
    assert arm.set_mount_direction(30, 45) == 0  # tilted 30 deg, turned 45
    try:
        code, theirs = arm.get_mount_direction()
        assert code == 0 and close(list(theirs), [30, 45], 1e-3), theirs
        exit_code, doc, env = _lite6_json(sim, tmp_path, "get", "mount")
        assert exit_code == 0, env.stderr.getvalue()
        assert doc["mount"]["from"] == "Studio"
        assert close([doc["mount"]["tilt"], doc["mount"]["rotation"]], list(theirs), 1e-3)
        assert [p for p, _ in got] == ["/v2/api", "/v2/api"]
        sdk_body, our_body = (json.loads(b) for _, b in got)
        assert our_body == sdk_body == {"cmd": "XArm.xarm_mount_degrees", "args": [], "kwargs": {}}
    finally:
        assert arm.set_mount_direction(0, 0) == 0
