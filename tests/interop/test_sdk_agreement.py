"""Our codec against the vendor SDK's own frames (xarm-python-sdk, read not copied).

The SDK builds the request bytes itself (through tests/interop/sdk_frames.py,
which only fakes its port); our encoder must produce the same bytes for the
same call, and the SDK must read our encoded responses as the values we meant.
"""

from __future__ import annotations

import math

import pytest

from lite6cli.protocol import encode_request, encode_response

from .sdk_frames import capture, capture_full, capture_one, hexs

PI = math.pi
POSE = [400.0, 0.0, 200.0, PI, 0.0, 0.0]
POSE2 = [400.0, 100.0, 200.0, PI, 0.0, 0.0]
J = [PI / 3, 0, 0, 0, 0, 0, 0]
V20, A500 = math.radians(20), math.radians(500)
MOVE = {"pose": POSE, "speed": 100, "acc": 2000, "mvtime": 0}


def case(sdk_call, register, params=None, **kw):
    return pytest.param(sdk_call, register, params or {}, kw, id=f"{register}-{len(params or {})}-{len(kw)}")


CASES = [
    case(lambda c: c.get_version(), 1),
    case(lambda c: c.get_robot_sn(), 2),
    case(lambda c: c.reload_dynamics(), 4),
    case(lambda c: c.get_report_tau_or_i(), 5),
    case(lambda c: c.get_tcp_rotation_radius(6), 6, {"value": 6}),
    case(lambda c: c.system_control(2), 10, {"value": 2}),
    case(lambda c: c.motion_en(8, 1), 11, {"servo_id": 8, "enable": 1}),
    case(lambda c: c.set_state(0), 12, {"state": 0}),
    case(lambda c: c.get_state(), 13),
    case(lambda c: c.get_cmdnum(), 14),
    case(lambda c: c.get_err_code(), 15),
    case(lambda c: c.clean_err(), 16),
    case(lambda c: c.clean_war(), 17),
    case(lambda c: c.set_brake(8, 1), 18, {"servo_id": 8, "value": 1}),
    case(lambda c: c.set_brake(3, 0), 18, {"servo_id": 3, "value": 0}),
    case(lambda c: c.set_mode(0, detection_param=0), 19, {"mode": 0, "detection": 0}),
    case(lambda c: c.set_mode(2), 19, {"mode": 2}),
    case(lambda c: c.move_line_common([200, 50, 200, PI, 0, 0], 100, 2000, 0, -1), 21,
         {"pose": [200, 50, 200, PI, 0, 0], "speed": 100, "acc": 2000, "mvtime": 0, "radius": -1,
          "coord": 0, "is_axis_angle": 0, "only_check_type": 0}, protocol=3, tid=8),
    case(lambda c: c.move_line_common(POSE, 100, 2000, 0, 5, coord=1, is_axis_angle=True, motion_type=2), 21,
         {**MOVE, "radius": 5, "coord": 1, "is_axis_angle": 1, "only_check_type": 0, "motion_type": 2}),
    case(lambda c: c.move_line(POSE, 100, 2000, 0), 21, MOVE),
    case(lambda c: c.move_lineb(POSE, 100, 2000, 0, 50), 22, {**MOVE, "radius": 50}),
    case(lambda c: c.move_joint(J, V20, A500, 0), 23, {"joints": J, "speed": V20, "acc": A500, "mvtime": 0}),
    case(lambda c: c.move_jointb(J, V20, A500, 10), 24, {"joints": J, "speed": V20, "acc": A500, "radius": 10}),
    case(lambda c: c.move_gohome(PI, 6.981317, 0), 25, {"speed": PI, "acc": 6.981317, "mvtime": 0}),
    case(lambda c: c.sleep_instruction(3.0), 26, {"seconds": 3.0}),
    case(lambda c: c.move_circle_common(POSE, POSE2, 100, 2000, 0, 50), 27,
         {"pose1": POSE, "pose2": POSE2, "speed": 100, "acc": 2000, "mvtime": 0, "percent": 50,
          "coord": 0, "is_axis_angle": 0, "only_check_type": 0}),
    case(lambda c: c.move_circle(POSE, POSE2, 100, 2000, 0, 50), 27,
         {"pose1": POSE, "pose2": POSE2, "speed": 100, "acc": 2000, "mvtime": 0, "percent": 50}),
    case(lambda c: c.move_line_tool(POSE, 100, 2000, 0), 28, MOVE),
    case(lambda c: c.move_servoj(J, 0, 0, 0), 29, {"joints": J, "speed": 0, "acc": 0, "mvtime": 0}),
    case(lambda c: c.move_servo_cartesian(POSE, 0, 0, 1), 30, {"pose": POSE, "speed": 0, "acc": 0, "coord": 1}),
    case(lambda c: c.set_tcp_jerk(2000), 31, {"jerk": 2000}),
    case(lambda c: c.set_tcp_maxacc(6000), 32, {"acc": 6000}),
    case(lambda c: c.set_joint_jerk(10000), 33, {"jerk": 10000}),
    case(lambda c: c.set_joint_maxacc(400), 34, {"acc": 400}),
    case(lambda c: c.set_tcp_offset(POSE), 35, {"offset": POSE}),
    case(lambda c: c.set_tcp_load(1.0, [400, 0, 200]), 36, {"mass": 1.0, "center_of_mass": [400, 0, 200]}),
    case(lambda c: c.set_collis_sens(4), 37, {"sensitivity": 4}),
    case(lambda c: c.set_teach_sens(4), 38, {"sensitivity": 4}),
    case(lambda c: c.clean_conf(), 39),
    case(lambda c: c.save_conf(), 40),
    case(lambda c: c.get_tcp_pose(), 41),
    case(lambda c: c.get_joint_pos(), 42),
    case(lambda c: c.get_joint_states(num=3), 42, {"num": 3}, variant=1),
    case(lambda c: c.get_ik(POSE, limited=False), 43, {"pose": POSE, "limited": 0}),
    case(lambda c: c.get_ik(POSE, limited=True, ref_angles=J), 43, {"pose": POSE, "limited": 1, "ref_joints": J}),
    case(lambda c: c.get_fk(J), 44, {"joints": J}),
    case(lambda c: c.is_joint_limit(J), 45, {"joints": J}),
    case(lambda c: c.is_tcp_limit(POSE), 46, {"pose": POSE}),
    case(lambda c: c.set_reduced_linespeed(400), 47, {"max_tcp_speed": 400}),
    case(lambda c: c.set_reduced_jointspeed(1.0), 48, {"max_joint_speed": 1.0}),
    case(lambda c: c.set_reduced_mode(1), 50, {"on": 1}),
    case(lambda c: c.set_gravity_dir([0, 0, -1]), 51, {"direction": [0, 0, -1]}),
    case(lambda c: c.set_xyz_limits([600, 200, 500, 100, 600, 200]), 52, {"limits": [600, 200, 500, 100, 600, 200]}),
    case(lambda c: c.set_reduced_jrange([-1.0, 1.0] * 7), 58, {"ranges": [-1.0, 1.0] * 7}),
    case(lambda c: c.set_fense_on(1), 59, {"on": 1}),
    case(lambda c: c.set_collis_reb(0), 60, {"on": 0}),
    case(lambda c: c.set_record_traj(1), 61, {"on": 1}),
    case(lambda c: c.save_traj("test.traj"), 62, {"filename": "test.traj"}),
    case(lambda c: c.load_traj("test.traj"), 63, {"filename": "test.traj"}),
    case(lambda c: c.playback_traj(1, 1), 64, {"times": 1, "speed_factor": 1}),
    case(lambda c: c.playback_traj_old(3), 64, {"times": 3}),
    case(lambda c: c.set_world_offset(POSE), 73, {"offset": POSE}),
    case(lambda c: c.get_pose_offset(POSE, POSE2), 76, {"pose1": POSE, "pose2": POSE2,
                                                        "orient_type_in": 0, "orient_type_out": 0}),
    case(lambda c: c.set_collision_tool_model(7, []), 78, {"tool_type": 7}),
    case(lambda c: c.set_collision_tool_model(22, [1, 2, 3, 4, 5, 6]), 78,
         {"params": [1, 2, 3, 4, 5, 6], "tool_type": 22}),
    case(lambda c: c.vc_set_jointv([PI / 6, -0.1, 0, 0, 0, 0, 0], 1, 0.2), 81,
         {"joint_speeds": [PI / 6, -0.1, 0, 0, 0, 0, 0], "sync": 1, "duration": 0.2}),
    case(lambda c: c.vc_set_linev([30, 0, 20, PI / 6, 0, 0], 0, 0.2), 82,
         {"speeds": [30, 0, 20, PI / 6, 0, 0], "coord": 0, "duration": 0.2}),
    case(lambda c: c.move_relative([10, 0, 0, 0, 0, 0, 0], 100, 2000, 0, -1), 83,
         {"delta": [10, 0, 0, 0, 0, 0, 0], "speed": 100, "acc": 2000, "mvtime": 0, "radius": -1,
          "is_joint_motion": 0, "is_axis_angle": 0}),
    case(lambda c: c.move_line_aa([0, 0, 0, 0, 0, 2 * PI], 100, 2000, 0, 0, 1), 92,
         {"pose_aa": [0, 0, 0, 0, 0, 2 * PI], "speed": 100, "acc": 2000, "mvtime": 0, "coord": 0, "relative": 1}),
    case(lambda c: c.move_servo_cart_aa(POSE, 0, 0, 1, 0), 93,
         {"pose_aa": POSE, "speed": 0, "acc": 0, "tool_coord": 1, "relative": 0}),
    case(lambda c: c.servo_addr_r16(2, 0x0A14), 102, {"axis": 2, "addr": 0x0A14}),
    case(lambda c: c.servo_addr_r16(1, 0x0801), 102, {"axis": 1, "addr": 0x0801}),
    case(lambda c: c.cali_tcp_pose([POSE, POSE2, POSE, POSE2]), 111, {"four_poses": (POSE + POSE2) * 2}),
    case(lambda c: c.cali_tcp_orient([PI, 0, 0], [PI, 0, PI / 2]), 112, {"rpy_be_rpy_bt": [PI, 0, 0, PI, 0, PI / 2]}),
    case(lambda c: c.cali_user_orient([POSE, POSE2, POSE], mode=0, trust_ind=1), 113,
         {"three_poses": POSE + POSE2 + POSE, "mode": 0, "trust_ind": 1}),
    case(lambda c: c.cali_user_pos([0, 0, PI / 2], [300, -100, 50]), 114,
         {"rpy_ub_pos_b_uorg": [0, 0, PI / 2, 300, -100, 50]}),
    case(lambda c: c.iden_joint_friction("XI120307201L1B"), 115, {"robot_sn": "XI120307201L1B"}),
    case(lambda c: c.tgpio_addr_w16(0x0A15, 257.0), 127, {"host_id": 9, "addr": 0x0A15, "value": 257.0}),
    case(lambda c: c.tgpio_set_digital(1, 1, sync=1), 127,
         {"host_id": 9, "addr": 0x0A15, "value": 257.0, "sync": 1}, protocol=3, tid=32),
    case(lambda c: c.tgpio_set_digital(2, 0, sync=1), 127,
         {"host_id": 9, "addr": 0x0A15, "value": 512.0, "sync": 1}, protocol=3, tid=33),
    case(lambda c: c.tgpio_addr_r16(0x0A14), 128, {"host_id": 9, "addr": 0x0A14}),
    case(lambda c: c.tgpio_addr_r16(0x0A17), 128, {"host_id": 9, "addr": 0x0A17}),
    case(lambda c: c.tgpio_addr_r16(0x0A0B), 128, {"host_id": 9, "addr": 0x0A0B}),
    case(lambda c: c.tgpio_addr_w16(0x1A0B, 5), 127, {"host_id": 9, "addr": 0x1A0B, "value": 5.0}),
    case(lambda c: c.set_modbus_timeout(100), 123, {"timeout": 100}),
    case(lambda c: c.set_modbus_timeout(50, is_transparent_transmission=True), 240, {"timeout": 50}),
    case(lambda c: c.get_common_param(4), 233, {"param_type": 4}),
    case(lambda c: c.check_verification(), 3),
    case(lambda c: c.get_traj_speeding(2), 230, {"rate": 2}),
    case(lambda c: c.set_common_param(2, 5), 232, {"param_type": 2, "value": bytes([5, 0, 0, 0])}),
    case(lambda c: c.set_common_param(15, [1, 20]), 232, {"param_type": 15, "value": bytes([1, 0, 0, 0, 20, 0, 0, 0])}),
    case(lambda c: c.set_common_param(26, [2, 1, 2, 1]), 232, {"param_type": 26, "value": bytes([2, 1, 2, 1])}),
    case(lambda c: c.get_common_info(2), 234, {"info_type": 2}),
    case(lambda c: c.set_dh_params([0.5] * 24 + [0] * 4, 1), 68, {"dh_params": [0.5] * 24 + [0] * 4, "flag": 1}),
    case(lambda c: c.tgpio_set_modbus([1, 3, 0, 0, 0, 2], 6), 124,
         {"host_id": 9, "rtu_frame": bytes([1, 3, 0, 0, 0, 2])}),
    case(lambda c: c.tgpio_set_modbus([1, 3, 0, 0, 0, 2, 0xC4, 0x0B], 8, is_transparent_transmission=True), 241,
         {"host_id": 9, "data": bytes([1, 3, 0, 0, 0, 2, 0xC4, 0x0B])}),
    case(lambda c: c.tgpio_addr_r16(0x0A12), 128, {"host_id": 9, "addr": 0x0A12}),
    case(lambda c: c.tgpio_addr_r16(0x0803, bid=10), 128, {"host_id": 10, "addr": 0x0803}),
    case(lambda c: c.cgpio_get_auxdigit(), 131),
    case(lambda c: c.cgpio_get_analog1(), 132),
    case(lambda c: c.cgpio_get_analog2(), 133),
    case(lambda c: c.cgpio_set_auxdigit(7, 0), 134, {"word_0_7": 0x8000}),
    case(lambda c: c.cgpio_set_auxdigit(7, 0, sync=True), 134, {"word_0_7": 0x8000, "sync": 1}),
    case(lambda c: c.cgpio_set_auxdigit(9, 1), 134, {"word_0_7": 0, "word_8_15": 0x0202}),
    case(lambda c: c.cgpio_set_analog1(5.0), 135, {"raw": 2047}),
    case(lambda c: c.cgpio_set_analog2(10.0), 136, {"raw": 4095}),
    case(lambda c: c.cgpio_set_infun(2, 1), 137, {"io": 2, "function": 1}),
    case(lambda c: c.cgpio_set_outfun(3, 11), 138, {"io": 3, "function": 11}),
    case(lambda c: c.cgpio_get_state(), 139),
    case(lambda c: c.cgpio_delay_set_digital(0, 1, 3.0), 142, {"io": 0, "level": 1, "delay": 3.0}),
    case(lambda c: c.tgpio_delay_set_digital(0, 1, 3.0), 143, {"io": 0, "level": 1, "delay": 3.0}),
    case(lambda c: c.cgpio_position_set_digital(0, 1, [400, 0, 200], 50), 144,
         {"io": 0, "level": 1, "xyz": [400, 0, 200], "tolerance_radius": 50}),
    case(lambda c: c.tgpio_position_set_digital(0, 1, [300, 0, 300], 3), 145,
         {"io": 0, "level": 1, "xyz": [300, 0, 300], "tolerance_radius": 3}),
    case(lambda c: c.config_io_stop_reset(0, 1), 146, {"io_type": 0, "on": 1}),
    case(lambda c: c.cgpio_position_set_analog(0, 0, [400, 0, 200], 50), 147,
         {"io": 0, "raw": 0, "xyz": [400, 0, 200], "tolerance_radius": 50}),
    case(lambda c: c.iden_tcp_load(0.5), 204, {"type": 1, "estimated_mass": 0.5}),
    case(lambda c: c.set_feedback_type(2), 254, {"mask": 2}),
]


@pytest.mark.parametrize("sdk_call,register,params,kw", CASES)
def test_our_request_bytes_equal_the_sdks(sdk_call, register, params, kw):
    protocol, tid = kw.get("protocol", 2), kw.get("tid", 1)
    theirs = capture_one(sdk_call, protocol=protocol, tid=tid)
    ours = encode_request(register, params, tid=tid, protocol=protocol, variant=kw.get("variant"))
    assert hexs(ours) == hexs(theirs)


def _sdk_reads(call, register, params):
    """What the SDK returns when the controller answers with our encoded response."""
    payload = encode_response(register, params)[8:]
    return capture_full(call, replies={register: payload}).result


def test_sdk_reads_our_pose_response():
    ret = _sdk_reads(lambda c: c.get_tcp_pose(), 41, {"pose": (87.0, 0.0, 154.2, PI, 0.0, 0.0)})
    assert ret[0] == 0 and ret[1:] == pytest.approx([87.0, 0.0, 154.2, PI, 0.0, 0.0], rel=1e-6)


def test_sdk_reads_our_big_endian_tool_register():
    ret = _sdk_reads(lambda c: c.tgpio_addr_r16(0x0A17), 128, {"value": 1805})
    assert ret[0] == 0 and ret[1] == 1805


def test_sdk_reads_our_calibration_results():
    ret = _sdk_reads(lambda c: c.cali_tcp_pose([POSE] * 4), 111, {"tcp_xyz": (1.5, -2.0, 60.25)})
    assert ret[0] == 0 and ret[1:] == pytest.approx([1.5, -2.0, 60.25])
    ret = _sdk_reads(lambda c: c.cali_user_orient([POSE] * 3), 113, {"rpy": (0.0, 0.5, -1.25)})
    assert ret[0] == 0 and ret[1:] == pytest.approx([0.0, 0.5, -1.25])


def test_sdk_reads_our_error_codes():
    ret = _sdk_reads(lambda c: c.get_err_code(), 15, {"error_code": 21, "warn_code": 14})
    assert ret[1:3] == [21, 14]


def test_sdk_reads_our_version_string():
    ret = _sdk_reads(lambda c: c.get_version(), 1, {"version": "6,9,LI1006,DL1000,v2.5.5"})
    text = bytes(ret[1:]).rstrip(b"\x00").decode() if isinstance(ret[1], int) else str(ret[1:])
    assert "6,9,LI1006,DL1000,v2.5.5" in text


# -- `lite6 tool`: the frames our client sends are the SDK's for the same call (docs/PROTOCOL.md §6.15)

def _our_frames(*args: str) -> list[bytes]:
    """The frames `lite6 --dry-run --trace ARGS` would send, tid and protocol left out."""
    from ..helpers import private_env
    from ..inprocess import invoke

    result, env = invoke(["--dry-run", "--trace", *args], private_env())
    assert result.exit_code == 0, env.stderr.getvalue()
    return [bytes.fromhex(line[3:].split("  ")[0])[4:] for line in env.stderr.getvalue().splitlines()
            if line.startswith("-> ")]


@pytest.mark.parametrize("args,sdk_call", [
    (["tool", "modbus", "read-holding", "0", "2"], lambda c: c.tgpio_set_modbus([1, 3, 0, 0, 0, 2], 6)),
    (["tool", "modbus", "read-input", "5", "3", "-u", "7"], lambda c: c.tgpio_set_modbus([7, 4, 0, 5, 0, 3], 6)),
    (["tool", "modbus", "write-coil", "2", "on"], lambda c: c.tgpio_set_modbus([1, 5, 0, 2, 0xFF, 0], 6)),
    (["tool", "modbus", "write-holding", "1", "10", "0x1234"],
     lambda c: c.tgpio_set_modbus([1, 16, 0, 1, 0, 2, 4, 0, 10, 0x12, 0x34], 11)),
    (["tool", "modbus", "read-holding", "0", "2", "--transparent"],
     lambda c: c.tgpio_set_modbus([1, 3, 0, 0, 0, 2, 0xC4, 0x0B], 8, is_transparent_transmission=True)),
    (["tool", "rs485", "send", "01", "03", "00", "00", "00", "02"],
     lambda c: c.tgpio_set_modbus([1, 3, 0, 0, 0, 2, 0xC4, 0x0B], 8, is_transparent_transmission=True)),
    (["tool", "rs485", "timeout", "100"], lambda c: c.set_modbus_timeout(100)),
    (["tool", "rs485", "timeout", "50", "--transparent"],
     lambda c: c.set_modbus_timeout(50, is_transparent_transmission=True)),
    (["tool", "rs485", "timeout"], lambda c: c.get_common_param(4)),
])
def test_lite6_tool_sends_the_sdks_frames(args, sdk_call):
    assert [hexs(f) for f in _our_frames(*args)] == [hexs(f[4:]) for f in capture(sdk_call)]


def test_setting_the_tool_baud_rate_writes_what_the_sdk_writes():
    """set_modbus_baudrate: the index to 0x1A0B, then 1 to 0x0607 (the end board's soft reboot)."""
    theirs = capture(lambda c: c.set_modbus_baudrate(115200))[1:]  # after its read of the present rate
    assert [hexs(f) for f in _our_frames("tool", "rs485", "baud", "115200")] == [hexs(f[4:]) for f in theirs]


# -- the common parameters and the rest that were only `lite6 proto` (docs/PROTOCOL.md §6.12)

# XArmAPI.set_dh_params pads to 28 before the command layer (whose own padding would fail)
DH = [0, 243.3, 0, 0, -PI / 2, 0, -PI / 2, 0, -PI / 2, 0, PI, 200, 0, 227.6, PI / 2, 87, 0, 0, PI / 2, 0,
      0, 61.5, -PI / 2, 0]


def _words(values) -> list[str]:
    return [repr(float(v)) for v in values]


@pytest.mark.parametrize("args,sdk_call", [
    (["get", "verification"], lambda c: c.check_verification()),
    (["traj", "speeding", "--speed", "2"], lambda c: c.get_traj_speeding(2)),
    (["--radians", "kin", "pose-offset", *_words(POSE), *_words(POSE2)], lambda c: c.get_pose_offset(POSE, POSE2)),
    (["--radians", "kin", "pose-offset", *_words(POSE), *_words(POSE2), "--axis-angle-in", "--axis-angle-out"],
     lambda c: c.get_pose_offset(POSE, POSE2, 1, 1)),
    (["get", "cmd-mat-history"], lambda c: c.get_common_param(2)),
    (["set", "cmd-mat-history", "5"], lambda c: c.set_common_param(2, 5)),
    (["get", "fdb-mat-history"], lambda c: c.get_common_param(3)),
    (["set", "fdb-mat-history", "300"], lambda c: c.set_common_param(3, 300)),
    # set_external_device_monitor_params(dev_type, frequency) / set_tgpio_monitor_params(io_type, frequency)
    (["get", "external-device-monitor"], lambda c: c.get_common_param(15)),
    (["set", "external-device-monitor", "robotiq", "100"], lambda c: c.set_common_param(15, [4, 100])),
    (["set", "external-device-monitor", "off"], lambda c: c.set_common_param(15, [0, 0])),
    (["get", "tgpio-monitor"], lambda c: c.get_common_param(16)),
    (["set", "tgpio-monitor", "on", "50"], lambda c: c.set_common_param(16, [1, 50])),
    (["get", "iden-status"], lambda c: c.get_common_info(2)),
    (["get", "poe-status"], lambda c: c.get_common_info(1)),
    # set_modbusrtu_params(slave_id, baudrate, stopbits, parity): the rate as its table index
    (["tool", "rs485", "params"], lambda c: c.get_common_param(26)),
    (["tool", "rs485", "params", "2", "9600", "--stop-bits", "2", "--parity", "1"],
     lambda c: c.set_common_param(26, [2, 1, 2, 1])),
    (["tool", "rs485", "params", "1", "115200"], lambda c: c.set_common_param(26, [1, 5, 1, 0])),
    (["--radians", "set", "dh", *_words(DH), "save"], lambda c: c.set_dh_params(DH + [0] * 4, 1)),
    (["--radians", "set", "dh", *_words(DH)], lambda c: c.set_dh_params(DH + [0] * 4, 0)),
    (["set", "dh", "default", "delete"], lambda c: c.set_dh_params([0.0] * 28, 4)),
])
def test_lite6_commands_send_the_sdks_frames(args, sdk_call):
    assert [hexs(f) for f in _our_frames(*args)] == [hexs(f[4:]) for f in capture(sdk_call)]


@pytest.mark.parametrize("args,sdk_call", [
    (["tool", "modbus", "write-coils", "3", "on", "off", "on", "on", "0", "0", "0", "0", "1", "1"],
     lambda c: c.write_multiple_coil_bits(3, [1, 0, 1, 1, 0, 0, 0, 0, 1, 1])),
    (["tool", "modbus", "mask-write", "4", "0x00f2", "0x0025"], lambda c: c.mask_write_holding_register(4, 0xF2, 0x25)),
    (["tool", "modbus", "read-write", "0", "3", "2", "7", "0xffff"],
     lambda c: c.write_and_read_holding_registers(0, 3, 2, [7, 0xFFFF])),
])
def test_the_new_modbus_functions_carry_the_sdks_pdus(args, sdk_call):
    """The SDK builds these PDUs for the controller's Modbus-TCP server; on the tool's RS-485 the
    same PDU goes after the unit, through register 124 as tgpio_set_modbus sends any RTU frame."""
    pdu = capture(sdk_call)[0][7:]
    rtu = [1, *pdu]
    theirs = capture(lambda c: c.tgpio_set_modbus(rtu, len(rtu)))
    assert [hexs(f) for f in _our_frames(*args)] == [hexs(f[4:]) for f in theirs]


def test_sdk_reads_our_common_params_as_we_do():
    """What the simulator answers for type 26 and 16 reads, through the SDK's own decoding."""
    from lite6cli.protocol import common

    raw = common.answer(26, bytes([2, 1, 2, 1]))
    ret = _sdk_reads(lambda c: c.get_common_param(26), 233, {"value": raw})
    assert ret[0] == 0 and list(ret[1]) == [2, 1, 2, 1]
    raw = common.answer(16, common.encode_ints([1, 50]))
    ret = _sdk_reads(lambda c: c.get_common_param(16), 233, {"value": raw})
    assert ret[0] == 0 and ret[1] == [1, 50]
    ret = _sdk_reads(lambda c: c.get_traj_speeding(2), 230, {"value1": -1, "value2": 3, "speed": PI})
    assert ret[:3] == [0, -1, 3] and ret[3] == pytest.approx(180.0)
