"""docs/COVERAGE.md rows for the SDK's properties and report callbacks, compared with what lite6 shows.

The SDK answers these entries from the report stream it keeps open (or from what it read once at
connect): they send no request of their own, so there are no frames to compare. Instead one
simulator serves both: the SDK's XArmAPI, connected to it, and `lite6 --json ...` must show the
same value (`Shown`, tests/interop/row_cases.py). So that two defaults cannot agree by accident,
the arm is first put into a state where every compared value differs from the SDK's initial one
and from the simulator's power-on one (`_stage`): joints off zero, a TCP offset, payload, world
offset, sensitivities, gravity, limits, reduced mode and its limits, flags, IO, a counter; the
entries that need a passing state (an error, a warning, a queue, a motion, another mode) get it
just for their case (`SPECIAL`). The report callbacks are compared by a test of their own: what
the SDK's callback receives against what `lite6 log --fields` writes for the same reports.
"""

from __future__ import annotations

import contextlib
import json
import math
from collections.abc import Callable, Iterator
from typing import Any

import pytest

from tests.helpers import private_env
from tests.inprocess import invoke

from .row_cases import Frames, Shown, check_frames, check_shown, close
from .test_sdk_against_sim import Guarded, Sim, arm, make_ready, sim, wait_until  # noqa: F401 (the SDK on a simulator, as fixtures)

JOINTS = [10.0, -15.0, 40.0, 5.0, 30.0, -20.0]  # deg: the staged pose
TCP_OFFSET = [5.0, -3.0, 60.0, 0.0, 0.0, 15.0]
WORLD_OFFSET = [10.0, 20.0, 0.0, 0.0, 0.0, 30.0]
PAYLOAD = (0.4, [2.0, -1.0, 30.0])
GRAVITY = [0.0, 0.6, -0.8]
BOUNDARY = [480, -470, 460, -450, 650, -120]  # x max, x min, y max, y min, z max, z min (mm)
JOINT_RANGES = [-350.0, 350.0, -145.0, 145.0, -3.0, 295.0, -355.0, 355.0, -120.0, 120.0, -358.0, 358.0]
SETTLE = 3.0  # s: longest a setting takes to show in the SDK's report-fed properties


def _ok(code: Any) -> None:
    """The SDK's return code 0 (some setters return it as a one-element list)."""
    assert code in (0, [0]), code


def _set(a: Guarded, setter: Callable[..., Any], *args: Any, **kw: Any) -> None:
    """A setting, then ready again (a setting may stop the arm, as the SDK's manual says)."""
    _ok(setter(*args, **kw))
    _ok(a.set_state(0))


def _stage(a: Guarded, s: Sim) -> None:
    """The state every Shown case starts from (once per module): nothing in it is a default."""
    make_ready(a)
    _ok(a.set_servo_angle(angle=JOINTS, speed=60, mvacc=500, wait=True, timeout=10))
    _set(a, a.set_tcp_offset, TCP_OFFSET)
    _set(a, a.set_tcp_load, *PAYLOAD)
    _set(a, a.set_world_offset, WORLD_OFFSET)
    _set(a, a.set_collision_sensitivity, 4)
    _set(a, a.set_teach_sensitivity, 2)
    _set(a, a.set_gravity_direction, GRAVITY)
    _set(a, a.config_cgpio_reset_when_stop, True)
    _set(a, a.set_tcp_jerk, 2500)
    _set(a, a.set_tcp_maxacc, 30000)
    _set(a, a.set_joint_jerk, 20000)  # deg/s^3 (the SDK's default unit)
    _set(a, a.set_joint_maxacc, 900)  # deg/s^2
    _set(a, a.set_reduced_max_tcp_speed, 321)
    _set(a, a.set_reduced_max_joint_speed, 77)
    _set(a, a.set_reduced_tcp_boundary, BOUNDARY)
    _set(a, a.set_reduced_joint_range, JOINT_RANGES)
    _set(a, a.set_reduced_mode, True)
    _set(a, a.set_fence_mode, True)
    _set(a, a.set_collision_rebound, True)
    _set(a, a.set_allow_approx_motion, True)
    _set(a, a.set_cartesian_velo_continuous, True)
    _set(a, a.set_self_collision_detection, False)
    _set(a, a.set_collision_tool_model, 22, x=40, y=50, z=60)
    _set(a, a.set_counter_reset)
    for _ in range(3):
        _ok(a.set_counter_increase())
    _set(a, a.set_cgpio_digital, 2, 1)
    _set(a, a.set_cgpio_digital, 9, 1)
    _set(a, a.set_cgpio_analog, 1, 3.3)
    _set(a, a.set_cgpio_digital_input_function, 3, 2)
    _set(a, a.set_cgpio_digital_output_function, 5, 11)
    s.admin({"set": {"controller_inputs": 0b1001_0110_0000_0101, "analog_in": [2048, 1000]}})
    make_ready(a)
    settled = {
        "tcp offset": lambda: close(a.tcp_offset, TCP_OFFSET, 1e-3),
        "world offset": lambda: close(a.world_offset, WORLD_OFFSET, 1e-3),
        "payload": lambda: close(a.tcp_load, [PAYLOAD[0], PAYLOAD[1]], 1e-3),
        "gravity": lambda: close(a.gravity_direction, GRAVITY, 1e-4),
        "sensitivities": lambda: (a.collision_sensitivity, a.teach_sensitivity) == (4, 2),
        "reduced mode": lambda: a.is_reduced_mode and a.is_fence_mode and a.is_collision_rebound,
        "flags": lambda: a.is_approx_motion and a.is_cart_continuous,
        "counter": lambda: a.count == 3,
        "limits": lambda: close(a.tcp_jerk, 2500, 1e-2) and close(a.tcp_acc_limit[1], 30000, 1e-1),
        "joints": lambda: close(a.angles[:6], JOINTS, 1e-2),
        "inputs": lambda: a.cgpio_states[3] == 0b1001_0110_0000_0101 and a.cgpio_states[2] != 256,
    }
    for what, done in settled.items():
        assert wait_until(done, SETTLE), what


@pytest.fixture(scope="module")
def staged(arm: Guarded, sim: Sim) -> Guarded:  # noqa: F811
    _stage(arm, sim)
    return arm


# -- states for one case -----------------------------------------------------------------------

@contextlib.contextmanager
def _servo_error_and_warning(a: Guarded, s: Sim) -> Iterator[None]:
    s.admin({"fault": "servo", "joint": 2, "value": 23})
    s.call(lambda c: c.warn(13))
    assert wait_until(lambda: a.error_code == 12 and a.warn_code == 13 and a.servo_codes[1] == [0, 23], SETTLE)
    try:
        yield
    finally:
        s.call(lambda c: setattr(c.s, "servo_codes", (0,) * 8))
        a.clean_error(), a.clean_warn()  # their codes carry the error and warning flags of the moment
        assert wait_until(lambda: a.error_code == 0 and a.warn_code == 0, SETTLE), (a.error_code, a.warn_code)
        make_ready(a)
        _ok(a.set_servo_angle(angle=JOINTS, speed=60, mvacc=500, wait=True, timeout=10))


@contextlib.contextmanager
def _teach_mode(a: Guarded, s: Sim) -> Iterator[None]:
    make_ready(a, mode=2)
    try:
        yield
    finally:
        make_ready(a)


@contextlib.contextmanager
def _joint_3_disabled(a: Guarded, s: Sim) -> Iterator[None]:
    _ok(a.motion_enable(False, servo_id=3))
    assert wait_until(lambda: a.motor_enable_states[:6] == [1, 1, 0, 1, 1, 1], SETTLE), a.motor_enable_states
    try:
        yield
    finally:
        make_ready(a)


@contextlib.contextmanager
def _simulation_on(a: Guarded, s: Sim) -> Iterator[None]:
    _ok(a.set_simulation_robot(True))
    assert wait_until(lambda: a.is_simulation_robot, SETTLE)
    try:
        yield
    finally:
        _ok(a.set_simulation_robot(False))
        assert wait_until(lambda: not a.is_simulation_robot, SETTLE)
        make_ready(a)


def _back(a: Guarded, s: Sim) -> None:
    """After a case that moved the arm: stop it, the simulator fast again, the arm back at JOINTS."""
    s.set_speed(10.0)
    _ok(a.set_state(4))
    make_ready(a)
    _ok(a.set_servo_angle(angle=JOINTS, speed=60, mvacc=500, wait=True, timeout=10))


@contextlib.contextmanager
def _queue(a: Guarded, s: Sim) -> Iterator[None]:
    """A slow joint move under way (state 1, moving) and two more queued behind it (the simulator's
    cmdnum counts all three), at the simulator's real time for as long as the case takes."""
    make_ready(a)
    s.set_speed(1.0)
    for j1 in (40.0, 50.0, 60.0):
        _ok(a.set_servo_angle(angle=[j1, *JOINTS[1:]], speed=3, mvacc=100, wait=False))
    try:
        assert wait_until(lambda: a.state == 1 and a.cmd_num == 3, SETTLE), (a.state, a.cmd_num)
        yield
    finally:
        _back(a, s)


@contextlib.contextmanager
def _report_current(a: Guarded, s: Sim) -> Iterator[None]:
    _set(a, a.set_report_tau_or_i, 1)
    assert wait_until(lambda: a.is_report_current, SETTLE)
    try:
        yield
    finally:
        _set(a, a.set_report_tau_or_i, 0)
        assert wait_until(lambda: not a.is_report_current, SETTLE)


def _cruising(a: Guarded, target: Callable[[], bool]) -> bool:
    return wait_until(target, 10.0)


@contextlib.contextmanager
def _joint_cruise(a: Guarded, s: Sim) -> Iterator[None]:
    """J1 and J4 at a constant 6 deg/s (a long, slow joint move at its cruising speed)."""
    make_ready(a)
    s.set_speed(1.0)
    _ok(a.set_servo_angle(angle=[JOINTS[0] + 60, *JOINTS[1:3], JOINTS[3] + 60, *JOINTS[4:]], speed=6, mvacc=100,
                          wait=False))
    try:
        assert _cruising(a, lambda: abs(abs(a.realtime_joint_speeds[0]) - 6) < 0.05), a.realtime_joint_speeds
        yield
    finally:
        _back(a, s)


@contextlib.contextmanager
def _line_cruise(a: Guarded, s: Sim) -> Iterator[None]:
    """The TCP at a constant 8 mm/s along a long line."""
    make_ready(a)
    _ok(a.set_position(x=0, y=0, z=-80, roll=0, pitch=0, yaw=0, relative=True, speed=8, mvacc=200, wait=False))
    try:
        assert _cruising(a, lambda: abs(a.realtime_tcp_speed - 8) < 0.05), a.realtime_tcp_speed
        yield
    finally:
        _back(a, s)


SPECIAL: dict[str, Callable[[Guarded, Sim], Any]] = {
    **dict.fromkeys(["error_code", "warn_code", "has_error", "has_warn", "has_err_warn", "servo_codes"],
                    _servo_error_and_warning),
    "mode": _teach_mode, "state": _queue, "cmd_num": _queue, "is_report_current": _report_current,
    "motor_enable_states": _joint_3_disabled, "motor_brake_states": _joint_3_disabled,
    "is_simulation_robot": _simulation_on,
    "realtime_joint_speeds": _joint_cruise, "realtime_tcp_speed": _line_cruise,
}


# -- what each side shows ----------------------------------------------------------------------

def _bits(word: int, n: int) -> list[int]:
    return [(word >> i) & 1 for i in range(n)]


def _cgpio_ours(d: dict[str, Any]) -> list[Any]:
    return [d["module_state"], d["module_error"], d["functional_inputs"], d["inputs"], d["functional_outputs"],
            d["outputs"], d["analog_in_volts"], d["analog_out_volts"], d["input_functions"][:8],
            d["output_functions"][:8]]


def _cgpio_theirs(a: Guarded) -> list[Any]:
    # the SDK's cgpio_states: [module state, module error, DI functional word, DI configurable
    # word (the CI/DI levels), DO functional word, DO configurable word, AI1, AI2, AO1, AO2 (V),
    # CI0-7 functions, CO0-7 functions] (DI/DO0-7 functions only from a 1300-series box)
    s = a.cgpio_states
    return [s[0], s[1], _bits(s[2], 16), _bits(s[3], 16), _bits(s[4], 16), _bits(s[5], 16), s[6:8], s[8:10],
            s[10][:8], s[11][:8]]


def _servo_ours(d: dict[str, Any]) -> list[list[int]]:
    codes = [[0, 0] for _ in range(6)]
    for s in d["servo"]:
        codes[s["joint"] - 1] = [s["status"], s["code"]]
    return codes


def _limits(side: str, *keys: str) -> Callable[[dict[str, Any]], Any]:
    return lambda d: [d["limits"][side][k] for k in keys] if len(keys) > 1 else d["limits"][side][keys[0]]


def _rs(key: str, conv: Callable[[Any], Any] = lambda v: v) -> Callable[[dict[str, Any]], Any]:
    return lambda d: conv(d["reduced_state"][key])


def _deg(v: list[float]) -> list[float]:
    return [math.degrees(x) for x in v]


def _pose_deg(v: list[float]) -> list[float]:
    return list(v[:3]) + _deg(v[3:6])


def _pairs(v: list[Any]) -> list[list[Any]]:
    return [list(v[i:i + 2]) for i in range(0, len(v), 2)]


# the SDK's report_data (its last rich report, angles in degrees as default_is_radian is False):
# field -> the same field of `lite6 report --all-fields` (wire units: rad) in the SDK's units
REPORT_FIELDS: dict[str, Callable[[dict[str, Any]], Any]] = {
    "data_size": lambda d: d["size"], "state": lambda d: d["state"], "mode": lambda d: d["mode"],
    "cmd_num": lambda d: d["cmdnum"], "actual_joint_angle": lambda d: _deg(d["joints"]),
    "actual_tcp_pose": lambda d: _pose_deg(d["pose"]), "estimated_joint_torque": lambda d: d["torques"],
    "motor_brake_status": lambda d: d["brake_bits"], "motor_enable_status": lambda d: d["enable_bits"],
    "error_code": lambda d: d["error_code"], "warn_code": lambda d: d["warn_code"],
    "tcp_offset": lambda d: _pose_deg(d["tcp_offset"]), "tcp_payload": lambda d: d["tcp_load"],
    "collision_sens": lambda d: d["collision_sensitivity"], "teaching_sens": lambda d: d["teach_sensitivity"],
    "gravity_direction": lambda d: d["gravity_direction"], "robot_type": lambda d: d["arm_type"],
    "robot_axis": lambda d: d["axis"], "master_id": lambda d: d["master_id"], "slave_id": lambda d: d["slave_id"],
    "motor_tid": lambda d: d["motor_tid"], "motor_fid": lambda d: d["motor_fid"], "version": lambda d: d["version"],
    "tcp_jerk": lambda d: d["tcp_limits"][0], "tcp_min_acc": lambda d: d["tcp_limits"][1],
    "tcp_max_acc": lambda d: d["tcp_limits"][2], "tcp_min_speed": lambda d: d["tcp_limits"][3],
    "tcp_max_speed": lambda d: d["tcp_limits"][4],
    "joint_jerk": lambda d: math.degrees(d["joint_limits"][0]),
    "joint_min_acc": lambda d: math.degrees(d["joint_limits"][1]),
    "joint_max_acc": lambda d: math.degrees(d["joint_limits"][2]),
    "joint_min_speed": lambda d: math.degrees(d["joint_limits"][3]),
    "joint_max_speed": lambda d: math.degrees(d["joint_limits"][4]),
    "rot_jerk": lambda d: math.degrees(d["rotation_limits"][0]),
    "rot_max_acc": lambda d: math.degrees(d["rotation_limits"][1]),
    "servo_status_codes": lambda d: _pairs(d["servo_codes"]), "tgpio_status_codes": lambda d: d["tool_codes"],
    "temperatures": lambda d: d["temperatures"], "target_tcp_speed": lambda d: d["tcp_speed"],
    "target_joint_speed": lambda d: _deg(d["joint_speeds"]), "counter": lambda d: d["counter"],
    "world_offset": lambda d: _pose_deg(d["world_offset"]),
    "cgpio_reset_enable": lambda d: d["cgpio_reset_on_stop"], "tgpio_reset_enable": lambda d: d["tgpio_reset_on_stop"],
    "is_simulation_robot": lambda d: bool(d["simulation"]), "is_collision_detection": lambda d: bool(d["self_collision"]),
    "collision_tool_type": lambda d: d["collision_tool_type"],
    "collision_tool_params": lambda d: d["collision_tool_params"], "joint_voltages": lambda d: d["voltages"],
    "joint_currents": lambda d: d["currents"], "cgpio_module_status": lambda d: d["cgpio_state"],
    "cgpio_module_error_code": lambda d: d["cgpio_error"],
    "cgpio_digital_input_function_io_status": lambda d: d["di_functional"],
    "cgpio_digital_input_configuration_io_status": lambda d: d["di_configurable"],
    "cgpio_digital_output_function_io_status": lambda d: d["do_functional"],
    "cgpio_digital_output_configuration_io_status": lambda d: d["do_configurable"],
    "cgpio_analog_input_1": lambda d: d["analog_in"][0], "cgpio_analog_input_2": lambda d: d["analog_in"][1],
    "cgpio_analog_output_1": lambda d: d["analog_out"][0], "cgpio_analog_output_2": lambda d: d["analog_out"][1],
    "cgpio_digital_input_io_config_1": lambda d: d["input_functions"],
    "cgpio_digital_output_io_config_1": lambda d: d["output_functions"],
    "cgpio_digital_input_io_config_2": lambda d: d["input_config"],
    "cgpio_digital_output_io_config_2": lambda d: d["output_config"],
    "ft_ext_force": lambda d: d["ft_ext_force"], "ft_raw_force": lambda d: d["ft_raw"],
    "iden_progress": lambda d: d["iden_progress"], "axis_angle": lambda d: _deg(d["orientation_aa"]),
    "config_status": lambda d: d["config_bits"], "is_reduced_mode": lambda d: bool(d["reduced_mode"]),
    "reduced_tcp_boundary": lambda d: [[lo, hi] for hi, lo in _pairs(d["reduced_boundary"])],
    "reduced_tcp_max_speed": lambda d: d["reduced_tcp_speed"],
    "reduced_joint_max_speed": lambda d: math.degrees(d["reduced_joint_speed"]),
    "reduced_joint_limits": lambda d: _pairs(_deg(d["reduced_joint_ranges"])),
    "is_fence_mode": lambda d: bool(d["fence_on"]), "is_collision_rebound": lambda d: bool(d["collision_rebound"]),
    "cgpio_alarm_code": lambda d: d["cgpio_alarm"], "switch_status": lambda d: d["switch_bits"],
    "monitor_device_type": lambda d: d["monitor_type"], "monitor_device_state": lambda d: d["monitor_state"],
    "monitor_device_pos": lambda d: d["monitor_values"][0], "monitor_device_speed": lambda d: d["monitor_values"][1],
    "monitor_device_current": lambda d: d["monitor_values"][2],
}


def _report_ours(d: dict[str, Any]) -> dict[str, Any]:
    return {name: ours(d) for name, ours in REPORT_FIELDS.items()}


def _report_theirs(a: Guarded) -> dict[str, Any]:
    r = a.report_data
    return {name: getattr(r, name) for name in REPORT_FIELDS}


def _after_sn_read(a: Guarded) -> Guarded:
    code, sn = a.get_robot_sn()
    assert code == 0 and sn, (code, sn)
    return a


# `lite6 info` reads what the SDK reads at connect: the version string (axis, device type and the
# version numbers are parsed from it) and the serial numbers, among more
CASES = [Frames(entry, ("info",), lambda c: (c.get_version(), c.get_robot_sn()), match="contains")
         for entry in ("version", "version_number", "axis", "device_type", "sn", "control_box_sn")]

SHOWN = [
    Shown("angles", ("get", "joints"), lambda d: d["joints"], lambda a: a.angles[:6]),
    Shown("position", ("get", "position"), lambda d: d["position"], lambda a: a.position),
    Shown("position_aa", ("get", "position-aa"), lambda d: d["position_aa"], lambda a: a.position_aa),
    Shown("axis", ("info",), lambda d: d["axis"], lambda a: a.axis),
    Shown("device_type", ("info",), lambda d: d["device_type"], lambda a: a.device_type),
    # sn and control_box_sn hold the version string's model fields ("LI1006", "DL1000") until the
    # SDK reads the serial numbers (get_robot_sn, which XArmAPI(check_robot_sn=True) does at connect)
    Shown("sn", ("info",), lambda d: d["arm_sn"], lambda a: _after_sn_read(a).sn),
    Shown("control_box_sn", ("info",), lambda d: d["box_sn"], lambda a: _after_sn_read(a).control_box_sn),
    Shown("version", ("info",), lambda d: d["version"], lambda a: a.version),
    Shown("version_number", ("info",), lambda d: tuple(int(v) for v in d["firmware"].split(".")),
          lambda a: a.version_number),
    Shown("connected", ("ping",), lambda d: d["count"] == len(d["rtt_ms"]) > 0, lambda a: a.connected),
    Shown("cgpio_states", ("gpio", "controller", "get"), _cgpio_ours, _cgpio_theirs, tol=2e-3),
    Shown("collision_sensitivity", ("get", "collision-sensitivity"), lambda d: d["collision_sensitivity"],
          lambda a: a.collision_sensitivity),
    Shown("teach_sensitivity", ("get", "teach-sensitivity"), lambda d: d["teach_sensitivity"],
          lambda a: a.teach_sensitivity),
    Shown("count", ("get", "counter"), lambda d: d["counter"], lambda a: a.count),
    Shown("currents", ("get", "currents"), lambda d: d["currents"], lambda a: a.currents[:6]),
    Shown("joints_torque", ("get", "joint-torques"), lambda d: d["joint_torques"], lambda a: a.joints_torque[:6]),
    Shown("temperatures", ("get", "temperatures"), lambda d: d["temperatures"], lambda a: a.temperatures[:6]),
    Shown("voltages", ("get", "voltages"), lambda d: d["voltages"], lambda a: a.voltages[:6]),
    Shown("gpio_reset_config", ("get", "reset-on-stop"),
          lambda d: [d["reset_on_stop"]["controller_outputs"], d["reset_on_stop"]["tool_outputs"]],
          lambda a: a.gpio_reset_config),
    Shown("gravity_direction", ("get", "gravity"), lambda d: d["gravity"], lambda a: a.gravity_direction, tol=1e-5),
    Shown("is_approx_motion", ("get", "approx-motion"), lambda d: bool(d["approx_motion"]),
          lambda a: a.is_approx_motion),
    Shown("is_cart_continuous", ("get", "cart-continuous"), lambda d: bool(d["cart_continuous"]),
          lambda a: a.is_cart_continuous),
    Shown("is_report_current", ("get", "report-content"), lambda d: bool(d["report_content"]),
          lambda a: a.is_report_current),
    Shown("is_reduced_mode", ("get", "reduced-mode"), lambda d: bool(d["reduced_mode"]), lambda a: a.is_reduced_mode),
    Shown("is_fence_mode", ("get", "reduced-state"), _rs("fence", bool), lambda a: a.is_fence_mode),
    Shown("is_collision_rebound", ("get", "reduced-state"), _rs("collision_rebound", bool),
          lambda a: a.is_collision_rebound),
    Shown("reduced_tcp_boundary", ("get", "reduced-state"), _rs("tcp_boundary"), lambda a: a.reduced_tcp_boundary),
    Shown("reduced_max_tcp_speed", ("get", "reduced-state"), _rs("max_tcp_speed"), lambda a: a.reduced_max_tcp_speed),
    Shown("reduced_max_joint_speed", ("get", "reduced-state"), _rs("max_joint_speed"),
          lambda a: a.reduced_max_joint_speed, tol=0.01),
    Shown("reduced_joint_limits", ("get", "reduced-state"),
          _rs("joint_ranges", lambda r: [r[i:i + 2] for i in range(0, 12, 2)]),
          lambda a: a.reduced_joint_limits[:6], tol=0.01),
    Shown("joint_jerk", ("get", "limits"), _limits("joint", "jerk"), lambda a: a.joint_jerk, tol=1e-2),
    Shown("joint_acc_limit", ("get", "limits"), _limits("joint", "min_acc", "max_acc"), lambda a: a.joint_acc_limit),
    Shown("joint_speed_limit", ("get", "limits"), _limits("joint", "min_speed", "max_speed"),
          lambda a: a.joint_speed_limit),
    Shown("tcp_jerk", ("get", "limits"), _limits("tcp", "jerk"), lambda a: a.tcp_jerk),
    Shown("tcp_acc_limit", ("get", "limits"), _limits("tcp", "min_acc", "max_acc"), lambda a: a.tcp_acc_limit),
    Shown("tcp_speed_limit", ("get", "limits"), _limits("tcp", "min_speed", "max_speed"),
          lambda a: a.tcp_speed_limit),
    Shown("master_id", ("get", "master-slave-ids"), lambda d: d["master_slave_ids"]["master_id"],
          lambda a: a.master_id),
    Shown("slave_id", ("get", "master-slave-ids"), lambda d: d["master_slave_ids"]["slave_id"], lambda a: a.slave_id),
    Shown("self_collision_params", ("get", "self-collision"),
          lambda d: [d["self_collision"]["on"], d["self_collision"]["tool_type"], d["self_collision"]["tool_params"]],
          lambda a: a.self_collision_params),
    Shown("tcp_load", ("get", "tcp-load"), lambda d: [d["tcp_load"]["mass"], d["tcp_load"]["center"]],
          lambda a: a.tcp_load),
    Shown("tcp_offset", ("get", "tcp-offset"), lambda d: d["tcp_offset"], lambda a: a.tcp_offset),
    Shown("world_offset", ("get", "world-offset"), lambda d: d["world_offset"], lambda a: a.world_offset),
    Shown("report_data", ("report", "--all-fields"), _report_ours, _report_theirs),
    # the entries below get a state of their own (SPECIAL)
    Shown("mode", ("mode",), lambda d: d["mode"], lambda a: a.mode),
    Shown("state", ("state",), lambda d: d["state"], lambda a: a.state),
    Shown("cmd_num", ("get", "cmdnum"), lambda d: d["cmdnum"], lambda a: a.cmd_num),
    Shown("motor_enable_states", ("status",), lambda d: [int(b) for b in d["motors"]["enabled"]],
          lambda a: a.motor_enable_states[:6]),
    Shown("motor_brake_states", ("status",), lambda d: [int(b) for b in d["motors"]["brake_released"]],
          lambda a: a.motor_brake_states[:6]),
    Shown("is_simulation_robot", ("get", "simulation"), lambda d: bool(d["simulation"]),
          lambda a: a.is_simulation_robot),
    Shown("realtime_joint_speeds", ("get", "joint-speeds"), lambda d: d["joint_speeds"],
          lambda a: a.realtime_joint_speeds[:6], tol=0.05),
    Shown("realtime_tcp_speed", ("get", "tcp-speed"), lambda d: d["tcp_speed"], lambda a: a.realtime_tcp_speed,
          tol=0.05),
    Shown("error_code", ("errors",), lambda d: d["error_code"], lambda a: a.error_code),
    Shown("warn_code", ("errors",), lambda d: d["warn_code"], lambda a: a.warn_code),
    Shown("has_error", ("errors",), lambda d: d["error_code"] != 0, lambda a: a.has_error),
    Shown("has_warn", ("errors",), lambda d: d["warn_code"] != 0, lambda a: a.has_warn),
    Shown("has_err_warn", ("errors",), lambda d: d["error_code"] != 0 or d["warn_code"] != 0,
          lambda a: a.has_err_warn),
    Shown("servo_codes", ("errors",), _servo_ours, lambda a: a.servo_codes[:6]),
]

OWN_TESTS = {
    "only_check_result": "test_check_only_shows_the_sdks_only_check_result",
    "default_is_radian": "test_radians_is_the_sdks_default_is_radian",
    **dict.fromkeys(["register_cmdnum_changed_callback", "register_count_changed_callback",
                     "register_error_warn_changed_callback", "register_mode_changed_callback",
                     "register_mtable_mtbrake_changed_callback", "register_report_callback",
                     "register_report_location_callback", "register_state_changed_callback",
                     "register_temperature_changed_callback"], "test_log_fields_show_what_the_sdks_callback_gets"),
}


@pytest.mark.parametrize("case", CASES, ids=[f"{c.entry}: {' '.join(c.args)}" for c in CASES])
def test_frames(tmp_path, case):
    check_frames(tmp_path, case)


@pytest.mark.parametrize("case", SHOWN, ids=[f"{c.entry}: {' '.join(c.args)}" for c in SHOWN])
def test_shown(staged: Guarded, sim: Sim, tmp_path, case):  # noqa: F811
    special = SPECIAL.get(case.entry)
    with special(staged, sim) if special else contextlib.nullcontext():
        check_shown(staged, sim.port, tmp_path, case)


def _lite6(sim: Sim, tmp_path, *args: str, code: int = 0) -> str:  # noqa: F811
    result, env = invoke(["-r", f"tcp://127.0.0.1:{sim.port}", *args], private_env(tmp_path))
    assert result.exception is None and result.exit_code == code, (result, env.stderr.getvalue())
    return env.stdout.getvalue()


REACHABLE = [200.0, 40.0, 180.0, 170.0, 5.0, 10.0]
UNREACHABLE = [430.0, 0.0, 420.0, 180.0, 0.0, 0.0]  # within lite6's own range checks, out of the arm's reach


@pytest.mark.parametrize("pose,can", [(REACHABLE, True), (UNREACHABLE, False)], ids=["reachable", "unreachable"])
def test_check_only_shows_the_sdks_only_check_result(staged: Guarded, sim: Sim, tmp_path, pose, can):  # noqa: F811
    # the SDK: set_position(..., only_check_type=1), then the only_check_result property (the check's
    # result byte); lite6: `move line ... --check-only`, its check_result (exit 1 when it cannot)
    make_ready(staged)
    ours = json.loads(_lite6(sim, tmp_path, "--json", "move", "line", *map(str, pose), "--check-only",
                             code=0 if can else 1))
    staged.set_position(*pose, only_check_type=1, wait=False)  # its code: 0, or 1 when it cannot
    theirs = staged.only_check_result
    assert (theirs == 0) == can, theirs
    assert ours["check_result"] == theirs
    assert ours["can_move"] == can


def test_radians_is_the_sdks_default_is_radian(staged: Guarded, sim: Sim, tmp_path):  # noqa: F811
    # XArmAPI(is_radian=...) sets default_is_radian, the unit of every angle it shows; lite6's is
    # degrees unless --radians: the same joints, in each unit, on both sides
    deg = json.loads(_lite6(sim, tmp_path, "--json", "get", "joints"))
    rad = json.loads(_lite6(sim, tmp_path, "--json", "--radians", "get", "joints"))
    assert (deg["units"]["angles"], rad["units"]["angles"]) == ("deg", "rad")
    assert staged.default_is_radian is False
    assert close(deg["joints"], staged.angles[:6], 1e-3)
    inner = staged.sdk._arm
    inner._default_is_radian = True  # what XArmAPI(is_radian=True) sets
    try:
        assert staged.default_is_radian is True
        assert close(rad["joints"], staged.angles[:6], 1e-5)
        assert not close(rad["joints"], deg["joints"], 1e-3)
    finally:
        inner._default_is_radian = False


# -- the report callbacks against `lite6 log --fields` --------------------------------------------

@contextlib.contextmanager
def _counter_up(a: Guarded, s: Sim) -> Iterator[None]:
    before = a.count
    _ok(a.set_counter_increase())
    assert wait_until(lambda: a.count == before + 1, SETTLE)
    yield


@contextlib.contextmanager
def _temperatures_forgotten(a: Guarded, s: Sim) -> Iterator[None]:
    # the simulator's temperatures hold still, so the SDK is made to forget them: its next report
    # differs from what it remembers and the callback fires with the reported temperatures
    a.sdk._arm._temperatures = [0] * 7
    yield


@contextlib.contextmanager
def _as_staged(a: Guarded, s: Sim) -> Iterator[None]:
    yield


def _bits_of(flags: list[Any]) -> int:
    return sum(1 << i for i, f in enumerate(flags[:6]) if f)


# the SDK's own view of what its change callbacks report, to wait until the last message has come
# (they run on the SDK's callback threads, after the property has changed)
SETTLED: dict[str, Callable[[Guarded], Any]] = {
    "register_cmdnum_changed_callback": lambda a: a.cmd_num,
    "register_count_changed_callback": lambda a: a.count,
    "register_error_warn_changed_callback": lambda a: [a.error_code, a.warn_code],
    "register_mode_changed_callback": lambda a: a.mode,
    "register_state_changed_callback": lambda a: a.state,
    "register_mtable_mtbrake_changed_callback": lambda a: [_bits_of(a.motor_enable_states),
                                                           _bits_of(a.motor_brake_states)],
    "register_temperature_changed_callback": lambda a: a.temperatures[:6],
}

# entry: (the state its callback is watched in, the log's fields, the callback's message as
# compared, a row as compared, the register call's keywords)
CALLBACKS: dict[str, tuple[Any, str, Callable[[Any], Any], Callable[[Any], Any], dict[str, Any]]] = {
    "register_cmdnum_changed_callback": (_queue, "cmdnum", lambda m: m["cmdnum"], lambda r: r["cmdnum"], {}),
    "register_count_changed_callback": (_counter_up, "counter", lambda m: m["count"], lambda r: r["counter"], {}),
    "register_error_warn_changed_callback": (_servo_error_and_warning, "errors",
                                             lambda m: [m["error_code"], m["warn_code"]], lambda r: r["errors"], {}),
    "register_mode_changed_callback": (_teach_mode, "state", lambda m: m["mode"], lambda r: r["state"][1], {}),
    "register_state_changed_callback": (_queue, "state", lambda m: m["state"], lambda r: r["state"][0], {}),
    "register_mtable_mtbrake_changed_callback": (_joint_3_disabled, "motors",
                                                 lambda m: [_bits_of(m["mtable"]), _bits_of(m["mtbrake"])],
                                                 lambda r: r["motors"], {}),
    "register_temperature_changed_callback": (_temperatures_forgotten, "temperatures",
                                              lambda m: m["temperatures"][:6], lambda r: r["temperatures"], {}),
    "register_report_location_callback": (_as_staged, "pose,joints", lambda m: [m["cartesian"], m["joints"][:6]],
                                          lambda r: [r["pose"], r["joints"]], {"report_joints": True}),
    "register_report_callback": (_as_staged, "state,cmdnum,joints,pose,errors,motors",
                                 lambda m: [m["state"], m["cmdnum"], m["joints"][:6], m["cartesian"],
                                            [m["error_code"], m["warn_code"]], [_bits_of(m["mtable"]),
                                                                                 _bits_of(m["mtbrake"])]],
                                 lambda r: [r["state"][0], r["cmdnum"], r["joints"], r["pose"], r["errors"],
                                            r["motors"]], {}),
}


@pytest.mark.parametrize("entry", sorted(CALLBACKS))
def test_log_fields_show_what_the_sdks_callback_gets(staged: Guarded, sim: Sim, tmp_path, entry):  # noqa: F811
    # in a state where the callback has something to say, its latest message and each row `lite6
    # log` writes for the following reports show the same values
    stage, fields, theirs, ours, kw = CALLBACKS[entry]
    got: list[Any] = []
    name = entry[len("register_"):]
    assert getattr(staged, entry)(got.append, **kw)
    mark = len(got)
    try:
        with stage(staged, sim):
            settled = SETTLED.get(entry)
            if settled:
                assert wait_until(lambda: len(got) > mark and close(theirs(got[-1]), settled(staged), 1e-6),
                                  SETTLE), (entry, got[mark:])
            else:  # these come with every report: the arm holds still, so the latest is the one to compare
                assert wait_until(lambda: len(got) > mark + 2, SETTLE), entry
            latest = theirs(got[-1])
            out = _lite6(sim, tmp_path, "log", "-", "--format", "jsonl", "--fields", fields, "--duration", "0.3")
            rows = [json.loads(line) for line in out.splitlines()[1:]]
            assert rows
            assert all(close(ours(r), latest, 1e-3) for r in rows), (latest, [ours(r) for r in rows])
            assert close(theirs(got[-1]), latest, 1e-3)  # nothing changed meanwhile
    finally:
        getattr(staged, "release_" + name)(got.append)
