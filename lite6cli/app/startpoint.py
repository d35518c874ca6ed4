"""Where a rehearsal starts: the target's joints and settings, read over the protocol, copied to
the throwaway simulator with the set-requests `lite6 set` sends.

`read` asks the arm only what `lite6 status` and `lite6 get` ask (state, codes, joints, one
rich report, the reduced-mode state, approximate motion): nothing is written to it. `seed`
reads the throwaway the same way and sends a set-request for each setting that differs, so
the rehearsal's controller holds the target's TCP offset, payload, limits, reduced mode and
fence (docs/DESIGN.md §3). Where there is nothing to read (`--dry-run`, no reachable target)
the rehearsal starts from a freshly powered-on arm, and `from_target` says so on stderr.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from ..client.arm import Arm
from ..errors import ConnectionFailed, ControllerError
from ..protocol import codes
from ..protocol.reports import decode_report
from . import values as A
from .env import Environment

Request = tuple[str, dict[str, Any]]  # (register name, wire parameters)


@dataclass
class Start:
    """The arm as read: joints (rad), its state, and per `lite6 set` setting the request that sets
    it to the value read (wire units)."""

    target: str
    joints: tuple[float, ...]
    state: int = 0
    mode: int = -1
    error_code: int = 0
    warn_code: int = 0
    cmdnum: int = 0
    settings: dict[str, Request] = field(default_factory=dict)
    copied: list[str] = field(default_factory=list)  # the settings seed() sent (differing from a fresh arm)
    not_copied: list[str] = field(default_factory=list)  # "name: why" for those the throwaway refused


def _settings(rep, reduced: dict | None, approx: int | None) -> dict[str, Request]:
    """The set-request for each setting that was read; reduced mode last, after its caps."""
    out: dict[str, Request] = {}

    def put(name: str, value: Any, register: str, params: Callable[[Any], dict[str, Any]]) -> None:
        if value is not None:
            out[name] = (register, params(value))

    if rep is not None:
        put("tcp-offset", rep.tcp_offset, "set_tcp_offset", lambda v: {"offset": tuple(v[:6])})
        put("tcp-load", rep.tcp_load, "set_load_param",
            lambda v: {"mass": v[0], "center_of_mass": tuple(v[1:4])})
        put("gravity", rep.gravity_direction, "set_gravity_dir", lambda v: {"direction": tuple(v[:3])})
        put("world-offset", rep.world_offset, "set_world_offset", lambda v: {"offset": tuple(v[:6])})
        put("collision-sensitivity", rep.collision_sensitivity, "set_collis_sens", lambda v: {"sensitivity": v})
        put("teach-sensitivity", rep.teach_sensitivity, "set_teach_sens", lambda v: {"sensitivity": v})
        # the limits: (jerk, min acc, max acc, min speed, max speed); jerk and max acc are settable
        for kind, limits in (("tcp", rep.tcp_limits), ("joint", rep.joint_limits)):
            if limits:
                put(f"{kind}-jerk", limits[0], f"set_{kind}_jerk", lambda v: {"jerk": v})
                put(f"{kind}-max-acc", limits[2], f"set_{kind}_maxacc", lambda v: {"acc": v})
        put("self-collision", rep.self_collision, "set_self_collis_check", lambda v: {"on": v})
    if reduced is not None:
        put("reduced-tcp-speed", reduced.get("max_tcp_speed"), "set_reduced_trsv", lambda v: {"max_tcp_speed": v})
        put("reduced-joint-speed", reduced.get("max_joint_speed"), "set_reduced_p2pv",
            lambda v: {"max_joint_speed": v})
        put("tcp-boundary", reduced.get("tcp_boundary"), "set_limit_xyz",
            lambda v: {"limits": tuple(int(x) for x in v[:6])})
        put("reduced-joint-ranges", reduced.get("joint_ranges"), "set_reduced_jrange",
            lambda v: {"ranges": (tuple(v) + (0.0,) * 14)[:14]})
        put("fence", reduced.get("fence_on"), "set_fence_on", lambda v: {"on": v})
        put("collision-rebound", reduced.get("collision_rebound_on"), "set_collis_reb", lambda v: {"on": v})
    put("approx-motion", approx, "set_allow_approx_motion", lambda v: {"on": v})
    if reduced is not None:
        put("reduced-mode", reduced.get("reduced_on"), "set_reduced_mode", lambda v: {"on": v})
    return out


def _optional(read: Callable[[], dict]) -> dict | None:
    """A read an older controller may refuse: None then (that group is not copied)."""
    try:
        return read()
    except ControllerError:
        return None


def read(arm: Arm, target: str = "") -> Start:
    """The arm's joints, state and settings, with the reads `lite6 status` and `lite6 get` make.

    State and codes come first, with no checks: an error the arm is already in is reported
    (Start.error_code), not raised by the reads after it."""
    state = arm.state()
    err, warn = arm.codes()
    joints = tuple(arm.joints())
    cmdnum = arm.request("get_cmdnum").params["cmdnum"]
    unread = []
    try:
        frame = arm.report_once("rich")
    except ConnectionFailed as exc:  # the report port, not the control port: go on without it
        frame = None
        unread.append(f"tcp-offset, tcp-load, limits, gravity, world-offset, sensitivities (no report: {exc})")
    rep = decode_report(frame) if frame else None
    reduced = _optional(lambda: arm.call("get_reduced_state"))
    approx = _optional(lambda: arm.call("get_allow_approx_motion"))
    return Start(target, joints, state, rep.mode if rep else -1, err, warn, cmdnum,
                 _settings(rep, reduced, approx["on"] if approx else None), not_copied=unread)


def seed(arm: Arm, start: Start) -> None:
    """Give the throwaway arm behind `arm` the settings of `start` (its joints are the
    throwaway's own start, sim/embedded.py `EmbeddedSim.throwaway`): one set-request for each
    setting whose value differs from the throwaway's; start.copied names them."""
    fresh = read(arm).settings
    for name, (register, params) in start.settings.items():
        if fresh.get(name) == (register, params):
            continue
        try:
            arm.call(register, params)
        except ControllerError as exc:  # a value this simulator does not take: keep a fresh arm's
            start.not_copied.append(f"{name}: {exc}")
            continue
        start.copied.append(name)


def from_target(env: Environment, robot: str | None, what: str = "the check") -> Start | None:
    """The target's Start, or None (a fresh arm) where there is nothing to read: a dry run or an
    unreachable target, each said in one line on stderr. An arm in error or moving is said too."""
    if env.dry_run:
        env.info(f"lite6: dry run: {what} starts from a freshly powered-on arm (nothing is read)")
        return None
    if env.robot is None and robot:
        env.robot = robot  # as `lite6 run` picks it: the command line (and LITE6_ROBOT) win
    try:
        arm = env.arm()
        start = read(arm, str(arm.target) if arm.target else str(env.robot or ""))
    except ConnectionFailed as exc:
        env.info(f"lite6: no target to read ({exc}): {what} starts from a freshly powered-on arm")
        return None
    if start.error_code:
        meaning = codes.error(start.error_code).meaning
        env.warn(f"{start.target} is in error {start.error_code} ({meaning}): `lite6 run` refuses to start "
                 f"until `lite6 recover`; {what} rehearses as after it")
    elif start.state == 1 or start.cmdnum:
        env.warn(f"{start.target} is moving: {what} starts from where it is now, not where it stops")
    return start


def say_not_copied(env: Environment, start: Start | None) -> None:
    """A warning for each setting the rehearsal could not take from the target."""
    for note in start.not_copied if start is not None else ():
        env.warn(f"the rehearsal keeps a fresh arm's {note}")


def describe(env: Environment, start: Start | None) -> dict[str, Any]:
    """What the rehearsal started from, for the command's output (angles in the command's unit)."""
    if start is None:
        return {"from": "fresh"}
    out = {"from": "target", "target": start.target,
           "joints": [round(v, 6) for v in A.joints_from_wire(env.units, start.joints)],
           "state": start.state, "mode": start.mode, "error_code": start.error_code,
           "settings_copied": list(start.copied)}
    if start.not_copied:
        out["settings_not_copied"] = list(start.not_copied)
    return out
