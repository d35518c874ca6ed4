"""Settings registers: motion parameters, TCP offset and load, sensitivities, reduced mode,
frames, collision model. Settings that change how the arm moves reset it like STOP."""

from __future__ import annotations

from dataclasses import asdict

from ...protocol.registers import lookup
from ...protocol.units import JOINT_MAX_ACC
from .. import motion
from ..dispatch import Warn, handles
from ..store import Settings


def _reset(ctl) -> None:
    """Configuration changes stop motion, clear the cache and leave state 5 (docs/PROTOCOL.md §5.3)."""
    ctl.stop(5)


def _positive(name: str, value: float) -> float:
    if not value >= 0:
        raise Warn(12, f"{name} must not be negative")
    return float(value)


# registers that store one non-negative limit: register -> (setting, parameter, cap)
_LIMITS = {
    "set_tcp_jerk": ("tcp_jerk", "jerk", None),
    "set_tcp_maxacc": ("tcp_maxacc", "acc", 50000.0),
    "set_joint_jerk": ("joint_jerk", "jerk", None),
    "set_joint_maxacc": ("joint_maxacc", "acc", JOINT_MAX_ACC),
}
_LIMIT_BY_NUMBER = {lookup(name).number: entry for name, entry in _LIMITS.items()}


@handles(*_LIMITS)
def set_limit(ctl, p, call):
    setting, key, cap = _LIMIT_BY_NUMBER[call.register]
    value = _positive(key, p[key])
    setattr(ctl.s.settings, setting, value if cap is None else min(value, cap))


@handles("set_tcp_offset")
def set_tcp_offset(ctl, p, call):
    ctl.s.settings.tcp_offset = tuple(p["offset"])
    _reset(ctl)


@handles("set_load_param")
def set_load_param(ctl, p, call):
    mass = p["mass"]
    if not 0 <= mass <= 1.0:  # the Lite 6 carries at most 1 kg (docs/PROTOCOL.md §10.3 gives 0.6 typical)
        raise Warn(12, "payload mass outside 0-1 kg")
    load = (mass, *p["center_of_mass"])

    def apply(c):
        c.s.settings.tcp_load = load
        c.changed()

    # queued with the motion (the manual's reply is 0x00 and the SDK checks it like a move)
    motion.after_queued_motion(ctl, call, apply)


def _sensitivity(register: str, setting: str, lowest: int) -> None:
    """A sensitivity setter: `lowest`..5, stored, then the arm resets like the controller's."""
    what = setting.replace("_", " ")

    @handles(register)
    def set_sensitivity(ctl, p, call):
        if not lowest <= p["sensitivity"] <= 5:
            raise Warn(12, f"{what} is {lowest}-5")
        setattr(ctl.s.settings, setting, p["sensitivity"])
        _reset(ctl)


_sensitivity("set_collis_sens", "collision_sensitivity", 0)
_sensitivity("set_teach_sens", "teach_sensitivity", 1)


@handles("clean_conf")
def clean_conf(ctl, p, call):
    ctl.s.settings = Settings()
    _reset(ctl)


@handles("save_conf")
def save_conf(ctl, p, call):
    ctl.s.saved_config = asdict(ctl.s.settings)


@handles("set_reduced_trsv")
def set_reduced_trsv(ctl, p, call):
    ctl.s.settings.reduced_tcp_speed = _positive("speed", p["max_tcp_speed"])
    return {"cmd_count": ctl.cmdnum}


@handles("set_reduced_p2pv")
def set_reduced_p2pv(ctl, p, call):
    ctl.s.settings.reduced_joint_speed = _positive("speed", p["max_joint_speed"])
    return {"cmd_count": ctl.cmdnum}


@handles("set_reduced_mode")
def set_reduced_mode(ctl, p, call):
    ctl.s.settings.reduced_mode = 1 if p["on"] else 0
    ctl.changed()


@handles("set_limit_xyz")
def set_limit_xyz(ctl, p, call):
    if any(not -0x8000 <= v <= 0x7FFF for v in p["limits"]):
        # the request carries i32 but get_reduced_state and the rich report carry i16: a box
        # they cannot say would break both (the report stream for every client)
        raise Warn(12, "boundary beyond +-32767 mm")
    xmax, xmin, ymax, ymin, zmax, zmin = p["limits"]
    # the SDK swaps each pair so max >= min; accept either order the same way
    box = (max(xmax, xmin), min(xmax, xmin), max(ymax, ymin), min(ymax, ymin),
           max(zmax, zmin), min(zmax, zmin))
    ctl.s.settings.reduced_boundary = box


@handles("set_reduced_jrange")
def set_reduced_jrange(ctl, p, call):
    r = list(p["ranges"])
    for i in range(7):
        if r[2 * i] > r[2 * i + 1]:
            raise Warn(12, f"J{i + 1} range min above max")
    ctl.s.settings.reduced_joint_ranges = tuple(r)


# registers that store one on/off flag (and change nothing else): register -> setting
_FLAGS = {
    "set_collis_reb": "collision_rebound",
    "set_allow_approx_motion": "allow_approx_motion",
    "set_self_collis_check": "self_collision",
    "set_simulation_robot": "simulation_robot",
    "set_cartv_continue": "cartv_continuous",
}
_FLAG_BY_NUMBER = {lookup(name).number: setting for name, setting in _FLAGS.items()}


@handles(*_FLAGS)
def set_flag(ctl, p, call):
    setattr(ctl.s.settings, _FLAG_BY_NUMBER[call.register], 1 if p["on"] else 0)


@handles("set_fence_on")
def set_fence_on(ctl, p, call):
    ctl.s.settings.fence_on = 1 if p["on"] else 0
    ctl.changed()


@handles("report_tau_or_i")
def report_tau_or_i(ctl, p, call):
    ctl.s.settings.report_currents = 1 if p["tau_or_i"] else 0


@handles("set_gravity_dir")
def set_gravity_dir(ctl, p, call):
    g = tuple(p["direction"])
    if sum(x * x for x in g) < 1e-6:
        raise Warn(12, "gravity direction must not be zero")
    ctl.s.settings.gravity_direction = g
    _reset(ctl)


@handles("set_world_offset")
def set_world_offset(ctl, p, call):
    ctl.s.settings.world_offset = tuple(p["offset"])
    _reset(ctl)


@handles("cnter_reset")
def cnter_reset(ctl, p, call):
    motion.after_queued_motion(ctl, call, lambda c: setattr(c.s.settings, "counter", 0))


@handles("cnter_plus")
def cnter_plus(ctl, p, call):
    def plus(c):
        c.s.settings.counter += 1

    motion.after_queued_motion(ctl, call, plus)


@handles("set_collis_tool")
def set_collis_tool(ctl, p, call):
    params = tuple(p.get("params", ()))
    ctl.s.settings.collision_tool_type = p["tool_type"]
    ctl.s.settings.collision_tool_params = (params + (0.0,) * 6)[:6]


