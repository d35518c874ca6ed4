"""Reads that need no Click: the values of `lite6 get` and the summary of `lite6 status`.

The `get` and `status` commands are thin Click wrappers around these; the quick
path (quick.py) calls them directly, so a one-off read does not import Click.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from ..app import values as A
from ..app.env import Environment
from ..app.output import emit, format_value, print_table
from ..protocol import codes, common

TYPE_CHECKING = False  # annotations only: importing typing costs a one-off command ~3 ms
if TYPE_CHECKING:
    from typing import Any


class _NoReport(Exception):
    """A dry run has no report frame to read a value from."""


def _report(env: Environment):
    from ..protocol.reports import decode_report

    frame = env.arm().report_once("rich")
    if frame is None:
        raise _NoReport
    return decode_report(frame)


def _angles(env, values):
    return [round(A.angle_from_wire(env.units, v), 6) for v in values]


def _pose(env, values):
    return [round(v, 6) for v in A.pose_from_wire(env.units, values)]


READERS: dict[str, tuple[str, Callable[[Environment], Any]]] = {
    "position": ("TCP pose (mm, angles)", lambda e: _pose(e, e.arm().pose())),
    "position-aa": ("TCP pose with axis-angle orientation",
                    lambda e: _pose(e, e.arm().call("get_tcp_pose_aa")["pose_aa"])),
    "joints": ("joint angles", lambda e: _angles(e, e.arm().joints())),
    "joint-torques": ("joint torques (N*m)",
                      lambda e: [round(v, 4) for v in e.arm().call("get_joint_tau")["torques"][:6]]),
    "joint-speeds": ("actual joint speeds (per s)", lambda e: _angles(e, _report(e).joint_speeds[:6])),
    "tcp-speed": ("actual TCP speed (mm/s)", lambda e: round(_report(e).tcp_speed, 4)),
    "tcp-offset": ("TCP offset", lambda e: _pose(e, _report(e).tcp_offset)),
    "tcp-load": ("payload: mass (kg), centre of mass (mm)",
                 lambda e: {"mass": round(_report(e).tcp_load[0], 6),
                            "center": [round(v, 6) for v in _report(e).tcp_load[1:]]}),
    "gravity": ("gravity direction in the base frame", lambda e: [round(v, 6) for v in _report(e).gravity_direction]),
    "mount": ("mount tilt and rotation, worked out from the gravity direction", lambda e: _mount(e)),
    "world-offset": ("world (user) frame offset", lambda e: _pose(e, _report(e).world_offset)),
    "collision-sensitivity": ("collision sensitivity (0 off, 1-5)", lambda e: _report(e).collision_sensitivity),
    "teach-sensitivity": ("teach sensitivity (1-5)", lambda e: _report(e).teach_sensitivity),
    "limits": ("TCP and joint jerk/acc/speed limits",
               lambda e: {"tcp": dict(zip(("jerk", "min_acc", "max_acc", "min_speed", "max_speed"),
                                          [round(v, 4) for v in _report(e).tcp_limits])),
                          "joint": dict(zip(("jerk", "min_acc", "max_acc", "min_speed", "max_speed"),
                                            _angles(e, _report(e).joint_limits)))}),
    "reduced-mode": ("reduced mode on (1) or off (0)", lambda e: e.arm().call("get_reduced_mode")["on"]),
    "reduced-state": ("reduced mode, boundary, caps, joint ranges, fence, rebound",
                      lambda e: _reduced(e)),
    "cmdnum": ("commands waiting in the buffer", lambda e: e.arm().call("get_cmdnum")["cmdnum"]),
    "approx-motion": ("approximate motion allowed", lambda e: e.arm().call("get_allow_approx_motion")["on"]),
    "report-content": ("reports carry torques (0) or currents (1)",
                       lambda e: e.arm().call("get_report_tau_or_i")["tau_or_i"]),
    "tcp-rotation-radius": ("TCP rotation radius (mm)",
                            lambda e: e.arm().call("get_tcp_rotation_radius", {"value": 6})["radius"]),
    "temperatures": ("joint temperatures (degC)", lambda e: list(_report(e).temperatures[:6])),
    "voltages": ("joint voltages (V)", lambda e: [v / 100 for v in _report(e).voltages[:6]]),
    "currents": ("joint currents (A)", lambda e: [round(v, 4) for v in _report(e).currents[:6]]),
    "dh": ("DH parameters reported by the controller", lambda e: _dh(e)),
    "movement": ("the executing motion command's register (0x17 joint move, 0x15 line; 0: none)", lambda e: e.arm().call("get_movement")["movement"]),
    "power-version": ("power-board version", lambda e: list(e.arm().call("get_pwr_version")["version"])),
    "harmonic-types": ("each joint's harmonic (reducer) type, servo register 0x081F",
                       lambda e: _harmonic_types(e)),
    "hardware-types": ("hardware types", lambda e: list(e.arm().call("get_hd_types")["types"])),
    "counter": ("the report counter", lambda e: _report(e).counter),
    "joint-states": ("positions, speeds and torques of the joints in one read", lambda e: _joint_states(e)),
    "reset-on-stop": ("outputs reset when the arm stops: controller, tool", lambda e: _reset_on_stop(e)),
    "simulation": ("simulation robot on (1: plans without moving) or off (0)", lambda e: _report(e).simulation),
    "self-collision": ("self-collision check, tool model and its parameters (mm)", lambda e: _self_collision(e)),
    "cart-continuous": ("Cartesian velocity commands continuous (1) or not (0)",
                        lambda e: (_report(e).config_bits or 0) >> 4 & 1),
    "master-slave-ids": ("the arm's master and slave bus ids", lambda e: _ids(e)),
    "linear-speed-limit-factor": ("servo mode's linear speed limit factor (common parameter 1)",
                                  lambda e: round(common.decode_fp32(bytes(e.arm().call(
                                      "get_common_param", {"param_type": common.LINEAR_SPD_LIMIT_FACTOR})["value"])), 4)),
    "cmd-mat-history": ("command matrices kept in the history", lambda e: _ints(e, common.CMD_MAT_HISTORY, 1)[0]),
    "fdb-mat-history": ("feedback matrices kept in the history", lambda e: _ints(e, common.FDB_MAT_HISTORY, 1)[0]),
    "external-device-monitor": ("the gripper reported on port 30000, and how often", lambda e: _device_monitor(e)),
    "tgpio-monitor": ("tool IO reported on port 30000 (1) or not (0), and how often",
                      lambda e: dict(zip(("on", "frequency"), _ints(e, common.TGPIO_MONITOR, 2)))),
    "iden-status": ("an identification in progress (1) or not (0)", lambda e: _info(e, common.IDEN_STATUS)),
    "poe-status": ("PoE valid (1) or not (0)", lambda e: _info(e, common.POE_STATUS)),
    "verification": ("the controller's verification check: 0 verified, else not",
                     lambda e: e.arm().call("check_verify")["result"]),
}


def _ints(env: Environment, param_type: int, n: int) -> list[int]:
    """GET_COMMON_PARAM's integers, u32 big-endian (docs/PROTOCOL.md §6.12); zeros past a short answer."""
    raw = bytes(env.arm().call("get_common_param", {"param_type": param_type})["value"])
    return (common.decode_ints(raw) + [0] * n)[:n]


def _harmonic_types(env: Environment) -> dict[str, int]:
    """SERVO_R16B of register 0x081F joint by joint, as the SDK's get_harmonic_type reads them all."""
    from ..protocol.toolio import HARMONIC_TYPE_ADDR

    arm = env.arm()
    return {f"J{n}": arm.call("servo_r16b", {"axis": n, "addr": HARMONIC_TYPE_ADDR})["value"] for n in range(1, 7)}


def _device_monitor(env: Environment) -> dict[str, Any]:
    device, hz = _ints(env, common.EXTERNAL_DEVICE_MONITOR, 2)
    names = {v: k for k, v in common.MONITOR_DEVICES.items()}
    return {"device": names.get(device, f"type {device}"), "device_type": device, "frequency": hz}


def _info(env: Environment, info_type: int) -> int:
    raw = bytes(env.arm().call("get_common_info", {"info_type": info_type})["value"])
    return raw[0] if raw else 0


def _mount(env: Environment) -> dict[str, Any]:
    """The mounting angles Studio keeps, asked over its HTTP service as the SDK's
    get_mount_direction does (docs/PROTOCOL.md §6.6, §17); the controller itself keeps only the
    gravity vector, shown beside them. Without a Studio service: the angles that give that
    vector (the rotation 0 when untilted), said so."""
    from ..errors import ConnectionFailed
    from ..protocol.units import gravity_mount

    g = _report(env).gravity_direction
    try:
        asked = env.arm().mount_degrees()
    except ConnectionFailed:
        asked = None
    if asked is not None:
        tilt, rotation = (A.angle_from_wire(env.units, math.radians(v)) for v in asked)
        source = "Studio"
    else:
        tilt, rotation = (A.angle_from_wire(env.units, v) for v in gravity_mount(g))
        source = "gravity direction"
    return {"tilt": round(tilt, 4), "rotation": round(rotation, 4),
            "gravity": [round(v, 6) + 0.0 for v in g], "from": source}


def _joint_states(env: Environment) -> dict[str, Any]:
    """GET_JOINT_POS with num 3, as the SDK's get_joint_states: 7 positions, speeds, torques."""
    values = list(env.arm().call("get_joint_pos", {"num": 3}, variant=1)["values"])
    return {"positions": _angles(env, values[0:6]), "speeds": _angles(env, values[7:13]),
            "torques": [round(v, 4) for v in values[14:20]]}


def _reset_on_stop(env: Environment) -> dict[str, Any]:
    rep = _report(env)
    return {"controller_outputs": rep.cgpio_reset_on_stop, "tool_outputs": rep.tgpio_reset_on_stop}


def _self_collision(env: Environment) -> dict[str, Any]:
    rep = _report(env)
    return {"on": rep.self_collision, "tool_type": rep.collision_tool_type,
            "tool_params": [round(v, 4) for v in rep.collision_tool_params or ()]}


def _ids(env: Environment) -> dict[str, Any]:
    rep = _report(env)
    return {"master_id": rep.master_id, "slave_id": rep.slave_id}


DH_COLUMNS = ("theta_offset", "d", "alpha", "a")  # per joint, as get_dh lists them (angles rad on the wire)


def _dh(env: Environment) -> dict[str, Any]:
    """One row per joint, angles in the command's unit (the wire carries radians), lengths mm."""
    values = list(env.arm().call("get_dh")["dh_params"])
    rows = [values[i:i + 4] for i in range(0, len(values), 4)]
    out, places = {}, 6 if env.radians else 4  # fp32 on the wire: -90.000003 deg is -90
    for n, (theta, d, alpha, a) in enumerate(rows, 1):
        if n > 6 and not any((theta, d, alpha, a)):
            continue  # the unused tail of the 28 values
        out[f"J{n}" if n <= 6 else f"row {n}"] = dict(zip(DH_COLUMNS, (
            round(A.angle_from_wire(env.units, theta), places), round(d, 4),
            round(A.angle_from_wire(env.units, alpha), places), round(a, 4))))
    return out


def _reduced(env: Environment) -> dict[str, Any]:
    p = env.arm().call("get_reduced_state")
    out = {"reduced_mode": p["reduced_on"], "tcp_boundary": list(p["tcp_boundary"]),
           "max_tcp_speed": round(p["max_tcp_speed"], 4),
           "max_joint_speed": round(A.angle_from_wire(env.units, p["max_joint_speed"]), 4)}
    if "joint_ranges" in p:
        out["joint_ranges"] = _angles(env, p["joint_ranges"][:12])
        out["fence"] = p["fence_on"]
        out["collision_rebound"] = p["collision_rebound_on"]
    return out


def show_value(env: Environment, what: str) -> None:
    """`lite6 get WHAT`: read the value and print it (a table for a mapping, else one line)."""
    try:
        value = READERS[what][1](env)
    except _NoReport:
        from ..errors import BadInput

        raise BadInput(f"dry run: `get {what}` reads the report stream, "
                       "which a dry run does not connect to: nothing was read") from None
    unit = A.angle_unit(env.units)

    def human(e: Environment, d: dict[str, Any]) -> None:
        v = d[what.replace("-", "_")]
        rows = list(v.values()) if isinstance(v, dict) else []
        if rows and all(isinstance(x, dict) and x.keys() == rows[0].keys() for x in rows):
            # a mapping of records (limits, dh): one row each, its fields as named columns
            header, label = _columns(what, unit, list(rows[0]))
            print_table(e, header, [(label(k), *(format_value(y) for y in x.values())) for k, x in v.items()])
        elif isinstance(v, dict):
            print_table(e, ("field", "value"), [(k, format_value(x) if not isinstance(x, dict) else
                                                 format_value(tuple(x.values()))) for k, x in v.items()])
        else:
            shown = format_value(tuple(round(x, 4) if isinstance(x, float) else x for x in v)) \
                if isinstance(v, list) else format_value(v)
            e.stdout.write(f"{shown}\n")

    units = {"angles": unit, **({"lengths": "mm"} if what in ("limits", "dh") else {})}
    emit(env, {what.replace("-", "_"): value, "units": units}, human)


def show_joints(env: Environment, real: bool = False, joint: int | None = None) -> None:
    """`lite6 get joints [--real] [--joint N]`: the SDK's get_servo_angle(servo_id, is_real). `real`
    asks the measured positions (GET_JOINT_POS with num 1), `joint` shows that joint only (the same
    request: the SDK picks it from the seven it reads)."""
    if joint is None and not real:
        show_value(env, "joints")
        return
    angles = _angles(env, env.arm().joints(real=real))
    units = {"angles": A.angle_unit(env.units)}
    if joint is None:
        emit(env, {"joints": angles, "real": True, "units": units},
             lambda e, d: e.stdout.write(f"{format_value(tuple(round(x, 4) for x in d['joints']))}\n"))
        return
    data = {"joint": joint, "angle": angles[joint - 1], "real": real, "units": units}
    emit(env, data, lambda e, d: e.stdout.write(f"{format_value(round(d['angle'], 4))}\n"))


def _columns(what: str, unit: str, keys: list[str]) -> tuple[tuple[str, ...], Callable[[str], str]]:
    """A table's header (each column with its unit) and its row labels."""
    if what == "limits":  # rows in mm (tcp) or the angle unit (joint), columns per s, s^2, s^3
        per = {"jerk": "/s^3", "min_acc": "/s^2", "max_acc": "/s^2", "min_speed": "/s", "max_speed": "/s"}
        return (("limit", *(f"{k.replace('_', ' ')} {per.get(k, '')}".rstrip() for k in keys)),
                lambda k: f"{k} ({'mm' if k == 'tcp' else unit})")
    if what == "dh":
        units = {"theta_offset": unit, "d": "mm", "alpha": unit, "a": "mm"}
        return ("joint", *(f"{k.replace('_', ' ')} ({units[k]})" for k in keys)), str
    return ("field", *(k.replace("_", " ") for k in keys)), str


def status_data(env: Environment) -> dict[str, Any]:
    """`lite6 status`: state, mode, error and warning with meanings, joints, pose, cmdnum."""
    arm = env.arm()
    st = arm.status()
    return {
        "target": str(arm.target) if arm.target else None,
        "state": st["state"], "state_name": codes.STATES.get(st["state"], codes.STATES[4]).name,
        "mode": st["mode"], "mode_name": codes.MODES[st["mode"]].name if st["mode"] in codes.MODES else "?",
        "error_code": st["error_code"], "error": codes.error(st["error_code"]).meaning,
        "warn_code": st["warn_code"], "warning": codes.warning(st["warn_code"]).meaning,
        "joints": [round(v, 6) for v in A.joints_from_wire(env.units, st["joints"])],
        "pose": [round(v, 6) for v in A.pose_from_wire(env.units, st["pose"])],
        "cmdnum": st["cmdnum"],
        "tcp_offset": _pose(env, st["tcp_offset"]) if st.get("tcp_offset") else None,
        "payload": {"mass": round(st["tcp_load"][0], 6), "center": [round(v, 6) for v in st["tcp_load"][1:4]]}
        if st.get("tcp_load") else None,
        "motors": _motors(st.get("enable_bits"), st.get("brake_bits")),
        "units": {"angles": A.angle_unit(env.units), "lengths": "mm"},
        **({"dry_run": True} if arm.dry_run else {}),
    }


def _motors(enable_bits: int | None, brake_bits: int | None) -> dict[str, list[bool]] | None:
    """Per joint J1-J6: motor enabled, brake released (bit i = joint i+1, 1 = yes: §7.3)."""
    if enable_bits is None or brake_bits is None:
        return None
    return {"enabled": [bool(enable_bits >> i & 1) for i in range(6)],
            "brake_released": [bool(brake_bits >> i & 1) for i in range(6)]}


def _which(flags: list[bool], yes: str, no: str) -> str:
    """"all", "none", or the joints that are (J1, J3) when only some are."""
    if all(flags) or not any(flags):
        return yes if all(flags) else no
    return ", ".join(f"J{i + 1}" for i, f in enumerate(flags) if f)


def render_status(env: Environment, d: dict[str, Any]) -> None:
    unit = d["units"]["angles"]
    err = f"{d['error_code']} ({d['error']})" if d["error_code"] else "none"
    warn = f"{d['warn_code']} ({d['warning']})" if d["warn_code"] else "none"
    rows = [
        ("target", d["target"]),
        ("state", f"{d['state']} {d['state_name']}"),
        ("mode", f"{d['mode']} {d['mode_name']}"),
        ("error", err), ("warning", warn),
        (f"joints ({unit})", format_value(tuple(round(v, 3) for v in d["joints"]))),
        (f"pose (mm, {unit})", format_value(tuple(round(v, 3) for v in d["pose"]))),
        ("commands queued", d["cmdnum"]),
    ]
    if d.get("tcp_offset") is not None:
        rows.append((f"TCP offset (mm, {unit})", format_value(tuple(round(v, 3) for v in d["tcp_offset"]))))
    if d.get("payload") is not None:
        p = d["payload"]
        rows.append(("payload", f"{round(p['mass'], 3):g} kg at {format_value(tuple(round(v, 1) for v in p['center']))} mm"))
    if d.get("motors") is not None:
        rows.append(("motors enabled", _which(d["motors"]["enabled"], "all", "none")))
        rows.append(("brakes released", _which(d["motors"]["brake_released"], "all", "none (all held)")))
    print_table(env, ("field", "value"), rows)
    if d.get("dry_run"):
        env.stdout.write("dry run: nothing was read from an arm; these are placeholder values\n")
    if d["error_code"]:
        env.stderr.write(f"hint: {codes.error(d['error_code']).hint}; then `lite6 recover`\n")
