"""The three report streams, every field filled from the controller model."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from .. import kinematics as kin
from ..protocol.reports import encode_report
from .store import FIRMWARE

if TYPE_CHECKING:
    from .model import Controller

G = 9.81
# the joints run from the Lite 6's 24 V DC supply (docs/PROTOCOL.md §10.3); reports carry V x 100
JOINT_VOLTS_X100 = 2400
# a coarse mass model (kg, lever arm in mm) for plausible gravity torques on J2/J3/J5
_UPPER_ARM = (1.2, 100.0)
_FOREARM = (1.0, 150.0)


def gravity_torques(ctl: Controller) -> list[float]:
    q = ctl.s.joints
    mass, *_ = ctl.s.settings.tcp_load
    # horizontal lever of each segment's centre of mass about J2 / J3 (upper arm is vertical at 0)
    a2 = q[1]
    a3 = q[1] + q[2] - math.pi / 2
    up = _UPPER_ARM[0] * G * _UPPER_ARM[1] / 1000 * math.sin(a2)
    fore = (_FOREARM[0] + mass) * G * _FOREARM[1] / 1000 * math.sin(a3)
    t2 = -(up + fore + (_FOREARM[0] + mass) * G * 0.2 * math.sin(a2))
    t3 = -fore
    t5 = -mass * G * 0.0615 * math.sin(q[4]) if mass else 0.0
    return [0.0, t2, t3, 0.0, t5, 0.0]


def report_values(ctl: Controller) -> dict[str, Any]:
    s, st, io = ctl.s, ctl.s.settings, ctl.s.io
    pose = ctl.tcp_pose()
    torques = gravity_torques(ctl)
    currents = [t / 2.0 for t in torques] + [0.0]  # ~2 N*m per A through the gearing
    servo_codes = []
    for code in ctl.s.servo_codes[:7]:
        servo_codes += [0, code]
    limits = ctl.joint_limits()
    config_bits = (st.reduced_mode | st.fence_on << 1 | st.report_currents << 2
                   | st.allow_approx_motion << 3 | st.cartv_continuous << 4)
    return {
        "state": s.state, "mode": s.mode, "cmdnum": min(ctl.cmdnum, 0xFFFF),
        "joints": (*s.joints, 0.0), "pose": tuple(pose),
        "torques": tuple(currents if st.report_currents else [*torques, 0.0]),
        "ft_ext_force": (0.0,) * 6, "ft_raw": (0.0,) * 6,
        "brake_bits": s.brakes_released, "enable_bits": s.enabled,
        "error_code": s.error_code, "warn_code": s.warn_code,
        "tcp_offset": tuple(st.tcp_offset), "tcp_load": tuple(st.tcp_load),
        "collision_sensitivity": st.collision_sensitivity, "teach_sensitivity": st.teach_sensitivity,
        "gravity_direction": tuple(st.gravity_direction),
        "arm_type": 9, "axis": 6, "master_id": 0xAA, "slave_id": 0x55, "motor_tid": 0, "motor_fid": 0,
        "version": f"v{FIRMWARE}",
        "tcp_limits": (st.tcp_jerk, 0.1, st.tcp_maxacc, 0.1, ctl.max_tcp_speed()),
        "joint_limits": (st.joint_jerk, 0.01, st.joint_maxacc, 0.01, ctl.max_joint_speed()),
        "rotation_limits": (st.joint_jerk, st.joint_maxacc),
        "servo_codes": tuple(servo_codes), "tool_codes": (0, 0),
        "temperatures": (32, 33, 33, 31, 30, 30, 0),
        "tcp_speed": ctl.tcp_speed, "joint_speeds": (*ctl.velocity, 0.0),
        "counter": st.counter & 0xFFFFFFFF, "world_offset": tuple(st.world_offset),
        "cgpio_reset_on_stop": io.cgpio_reset_on_stop, "tgpio_reset_on_stop": io.tgpio_reset_on_stop,
        "simulation": st.simulation_robot, "self_collision": st.self_collision,
        "collision_tool_type": st.collision_tool_type,
        "collision_tool_params": tuple(st.collision_tool_params),
        "voltages": (JOINT_VOLTS_X100,) * 6 + (0,), "currents": tuple(currents),
        "cgpio_state": 0, "cgpio_error": 0,
        "di_functional": io.controller_inputs & 0xFF, "di_configurable": io.controller_inputs & 0xFFFF,
        "do_functional": io.controller_outputs & 0xFF, "do_configurable": io.controller_outputs & 0xFFFF,
        "analog_in": tuple(io.analog_in), "analog_out": tuple(io.analog_out),
        "input_functions": tuple(io.input_functions[:8]), "output_functions": tuple(io.output_functions[:8]),
        "input_config": tuple(io.input_functions[8:16]), "output_config": tuple(io.output_functions[8:16]),
        "iden_progress": ctl.iden_progress,
        "orientation_aa": tuple(kin.rpy_to_axis_angle(*pose[3:6])),
        "config_bits": config_bits, "reduced_mode": st.reduced_mode,
        "reduced_boundary": tuple(int(v) for v in st.reduced_boundary),
        "reduced_tcp_speed": st.reduced_tcp_speed, "reduced_joint_speed": st.reduced_joint_speed,
        "reduced_joint_ranges": tuple(v for lo_hi in limits for v in lo_hi) + (0.0, 0.0),
        "fence_on": st.fence_on, "collision_rebound": st.collision_rebound,
        "cgpio_alarm": 0, "switch_bits": 0, "monitor_type": 0, "monitor_state": 0,
        "monitor_values": (0, 0, 0),
    }


def encode(ctl: Controller, stream: str) -> bytes:
    return encode_report(report_values(ctl), stream)
