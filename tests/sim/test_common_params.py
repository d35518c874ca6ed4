"""The simulator's answers to the common parameters and information (232-234), the trajectory
speed check (230), SET_DH (68) and CAL_POSE_OFFSET (76), over the wire (docs/PROTOCOL.md §6.12)."""

from __future__ import annotations

import math
import struct

import pytest

from lite6cli.protocol import common

from .wire import DEG, Wire


def test_integers_go_in_little_endian_and_come_back_big_endian_word_by_word():
    w = Wire()
    w("set_common_param", param_type=15, value=common.encode_ints([3, 200]))
    assert bytes(w("get_common_param", param_type=15)["value"]) == struct.pack(">II", 3, 200)
    w("set_common_param", param_type=2, value=common.encode_ints([7]))
    assert common.decode_ints(bytes(w("get_common_param", param_type=2)["value"])) == [7]


def test_the_modbus_rtu_bytes_come_back_as_sent_and_start_at_the_sdks_defaults():
    w = Wire()
    assert bytes(w("get_common_param", param_type=26)["value"]) == bytes([1, 11, 1, 0])
    w("set_common_param", param_type=26, value=bytes([9, 1, 2, 1]))
    assert bytes(w("get_common_param", param_type=26)["value"]) == bytes([9, 1, 2, 1])
    assert bytes(w("get_common_param", param_type=16)["value"]) == bytes(8)  # monitors off


def test_poe_and_identification_status_are_one_byte_zero():
    w = Wire()
    for info in (common.POE_STATUS, common.IDEN_STATUS):
        assert bytes(w("get_common_info", info_type=info)["value"]) == b"\x00"
    assert w("check_verify")["result"] == 0


def test_set_dh_is_read_back_and_default_restores_the_arm_s_own():
    w = Wire()
    own = tuple(w("get_dh")["dh_params"])
    mine = tuple(float(i) for i in range(24)) + (0.0,) * 4
    assert w("set_dh", dh_params=mine, flag=0)["result"] == 0
    assert tuple(w("get_dh")["dh_params"]) == mine
    pose = w.ctl.tcp_pose()  # the simulated kinematics stay the Lite 6's
    w("set_dh", dh_params=(0.0,) * 28, flag=3)
    assert tuple(w("get_dh")["dh_params"]) == own and w.ctl.tcp_pose() == pose
    assert w.state_byte("set_dh", dh_params=mine, flag=5) & 0x20  # a bad flag: warning 12


def test_traj_speeding_checks_the_loaded_trajectory_at_each_rate(tmp_path):
    w = Wire()
    w.ready()
    assert w("get_traj_speeding", rate=1)["value1"] == 1  # nothing loaded
    w.record_trajectory(tmp_path, "t.traj")  # J1 to 30 deg at 60 deg/s
    w("load_traj", filename="t.traj")
    w.wait(0.5)
    assert w("get_traj_speeding", rate=3)["value1"] == 2
    assert w("get_traj_speeding", rate=2) == {"value1": 0, "value2": 0, "speed": 0.0}
    r = w("get_traj_speeding", rate=4)
    assert (r["value1"], r["value2"]) == (-1, 1) and r["speed"] == pytest.approx(240 * DEG, rel=1e-3)


def test_pose_offset_in_axis_angle_both_ways():
    w = Wire()
    r = w("cal_pose_offset", pose1=(0, 0, 0, 0, 0, 0), pose2=(10, 0, 0, 0, 0, math.pi / 2),
          orient_type_in=1, orient_type_out=1)["offset"]
    assert list(r) == pytest.approx([10, 0, 0, 0, 0, math.pi / 2], abs=1e-5)
