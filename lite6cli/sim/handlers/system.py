"""System registers (1-10), calibration (111-114) and the ones that need hardware the simulator does not have."""

from __future__ import annotations

from ...protocol import common, errorinfo, modbus_rtu, toolio
from ..dispatch import Warn, handles
from ..motion import TICK
from ..store import ARM_SN, BOX_SN, FIRMWARE


@handles("get_version")
def get_version(ctl, p, call):
    # axis 6, device type 9 = Lite 6, model prefixes of the serial numbers, firmware (feedback
    # frames need >= 2.0.102). Full serials would fill all 40 bytes and leave no NUL, and the SDK
    # cuts at find('\0') (-1: drops the last character, "v2.5." fails its version regex).
    return {"version": f"6,9,{ARM_SN[:6]},{BOX_SN[:6]},v{FIRMWARE}"}


@handles("get_robot_sn")
def get_robot_sn(ctl, p, call):
    arm_sn, box_sn = ctl.serials
    return {"sn": f"{arm_sn}\x00{box_sn}"}


@handles("check_verify")
def check_verify(ctl, p, call):
    return {"result": 0}  # no licence check on a simulator: always verified


@handles("reload_dynamics")
def reload_dynamics(ctl, p, call):
    ctl.stop(4)  # the manual's reply carries 0x10: the arm is stopped afterwards


@handles("get_report_tau_or_i")
def get_report_tau_or_i(ctl, p, call):
    return {"tau_or_i": ctl.s.settings.report_currents}


@handles("get_tcp_rotation_radius")
def get_tcp_rotation_radius(ctl, p, call):
    return {"radius": ctl.s.settings.tcp_rotation_radius}


@handles("get_allow_approx_motion")
def get_allow_approx_motion(ctl, p, call):
    return {"on": ctl.s.settings.allow_approx_motion}


@handles("system_control")
def system_control(ctl, p, call):
    if p["value"] not in (1, 2):
        raise Warn(12, "system control takes 1 (shutdown) or 2 (reboot)")
    # a simulator neither shuts down nor reboots; it behaves like a fresh boot: stopped, disabled
    ctl.stop(4)
    ctl.s.enabled = 0
    return {"cmd_count": 0}


@handles("servo_w16b", "servo_w32b", "servo_zero")
def servo_write(ctl, p, call):
    # servo-board registers are not modelled: writes are accepted and ignored
    return None


SERVO_VERSION = dict(zip(toolio.VERSION_ADDRS, (2, 3, 0)))  # every simulated joint's servo: 2.3.0
# the harmonic type the simulated joints answer (0x081F): a stand-in, not a value read on a Lite 6
SERVO_WORDS = {**SERVO_VERSION, toolio.HARMONIC_TYPE_ADDR: 1}


@handles("servo_r16b", "servo_r32b", "servo_error")
def servo_read(ctl, p, call):
    axis = p["axis"]
    code = ctl.s.servo_codes[axis - 1] if 1 <= axis <= len(ctl.s.servo_codes) else 0
    if call.register == 102 and 1 <= axis <= 6:
        return {"value": SERVO_WORDS.get(p["addr"], 0)}
    return {"value": code if call.register == 107 else 0}


@handles("servo_dbmsg")
def servo_dbmsg(ctl, p, call):
    pairs = []
    for code in ctl.s.servo_codes[:8]:
        pairs += [0, code]
    return {"status_code_pairs": tuple(pairs)}


def _poses(values, n: int) -> list:
    return [values[i:i + 6] for i in range(0, 6 * n, 6)]


# register -> (request field, response field, what to compute from the request), docs/PROTOCOL.md §6.16
CALIBRATIONS = {
    "cali_tcp_pose": ("four_poses", "tcp_xyz", lambda cal, v, p: cal.tcp_position(_poses(v, 4))[0]),
    "cali_tcp_orient": ("rpy_be_rpy_bt", "rpy", lambda cal, v, p: cal.tcp_orientation(v[:3], v[3:])),
    "cali_wrld_orient": ("three_poses", "rpy",
                         lambda cal, v, p: cal.user_orientation(_poses(v, 3), trust_y=p["trust_ind"] == 1)),
    "cali_wrld_pose": ("rpy_ub_pos_b_uorg", "xyz", lambda cal, v, p: cal.user_position(v[:3], v[3:])),
}


@handles(*CALIBRATIONS)
def calibration(ctl, p, call):
    # poses that do not determine the answer get warning 12 (parameter error) and zeros
    from ...kinematics import calibration as cal
    from ...protocol.registers import lookup

    source, answer, compute = CALIBRATIONS[lookup(call.register).name]
    if "mode" in p and (p["mode"] != 0 or p["trust_ind"] not in (0, 1)):
        raise Warn(12, "mode 0 (x+ then y+) with trust_ind 0 (x) or 1 (y) only")
    try:
        return {answer: tuple(compute(cal, p[source], p))}
    except cal.CalibrationError as exc:
        raise Warn(12, str(exc)) from None


@handles("iden_fric")
def iden_fric(ctl, p, call):
    return {"result": 0.0}  # identification "succeeds" at once: there is no friction to measure


@handles("get_dh")
def get_dh(ctl, p, call):
    from ... import kinematics as kin

    if ctl.s.settings.dh_params:  # what SET_DH gave; the motion keeps the Lite 6's own geometry
        return {"dh_params": ctl.s.settings.dh_params}
    rows = []
    for alpha, a, d, theta in kin.DH_MODIFIED:
        rows += [theta, d, alpha, a]
    rows += [0.0] * (28 - len(rows))
    return {"dh_params": tuple(rows)}


@handles("set_dh")
def set_dh(ctl, p, call):
    # flags 0-2 use the values given, 3-4 the arm's own (docs/PROTOCOL.md §6.6); the simulated
    # kinematics stay the Lite 6's: `get dh` reads the values back, moves do not follow them
    flag = p["flag"]
    if flag not in range(5):
        raise Warn(12, f"SET_DH flag {flag} is not 0-4")
    ctl.s.settings.dh_params = tuple(float(v) for v in p["dh_params"]) if flag <= 2 else ()
    ctl.changed()
    return {"result": 0}


# the motion registers GET_MOVEMENT names while one executes (docs/PROTOCOL.md §6.6)
_MOTION_REGISTERS = frozenset({21, 22, 23, 24, 25, 27, 28, 92})


@handles("get_movement")
def get_movement(ctl, p, call):
    # the register of the command being executed: 0x17 during a joint move, 0x15 during a line
    task = ctl.current
    register = getattr(task, "register", 0) if ctl.s.state == 1 else 0
    return {"movement": register if register in _MOTION_REGISTERS else 0}


@handles("set_timer", "cancel_timer")
def timers(ctl, p, call):
    return None  # timed function calls are accepted and never fire (SDK only)


@handles("get_pwr_version")
def get_pwr_version(ctl, p, call):
    return {"version": (1, 0, 0, 1, 0, 0)}


@handles("get_hd_types")
def get_hd_types(ctl, p, call):
    return {"types": (0, 0)}


@handles("ftsensor_get_data_old", "ftsensor_get_data")
def ft_data(ctl, p, call):
    return {"data": (0.0,) * 6}  # no force-torque sensor on this arm: zero forces


@handles("ftsensor_enable", "ftsensor_set_mode", "ftsensor_set_load_offset", "ftsensor_set_zero",
         "admittance_config", "force_ctrl_pid", "force_ctrl_config", "admittance_ctrl_mkb",
         "admittance_ctrl_config", "set_servot")
def ft_settings(ctl, p, call):
    return None  # accepted, no sensor to configure


@handles("ftsensor_get_mode")
def ft_mode(ctl, p, call):
    return {"app_code": 0}


@handles("ftsensor_get_config")
def ft_config(ctl, p, call):
    return {"config": bytes(280)}


@handles("iden_load")
def iden_load(ctl, p, call):
    mass, cx, cy, cz = ctl.s.settings.tcp_load
    if p["type"] == 0:
        return {"result": (mass, cx, cy, cz) + (0.0,) * 6}
    return {"result": (mass, cx, cy, cz)}  # the model knows the payload it was given


@handles("get_traj_speeding")
def get_traj_speeding(ctl, p, call):
    """Would the loaded trajectory, played `rate` times faster, overspeed a joint? value1: 0 no,
    -1 yes (value2 the joint, speed its speed then, rad/s), 1 nothing loaded, 2 a bad rate."""
    from ... import kinematics as kin
    from .. import motion

    samples = ctl.loaded_trajectory
    if not samples:
        return {"value1": 1, "value2": 0, "speed": 0.0}
    if p["rate"] not in common.TRAJ_SPEEDING_RATES:
        return {"value1": 2, "value2": 0, "speed": 0.0}
    peak = [0.0] * 6
    for a, b in zip(samples, samples[1:]):
        for j in range(6):
            peak[j] = max(peak[j], abs(b[j] - a[j]) / motion.TICK * p["rate"])
    joint = max(range(6), key=lambda j: peak[j])
    if peak[joint] > kin.MAX_JOINT_SPEED:
        return {"value1": -1, "value2": joint + 1, "speed": peak[joint]}
    return {"value1": 0, "value2": 0, "speed": 0.0}


@handles("get_max_joint_velocity")
def get_max_joint_velocity(ctl, p, call):
    return {"max_joint_velocity": ctl.max_joint_speed()}


BOX_TIMEOUTS = {modbus_rtu.BOX_TIMEOUT_PARAM["rtu"]: "box_rtu_timeout",
                modbus_rtu.BOX_TIMEOUT_PARAM["transparent"]: "box_tt_timeout"}


@handles("set_common_param")
def set_common_param(ctl, p, call):
    kind, value = p["param_type"], bytes(p["value"])
    if kind in BOX_TIMEOUTS:  # the control box's RS-485 timeouts (ms), kept with its bus
        if len(value) < 4 or not 0 <= (ms := int.from_bytes(value[:4], "little", signed=True)) <= 0x7FFFFFFF:
            raise Warn(12, "an RS-485 timeout is a non-negative i32 of milliseconds")
        setattr(ctl.s.io, BOX_TIMEOUTS[kind], ms)
        return
    ctl.s.settings.common_params[str(kind)] = value.hex()


@handles("get_common_param")
def get_common_param(ctl, p, call):
    timeouts = {modbus_rtu.TIMEOUT_PARAM["rtu"]: ctl.s.io.tool_rtu_timeout,
                modbus_rtu.TIMEOUT_PARAM["transparent"]: ctl.s.io.tool_tt_timeout,
                **{k: getattr(ctl.s.io, name) for k, name in BOX_TIMEOUTS.items()}}
    kind = p["param_type"]
    if kind in timeouts:  # the RS-485 timeouts: the tool's, set by 123 / 240; the control box's (24 / 25)
        return {"value": timeouts[kind].to_bytes(4, "big")}
    stored = ctl.s.settings.common_params.get(str(kind))
    raw = bytes.fromhex(stored) if stored else COMMON_DEFAULTS.get(kind, bytes(4))
    return {"value": common.answer(kind, raw)}


# what an unset common parameter holds: the Modbus-RTU settings the SDK defaults to (slave 1, one
# stop bit, parity 0) at the rate the simulated bus starts at; the monitors off; the linear speed
# limit factor at the controller's default, 1.2; zeros otherwise
COMMON_DEFAULTS = {common.LINEAR_SPD_LIMIT_FACTOR: common.encode_fp32(common.LINEAR_SPD_LIMIT_FACTOR_DEFAULT),
                   common.MODBUS_RTU: bytes((1, modbus_rtu.BAUD_RATES.index(2000000), 1, 0)),
                   common.EXTERNAL_DEVICE_MONITOR: bytes(8), common.TGPIO_MONITOR: bytes(8)}


@handles("get_common_info")
def get_common_info(ctl, p, call):
    # PoE: the simulator has no PoE supply (0); identification finishes at once, so it is never
    # in progress (0); else the current error's details when it has them (docs/PROTOCOL.md §6.12)
    if p["info_type"] in (common.POE_STATUS, common.IDEN_STATUS):
        return {"value": bytes(1)}
    if p["info_type"] == common.RECORD_SECONDS:
        # one joint sample per control tick while recording; the last recording's length after it
        samples = ctl.recording if ctl.recording is not None else ctl.last_recording
        return {"value": common.encode_record_seconds(len(samples or ()) * TICK)}
    stored = ctl.s.error_info.get(str(p["info_type"]))
    return {"value": bytes.fromhex(stored) if stored else bytes(errorinfo.size(p["info_type"]))}


@handles("feedback_check")
def feedback_check(ctl, p, call):
    from ..motion import CallTask

    # answered through a feedback frame once everything queued before it is done
    ctl.enqueue(CallTask(lambda c: None, call.register, call.origin))


@handles("set_feedback_type")
def set_feedback_type(ctl, p, call):
    call.session.feedback_mask = p["mask"]
