"""The settings table behind `lite6 set` and a recipe's `setup:`/`set:`: values -> one register call.

A builder takes the values as typed (numbers, on/off, model names): words from the command line
or values from YAML, checked against the arm's ranges before anything is sent. Settings that change
how the arm moves (TCP offset, sensitivities, gravity, world offset) reset it like the controller
does: state 5, so the caller sets state ready again (`resets`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from ..errors import BadInput
from ..protocol import common
from ..protocol import units as arm_units
from . import values as A
from .values import Units

Value = Any  # a word typed on the command line, or a number, bool or string from YAML
ON_OFF = {"on": 1, "off": 0, "1": 1, "0": 0, "true": 1, "false": 0}
# the SDK's set_collision_tool_model types 0-13 (6 is not one); 21 cylinder and 22 box take sizes
TOOL_MODELS = {"none": 0, "xarm-gripper": 1, "xarm-vacuum": 2, "bio": 3, "robotiq-2f-85": 4,
               "robotiq-2f-140": 5, "lite-gripper": 7, "lite-vacuum": 8, "gripper-g2": 9,
               "pgc-140-50": 10, "rh56dfx-2l": 11, "rh56dfx-2r": 12, "bio-g2": 13}


@dataclass(frozen=True)
class Setting:
    """One `lite6 set` setting: its arguments, help and how to build the frame."""

    metavar: str
    help: str
    build: Callable[[Units, Sequence[Value]], tuple[str, dict[str, Any]]]
    resets: bool = False  # the controller leaves state 5: set ready again
    confirm: str = ""  # what it risks (lower case): `lite6 set` asks or takes --yes; recipes refuse it


def _floats(values: Sequence[Value], n: int, names: Sequence[str]) -> list[float]:
    if len(values) != n:
        raise BadInput(f"expected {n} value(s): {' '.join(names)}")
    out = []
    for name, v in zip(names, values):
        if isinstance(v, bool):  # YAML's on/off where a number belongs
            raise BadInput(f"{name} = {'on' if v else 'off'!r} is not a number")
        try:
            x = float(v)
        except (TypeError, ValueError, OverflowError):
            raise BadInput(f"{name} = {v!r} is not a number") from None
        if not math.isfinite(x):
            raise BadInput(f"{name} = {v!r} is not finite")
        out.append(x)
    return out


def _switch(values: Sequence[Value]) -> int:
    if len(values) == 1 and isinstance(values[0], bool):
        return int(values[0])
    if len(values) != 1 or not isinstance(values[0], str) or values[0].lower() not in ON_OFF:
        raise BadInput("expected on or off")
    return ON_OFF[values[0].lower()]


def _int_in(values: Sequence[Value], name: str, lo: int, hi: int) -> int:
    x = _floats(values, 1, [name])[0]
    if x != int(x) or not lo <= x <= hi:
        raise BadInput(f"{name} = {values[0]} is outside the allowed range {lo} .. {hi}")
    return int(x)


def _in(rng: arm_units.Range, name: str, value: float) -> float:
    return A.check(rng, name, value)


def tcp_offset(units, v):
    x, y, z, r, p, w = _floats(v, 6, A.POSE_NAMES)
    for n, val in zip("XYZ", (x, y, z)):
        _in(arm_units.Range(-500, 500, "mm"), n, val)
    _orientation(units, A.POSE_NAMES[3:], (r, p, w))
    return "set_tcp_offset", {"offset": tuple(arm_units.pose_to_wire((x, y, z, r, p, w), units.radians))}


def tcp_load(units, v):
    mass, cx, cy, cz = _floats(v, 4, ("MASS", "CX", "CY", "CZ"))
    _in(arm_units.Range(0, 1.0, "kg"), "MASS", mass)
    for n, val in zip(("CX", "CY", "CZ"), (cx, cy, cz)):
        _in(arm_units.Range(-300, 300, "mm"), n, val)
    return "set_load_param", {"mass": mass, "center_of_mass": (cx, cy, cz)}


def _deg_rate(units, v, name, rng_deg: arm_units.Range):
    x = _floats(v, 1, [name])[0]
    rng = rng_deg if not units.radians else rng_deg.scaled(arm_units.DEG, rng_deg.unit.replace("deg", "rad"))
    _in(rng, name, x)
    return A.angle_to_wire(units, x)


def boundary(units, v):
    names = ("X_MAX", "X_MIN", "Y_MAX", "Y_MIN", "Z_MAX", "Z_MIN")
    vals = _floats(v, 6, names)
    for i in range(0, 6, 2):
        if vals[i] < vals[i + 1]:
            raise BadInput(f"{names[i]} = {vals[i]:g} is below {names[i + 1]} = {vals[i + 1]:g}")
    for n, val in zip(names, vals):
        _in(arm_units.Range(-1000, 1000, "mm"), n, val)
    # whole mm on the wire (i32), cut toward zero as the SDK's set_reduced_tcp_boundary does
    return "set_limit_xyz", {"limits": tuple(int(x) for x in vals)}


def joint_ranges(units, v):
    names = [f"J{i // 2 + 1}_{'MIN' if i % 2 == 0 else 'MAX'}" for i in range(12)]
    vals = _floats(v, 12, names)
    for i in range(6):
        lo, hi = vals[2 * i], vals[2 * i + 1]
        if lo > hi:
            raise BadInput(f"J{i + 1}: minimum {lo:g} is above maximum {hi:g}")
        limit = arm_units.JOINT_LIMITS_DEG[i] if not units.radians else arm_units.JOINT_LIMITS_RAD[i]
        for name, x in ((names[2 * i], lo), (names[2 * i + 1], hi)):
            _in(limit, name, x)
    wire = [A.angle_to_wire(units, x) for x in vals] + [0.0, 0.0]
    return "set_reduced_jrange", {"ranges": tuple(wire)}


def gravity(units, v):
    g = _floats(v, 3, ("GX", "GY", "GZ"))
    for n, val in zip(("GX", "GY", "GZ"), g):
        _in(arm_units.Range(-1e6, 1e6), n, val)
    big = max(abs(x) for x in g)
    if big > 0:  # scale first: squaring 1e200 overflows to inf, and x / inf is a zero vector
        g = [x / big for x in g]
    n = math.sqrt(sum(x * x for x in g))
    if big < 1e-6 or n < 1e-6:
        raise BadInput("the gravity direction must not be zero")
    return "set_gravity_dir", {"direction": tuple(x / n for x in g)}


def mount(units, v):
    """Mounting by angles: the gravity direction the SDK's set_mount_direction computes."""
    tilt, rotation = _floats(v, 2, ("TILT", "ROTATION"))
    for name, rng, val in (("TILT", arm_units.MOUNT_TILT_DEG, tilt),
                           ("ROTATION", arm_units.MOUNT_ROTATION_DEG, rotation)):
        _in(rng if not units.radians else rng.scaled(arm_units.DEG, "rad"), name, val)
    g = arm_units.mount_gravity(A.angle_to_wire(units, tilt), A.angle_to_wire(units, rotation))
    return "set_gravity_dir", {"direction": g}


OFFSET_MM = arm_units.Range(-1000, 1000, "mm")  # a frame offset farther than this is a typo


def _orientation(units, names, values) -> None:
    rng = arm_units.ORIENTATION_DEG if not units.radians else arm_units.ORIENTATION_DEG.scaled(arm_units.DEG, "rad")
    for n, val in zip(names, values):
        _in(rng, n, val)


def world_offset(units, v):
    vals = _floats(v, 6, A.POSE_NAMES)
    for n, val in zip("XYZ", vals[:3]):
        _in(OFFSET_MM, n, val)
    _orientation(units, A.POSE_NAMES[3:], vals[3:])
    return "set_world_offset", {"offset": tuple(arm_units.pose_to_wire(vals, units.radians))}


def _dimensions(values, names, sizes: int) -> tuple[float, ...]:
    """A tool model's sizes (the first `sizes`, above 0) and offsets, in mm within OFFSET_MM."""
    out = _floats(values, len(names), names)
    for i, (n, val) in enumerate(zip(names, out)):
        _in(OFFSET_MM, n, val)
        if i < sizes and val <= 0:
            raise BadInput(f"{n} = {val:g} must be above 0 mm")
    return tuple(out)


def tool_model(units, v):
    if not v:
        raise BadInput(f"expected a model: {', '.join(TOOL_MODELS)}, cylinder R H X Y Z or box X Y Z OX OY OZ")
    kind = str(v[0]).lower()
    if kind in TOOL_MODELS:
        if len(v) != 1:
            raise BadInput(f"{kind} takes no parameters")
        return "set_collis_tool", {"tool_type": TOOL_MODELS[kind]}
    if kind == "cylinder":
        return "set_collis_tool", {"params": _dimensions(v[1:], ("RADIUS", "HEIGHT", "X", "Y", "Z"), 2),
                                   "tool_type": 21}
    if kind == "box":
        return "set_collis_tool", {"params": _dimensions(v[1:], ("X", "Y", "Z", "OX", "OY", "OZ"), 3),
                                   "tool_type": 22}
    raise BadInput(f"unknown tool model {v[0]!r}")


def _common(param_type: int, *values: int) -> tuple[str, dict[str, Any]]:
    """SET_COMMON_PARAM with integers, as the SDK sends them (docs/PROTOCOL.md §6.12)."""
    return "set_common_param", {"param_type": param_type, "value": common.encode_ints(values)}


# a count or a frequency typed by hand is at most 1e6, as every number on a command line
# (docs/DESIGN.md §3), though the wire takes any i32
CLI_INT_MAX = 1_000_000


def history(param_type: int):
    return lambda units, v: _common(param_type, _int_in(v, "N", 0, CLI_INT_MAX))


# lite6's own bound on the factor (the SDK documents only the default, 1.2): a positive number
# no larger than 10 (docs/DESIGN.md §3)
LINEAR_FACTOR_MAX = 10.0


def linear_speed_limit_factor(units, v):
    """SET_COMMON_PARAM type 1: the servo-mode linear speed limit factor, one fp32 (§6.12)."""
    x = _floats(v, 1, ["F"])[0]
    if not 0 < x <= LINEAR_FACTOR_MAX:
        raise BadInput(f"F = {v[0]} is outside the allowed range (0, {LINEAR_FACTOR_MAX:g}]")
    return "set_common_param", {"param_type": common.LINEAR_SPD_LIMIT_FACTOR, "value": common.encode_fp32(x)}


def device_monitor(units, v):
    """The external device the controller reports through port 30000, and how often (Hz)."""
    names = ", ".join(common.MONITOR_DEVICES)
    if not v or str(v[0]).lower() not in common.MONITOR_DEVICES:
        raise BadInput(f"expected a device: {names}" + (f", not {v[0]!r}" if v else ""))
    device = common.MONITOR_DEVICES[str(v[0]).lower()]
    if device == 0:
        if len(v) > 2:
            raise BadInput("off takes at most a frequency")
        return _common(common.EXTERNAL_DEVICE_MONITOR, 0, _int_in(v[1:], "HZ", 0, CLI_INT_MAX) if v[1:] else 0)
    return _common(common.EXTERNAL_DEVICE_MONITOR, device, _int_in(v[1:], "HZ", 1, CLI_INT_MAX))


def tgpio_monitor(units, v):
    """The tool IO monitoring reported through port 30000: on with a frequency (Hz), or off."""
    on = _switch(v[:1])
    if not on:
        return _common(common.TGPIO_MONITOR, 0, _int_in(v[1:], "HZ", 0, CLI_INT_MAX) if v[1:] else 0)
    return _common(common.TGPIO_MONITOR, 1, _int_in(v[1:], "HZ", 1, CLI_INT_MAX))


DH_FLAGS = {"": 0, "save": 1, "delete": 2, "default": 3, "default delete": 4}  # SET_DH's flag (docs/PROTOCOL.md §6.6)
DH_VALUES = 24  # theta offset, d, alpha, a for each of the six joints (the SDK pads to 28)


def dh(units, v):
    """SET_DH: 24 values in `get dh`'s order (angles in the command's unit), or `default`."""
    words = [str(x).lower() for x in v]
    if words[:1] == ["default"]:
        flag = DH_FLAGS.get(" ".join(words))
        if flag is None:
            raise BadInput("expected `default` or `default delete`")
        return "set_dh", {"dh_params": (0.0,) * 28, "flag": flag}
    flag = 0
    if words[-1:] in (["save"], ["delete"]):
        v, flag = v[:-1], DH_FLAGS[words[-1]]
    names = [f"J{j}_{n}" for j in range(1, 7) for n in ("THETA", "D", "ALPHA", "A")]
    vals = _floats(v, DH_VALUES, names)
    rng = arm_units.ORIENTATION_DEG if not units.radians else arm_units.ORIENTATION_DEG.scaled(arm_units.DEG, "rad")
    wire = []
    for i, (n, x) in enumerate(zip(names, vals)):
        if i % 2 == 0:  # theta offset and alpha: angles
            wire.append(A.angle_to_wire(units, _in(rng, n, x)))
        else:
            wire.append(_in(OFFSET_MM, n, x))
    return "set_dh", {"dh_params": tuple(wire) + (0.0,) * (28 - DH_VALUES), "flag": flag}


def io_function(inputs: bool):
    """A controller pin's function: PIN (0-15) and a name of pins.IN_FUNCTIONS / OUT_FUNCTIONS."""
    from .pins import CONTROLLER_INPUT_PINS, CONTROLLER_PINS, IN_FUNCTIONS, OUT_FUNCTIONS

    table, pins = (IN_FUNCTIONS, CONTROLLER_INPUT_PINS) if inputs else (OUT_FUNCTIONS, CONTROLLER_PINS)

    def build(units, v):
        if len(v) != 2:
            raise BadInput(f"expected PIN FUNCTION; functions: {', '.join(table)}")
        pin = _int_in(v[:1], "PIN", pins[0], pins[-1])
        name = str(v[1]).lower()
        if name not in table:
            import difflib

            close = difflib.get_close_matches(name, list(table), 1, 0.6)
            raise BadInput(f"unknown function {v[1]!r}" + (f" (did you mean {close[0]!r}?)" if close else "")
                           + f"; functions: {', '.join(table)}")
        return ("cgpio_set_in_fun" if inputs else "cgpio_set_out_fun"), {"io": pin, "function": table[name]}

    return build


def _flag(register: str, key: str = "on"):
    return lambda units, v: (register, {key: _switch(v)})


SETTINGS: dict[str, Setting] = {
    "tcp-offset": Setting("X Y Z ROLL PITCH YAW", "tool frame relative to the flange", tcp_offset, True),
    "tcp-load": Setting("MASS CX CY CZ", "payload: kg and centre of mass in mm", tcp_load),
    "collision-sensitivity": Setting("N", "0 (off) to 5", lambda u, v: (
        "set_collis_sens", {"sensitivity": _int_in(v, "N", 0, 5)}), True),
    "teach-sensitivity": Setting("N", "1 to 5", lambda u, v: (
        "set_teach_sens", {"sensitivity": _int_in(v, "N", 1, 5)}), True),
    "tcp-jerk": Setting("MM/S3", "TCP jerk", lambda u, v: (
        "set_tcp_jerk", {"jerk": _in(arm_units.TCP_JERK, "MM/S3", _floats(v, 1, ["MM/S3"])[0])})),
    "tcp-max-acc": Setting("MM/S2", "maximum TCP acceleration", lambda u, v: (
        "set_tcp_maxacc", {"acc": _in(arm_units.TCP_ACC, "MM/S2", _floats(v, 1, ["MM/S2"])[0])})),
    "joint-jerk": Setting("DEG/S3", "joint jerk", lambda u, v: (
        "set_joint_jerk", {"jerk": _deg_rate(u, v, "DEG/S3", arm_units.JOINT_JERK_DEG)})),
    "joint-max-acc": Setting("DEG/S2", "maximum joint acceleration", lambda u, v: (
        "set_joint_maxacc", {"acc": _deg_rate(u, v, "DEG/S2", arm_units.JOINT_ACC_DEG)})),
    "reduced-tcp-speed": Setting("MM/S", "TCP speed cap in reduced mode", lambda u, v: (
        "set_reduced_trsv", {"max_tcp_speed": _in(arm_units.TCP_SPEED, "MM/S", _floats(v, 1, ["MM/S"])[0])})),
    "reduced-joint-speed": Setting("DEG/S", "joint speed cap in reduced mode", lambda u, v: (
        "set_reduced_p2pv", {"max_joint_speed": _deg_rate(u, v, "DEG/S", arm_units.JOINT_SPEED_DEG)})),
    "reduced-mode": Setting("on|off", "reduced mode", _flag("set_reduced_mode")),
    "tcp-boundary": Setting("XMAX XMIN YMAX YMIN ZMAX ZMIN", "reduced-mode / fence box (mm)", boundary),
    "reduced-joint-ranges": Setting("J1MIN J1MAX ... J6MAX", "joint ranges in reduced mode", joint_ranges),
    "fence": Setting("on|off", "safety boundary", _flag("set_fence_on")),
    "collision-rebound": Setting("on|off", "rebound after a collision", _flag("set_collis_reb")),
    "self-collision": Setting("on|off", "self-collision checking", _flag("set_self_collis_check")),
    "approx-motion": Setting("on|off", "approximate motion near singularities", _flag("set_allow_approx_motion")),
    "report-currents": Setting("on|off", "reports carry currents instead of torques",
                               _flag("report_tau_or_i", "tau_or_i")),
    "simulation": Setting("on|off", "plan without moving the arm", _flag("set_simulation_robot")),
    "cartesian-velocity-continuous": Setting("on|off", "continuous Cartesian velocity commands",
                                             _flag("set_cartv_continue")),
    "gravity": Setting("GX GY GZ", "gravity direction in the base frame (mounting)", gravity, True),
    "mount": Setting("TILT ROTATION", "mounting by angles: base tilt and rotation (or --tilt, --rotation)",
                     mount, True),
    "world-offset": Setting("X Y Z ROLL PITCH YAW", "world (user) frame offset", world_offset, True),
    "tool-model": Setting("MODEL [PARAMS]", "end-effector model for self-collision", tool_model),
    "linear-speed-limit-factor": Setting("F", "servo mode's linear speed limit factor (common parameter 1; "
                                         "default 1.2)", linear_speed_limit_factor),
    "cmd-mat-history": Setting("N", "command matrices kept in the history (common parameter 2)",
                               history(common.CMD_MAT_HISTORY)),
    "fdb-mat-history": Setting("N", "feedback matrices kept in the history (common parameter 3)",
                               history(common.FDB_MAT_HISTORY)),
    "external-device-monitor": Setting("DEVICE HZ", "report a gripper's state on port 30000: "
                                       + "|".join(common.MONITOR_DEVICES), device_monitor),
    "tgpio-monitor": Setting("on|off [HZ]", "report the tool IO on port 30000, HZ times a second", tgpio_monitor),
    "controller-input-function": Setting("PIN FUNCTION", "what controller input PIN (0-15) does: "
                                         "general, estop, teach, reduced, ...", io_function(True)),
    "controller-output-function": Setting("PIN FUNCTION", "what controller output PIN (0-15) signals: "
                                          "general, in-motion, has-error, ...", io_function(False)),
    "dh": Setting("J1_THETA J1_D J1_ALPHA J1_A ... J6_A [save|delete] | default [delete]",
                  "the DH parameters (get dh's order): changes the kinematics", dh,
                  confirm="new DH parameters change how the controller computes every pose and move"),
}
