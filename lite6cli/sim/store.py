"""The simulated arm's persistent state, and its atomic JSON file.

Everything a user can set or observe lives here as plain data, so that the
embedded target can save it at exit and the next command carries on from it.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import MISSING, asdict, dataclass, field, fields
from pathlib import Path
from typing import Any

from .. import paths
from ..protocol.names import name_problem
from ..protocol.units import JOINT_MAX_ACC

ZERO6 = (0.0,) * 6
FIRMWARE = "2.5.5"
ARM_SN = "LI1006SIM00001"
BOX_SN = "DL1000SIM00001"


def serials_for(key: str) -> tuple[str, str]:
    """The arm's and control box's serial numbers of the simulated arm `key` (its name, or
    ":PORT" for an unnamed served one): the default arm keeps the long-standing pair; every
    other arm gets a pair of its own, stable across restarts, so serial checks and leases tell
    simulators apart as they tell arms apart (docs/DESIGN.md §3, Inventory)."""
    if key in ("default", ":502"):
        return ARM_SN, BOX_SN
    import hashlib

    digits = int(hashlib.sha256(key.encode()).hexdigest(), 16) % 10**7
    return f"{ARM_SN[:7]}{digits:07d}", f"{BOX_SN[:7]}{digits:07d}"


@dataclass
class Settings:
    """Everything settable on the controller that persists."""

    tcp_offset: tuple[float, ...] = ZERO6
    tcp_load: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0)  # mass kg, centre of mass mm
    gravity_direction: tuple[float, ...] = (0.0, 0.0, -1.0)
    world_offset: tuple[float, ...] = ZERO6
    collision_sensitivity: int = 3
    teach_sensitivity: int = 3
    tcp_jerk: float = 1000.0
    tcp_maxacc: float = 50000.0
    joint_jerk: float = 500.0
    joint_maxacc: float = JOINT_MAX_ACC
    reduced_mode: int = 0
    reduced_tcp_speed: float = 250.0
    reduced_joint_speed: float = math.pi / 2
    reduced_boundary: tuple[int, ...] = (500, -500, 500, -500, 700, -150)  # x max/min, y, z
    reduced_joint_ranges: tuple[float, ...] = ()  # empty: the joint limits
    fence_on: int = 0
    collision_rebound: int = 0
    self_collision: int = 1
    collision_tool_type: int = 0
    collision_tool_params: tuple[float, ...] = ZERO6
    simulation_robot: int = 0
    allow_approx_motion: int = 0
    cartv_continuous: int = 0
    report_currents: int = 0  # register 70: reports carry currents instead of torques
    tcp_rotation_radius: float = 0.0
    counter: int = 0
    common_params: dict[str, str] = field(default_factory=dict)  # type -> hex of the value
    dh_params: tuple[float, ...] = ()  # SET_DH's 28 values in use; empty: the Lite 6's own


@dataclass
class IOState:
    """Levels and configuration of the tool and controller IO."""

    tool_outputs: int = 0  # bit i = TO i (bit0 TO0, bit1 TO1, bit2..4 for 1305+ boards)
    tool_inputs: int = 0  # bit i = TI i
    tool_analog: tuple[int, ...] = (0, 0)  # raw 0-4095 = 0-3.3 V
    controller_outputs: int = 0  # bit i = CO0-7 (0-7) and DO0-7 (8-15)
    controller_inputs: int = 0  # bit i = CI0-7 (0-7) and DI0-7 (8-15); tests set them
    analog_in: tuple[int, ...] = (0, 0)
    analog_out: tuple[int, ...] = (0, 0)
    input_functions: tuple[int, ...] = (0,) * 16
    output_functions: tuple[int, ...] = (0,) * 16
    cgpio_reset_on_stop: int = 0
    tgpio_reset_on_stop: int = 0
    tool_baud_index: int = 11  # the tool RS-485's rate, an index into modbus_rtu.BAUD_RATES: 2 Mbit/s
    # the Modbus-RTU device on the tool's RS-485 (sim/modbus_device.py, docs/PROTOCOL.md §6.15)
    tool_rtu_timeout: int = 100  # ms, register 123 (read back as common parameter 4)
    tool_tt_timeout: int = 100  # ms, register 240 (common parameter 5)
    # the control box's RS-485 (host 11), nothing attached: its own rate and timeouts
    box_baud_index: int = 11  # an index into modbus_rtu.BAUD_RATES, as the tool's: 2 Mbit/s
    box_rtu_timeout: int = 100  # ms, common parameter 24
    box_tt_timeout: int = 100  # ms, common parameter 25
    modbus_unit: int = 1
    modbus_baud_index: int = 11  # the device's own rate: 2 Mbit/s; another tool rate gets no reply
    modbus_holding: tuple[int, ...] = (0,) * 8
    modbus_input: tuple[int, ...] = (100, 200, 300, 400, 500, 600, 700, 800)
    modbus_coils: tuple[int, ...] = (0,) * 8
    modbus_discrete: tuple[int, ...] = (1, 0, 1, 0, 0, 0, 0, 0)
    object_present: int = 0  # a test sets this: the vacuum gripper then senses a held object
    # the standard Modbus-TCP server's own registers (sim/modbus_tcp.py, docs/MODBUS_TCP.md)
    plc_bits: tuple[int, ...] = (0,) * 256  # coils 256-511
    plc_registers: tuple[int, ...] = (0,) * 256  # holding registers 256-511
    plc_blockly: tuple[int, ...] = (0,) * 16  # holding 48-63: the Blockly projects last asked for
    plc_gcode: tuple[int, ...] = (0,) * 16  # holding 64-79: the G-code files last asked for

    @property
    def gripper(self) -> str:
        """open / closed / stopped: the Lite 6 gripper or vacuum, as TO0/TO1 drive it."""
        from ..protocol.codes import gripper_state

        return gripper_state(self.tool_outputs & 1, (self.tool_outputs >> 1) & 1)


_SAMPLE_LISTS = frozenset({"trajectories", "recording", "last_recording", "loaded_trajectory"})


@dataclass
class SimState:
    """The whole simulated arm: what is saved between invocations."""

    joints: tuple[float, ...] = ZERO6
    mode: int = 0
    state: int = 4  # stopped after power-on
    error_code: int = 0
    warn_code: int = 0
    enabled: int = 0  # bit per joint
    brakes_released: int = 0  # bit per joint (1 = released)
    estop_pressed: int = 0  # the e-stop button stays pressed until released (`sim fault clear`)
    sim_time: float = 0.0
    settings: Settings = field(default_factory=Settings)
    io: IOState = field(default_factory=IOState)
    trajectories: dict[str, list[list[float]]] = field(default_factory=dict)
    # trajectory work in progress: kept here so that record / save / load / play chain across commands
    recording: list[list[float]] | None = None  # joint samples while recording is on
    last_recording: list[list[float]] | None = None
    loaded_trajectory: list[list[float]] | None = None
    traj_status: int = 0
    saved_config: dict[str, Any] | None = None  # SAVE_CONF snapshot of settings
    # each servo's error code (joints 1-8), kept until clean-error like the error it caused
    servo_codes: tuple[int, ...] = (0,) * 8
    # the current error's details (GET_COMMON_INFO type -> hex of its answer), kept until clean-error
    error_info: dict[str, str] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> SimState:
        """Rebuild from saved data, every field checked; unknown keys are ignored, missing ones
        take defaults. StateFileError (a ValueError) names the first bad field."""
        return state_from_json(data)


def state_dir(environ: dict[str, str] | os._Environ | None = None) -> Path:
    return Path(paths.state_dir(os.environ if environ is None else environ, "sim"))


def state_path(name: str = "default", environ=None) -> Path:
    problem = name_problem(name)
    if problem is not None:
        raise ValueError(f"bad simulator name {name!r}: it {problem}")
    return state_dir(environ) / f"{name}.json"


class StateFileError(ValueError):
    """The state file exists but cannot be used; the caller sets it aside and starts a fresh arm."""


# -- validation: every saved field is checked for type and range before the arm is built ----------
# A file that fails any check is set aside whole: a half-trusted arm is worse than a fresh one.
_BIG = 1e9  # a generous bound for lengths, speeds and accelerations (mm, mm/s, rad/s...)
_JOINT_MAX = 2 * math.pi + 0.01  # no Lite 6 joint turns further than ±360°
# name -> (length, or None for any; low, high; int?) for the tuple fields
_TUPLES: dict[str, tuple[int | None, float, float, bool]] = {
    "joints": (6, -_JOINT_MAX, _JOINT_MAX, False),
    "tcp_offset": (6, -_BIG, _BIG, False), "tcp_load": (4, -_BIG, _BIG, False),
    "gravity_direction": (3, -_BIG, _BIG, False), "world_offset": (6, -_BIG, _BIG, False),
    "reduced_boundary": (6, -_BIG, _BIG, True), "reduced_joint_ranges": (None, -_JOINT_MAX, _JOINT_MAX, False),
    "collision_tool_params": (6, -_BIG, _BIG, False), "dh_params": (None, -_BIG, _BIG, False),
    "tool_analog": (2, 0, 4095, True), "analog_in": (2, 0, 4095, True), "analog_out": (2, 0, 4095, True),
    "input_functions": (16, 0, 255, True), "output_functions": (16, 0, 255, True),
    "servo_codes": (8, 0, 255, True),
    "modbus_holding": (8, 0, 0xFFFF, True), "modbus_input": (8, 0, 0xFFFF, True),
    "modbus_coils": (8, 0, 1, True), "modbus_discrete": (8, 0, 1, True),
    "plc_bits": (256, 0, 1, True), "plc_registers": (256, 0, 0xFFFF, True),
    "plc_blockly": (16, 0, 0xFFFF, True), "plc_gcode": (16, 0, 0xFFFF, True),
}
# name -> (low, high) for the int fields; an int field not named here takes 0..2**31-1
_INTS: dict[str, tuple[int, int]] = {
    "mode": (0, 15), "state": (0, 6), "error_code": (0, 255), "warn_code": (0, 255),
    "enabled": (0, 255), "brakes_released": (0, 255), "traj_status": (0, 255),
    "collision_sensitivity": (0, 5), "teach_sensitivity": (0, 5), "reduced_mode": (0, 1),
    "fence_on": (0, 1), "collision_rebound": (0, 1), "self_collision": (0, 1),
    "tool_outputs": (0, 0xFFFF), "tool_inputs": (0, 0xFFFF), "controller_outputs": (0, 0xFFFF),
    "controller_inputs": (0, 0xFFFF), "tool_baud_index": (0, 31), "object_present": (0, 1),
    "tool_rtu_timeout": (0, 0xFFFF), "tool_tt_timeout": (0, 0xFFFF), "modbus_unit": (1, 247),
    "modbus_baud_index": (0, 12), "box_baud_index": (0, 31),
    "box_rtu_timeout": (0, 0x7FFFFFFF), "box_tt_timeout": (0, 0x7FFFFFFF),
    "estop_pressed": (0, 1),
}
# float fields that must be positive (the rest only finite, within ±_BIG; sim_time at least 0)
_POSITIVE = frozenset({"tcp_jerk", "tcp_maxacc", "joint_jerk", "joint_maxacc", "reduced_tcp_speed",
                       "reduced_joint_speed"})


def _number(where: str, v: Any, lo: float, hi: float, integer: bool) -> float | int:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or (integer and not isinstance(v, int)):
        raise StateFileError(f"{where}: {'an integer' if integer else 'a number'} is expected, not {v!r}")
    if not (math.isfinite(v) and lo <= v <= hi):
        raise StateFileError(f"{where}: {v!r} is out of range ({lo:g} to {hi:g})")
    return v


def _samples(where: str, v: Any) -> list[list[float]]:
    if not isinstance(v, list):
        raise StateFileError(f"{where}: a list of joint samples is expected")
    for i, sample in enumerate(v):
        if not (isinstance(sample, list) and len(sample) == 6):
            raise StateFileError(f"{where}[{i}]: six joint angles are expected")
        for q in sample:
            _number(f"{where}[{i}]", q, -_JOINT_MAX, _JOINT_MAX, False)
    return v


def _check(where: str, name: str, default: Any, v: Any) -> Any:
    """`v` as the field `name` (whose default is `default`) takes it, or StateFileError."""
    where = f"{where}{name}"
    if name in _TUPLES:
        length, lo, hi, integer = _TUPLES[name]
        if not isinstance(v, list) or (length is not None and len(v) != length):
            raise StateFileError(f"{where}: a list of {length or 'some'} numbers is expected, not {v!r:.60}")
        if name == "reduced_joint_ranges" and len(v) > 14:  # the register's 7 (low, high) pairs
            raise StateFileError(f"{where}: at most 14 numbers are expected")
        if name == "dh_params" and len(v) not in (0, 28):  # SET_DH's 28 values, or none
            raise StateFileError(f"{where}: 28 numbers (or none) are expected")
        return tuple(_number(where, x, lo, hi, integer) for x in v)
    if name == "trajectories":
        return {str(k): _samples(f"{where}.{k}", s) for k, s in _dict(where, v).items()}
    if name in _SAMPLE_LISTS:
        return None if v is None else _samples(where, v)
    if isinstance(default, int):
        lo, hi = _INTS.get(name, (0, 2**31 - 1))
        return _number(where, v, lo, hi, True)
    if isinstance(default, float):
        lo = 0.0 if name == "sim_time" else (1e-12 if name in _POSITIVE else -_BIG)
        return float(_number(where, v, lo, 1e12 if name == "sim_time" else _BIG, False))
    if name in ("common_params", "error_info"):
        d = _dict(where, v)
        if not all(isinstance(x, str) and all(c in "0123456789abcdef" for c in x) for x in d.values()):
            raise StateFileError(f"{where}: hex strings are expected")
        return {str(k): x for k, x in d.items()}
    if name == "saved_config":
        return None if v is None else _build(Settings, _dict(where, v), f"{where}.")
    raise StateFileError(f"{where}: unexpected field")  # pragma: no cover - every field is listed


def _dict(where: str, v: Any) -> dict:
    if not isinstance(v, dict):
        raise StateFileError(f"{where}: an object is expected, not {v!r:.60}")
    return v


def _build(klass, data: Any, where: str = ""):
    data = _dict(where.rstrip(".") or "the state", data)
    kw: dict[str, Any] = {}
    for f in fields(klass):
        if f.name not in data:
            continue  # missing fields take their defaults (older files)
        v = data[f.name]
        if f.name == "settings":
            kw[f.name] = _build(Settings, v, "settings.")
        elif f.name == "io":
            kw[f.name] = _build(IOState, v, "io.")
        else:
            default = f.default if f.default_factory is MISSING else f.default_factory()
            kw[f.name] = _check(where, f.name, default, v)
    return klass(**kw)


def state_from_json(data: Any) -> SimState:
    """The arm saved as `data`, every field checked (StateFileError names the first bad one)."""
    state = _build(SimState, data)
    if state.saved_config is not None:  # SAVE_CONF keeps a plain dict of settings
        state.saved_config = asdict(state.saved_config)
    return state


def load_state(path: Path) -> SimState | None:
    """The saved state, None if there is none; StateFileError if it is unusable in any way."""
    try:
        text = path.read_text()
    except FileNotFoundError:
        return None
    except (OSError, UnicodeDecodeError) as exc:
        raise StateFileError(f"cannot read {path}: {exc}") from None
    try:
        data = json.loads(text)
    except (ValueError, RecursionError) as exc:
        raise StateFileError(f"{path} is not valid JSON ({exc})") from None
    try:
        return state_from_json(data)
    except StateFileError as exc:
        raise StateFileError(f"{path}: {exc}") from None


def set_aside(path: Path) -> Path:
    """Rename an unusable state file out of the way (NAME.json.bad-TIMESTAMP), keeping it to look at."""
    import time

    aside = path.with_name(f"{path.name}.bad-{time.strftime('%Y%m%d-%H%M%S')}")
    os.replace(path, aside)
    return aside


STALE_TMP_AGE = 60.0  # seconds: an atomic write takes milliseconds; older ones were interrupted


def remove_stale_temporaries(path: Path, age: float = STALE_TMP_AGE) -> list[Path]:
    """Delete temporaries an interrupted save of `path` left behind (paths.write_atomically)."""
    import time

    removed = []
    if not path.parent.is_dir():
        return removed
    cutoff = time.time() - age
    for tmp in path.parent.glob(f".{path.name}.*.tmp"):
        try:
            if tmp.stat().st_mtime < cutoff:
                tmp.unlink()
                removed.append(tmp)
        except FileNotFoundError:
            pass
    return removed


def save_state(state: SimState, path: Path) -> None:
    """Write atomically: a temporary file in the same directory, then rename."""
    paths.write_atomically(path, state_text(state))


def state_text(state: SimState) -> str:
    return json.dumps(state.to_json(), indent=1)


def _samples_json(value: Any) -> str:
    return json.dumps(value, separators=(",", ":"))


class StateWriter:
    """The state as text for the background simulator's frequent saves (sim/daemon.py). The
    sample lists (trajectories, recordings, the loaded one: thousands of rows each) are compared
    by identity and length and serialised once per change, not at every save check: copying,
    comparing and writing them every quarter second held the simulator's loop for most of each
    interval during a recording or a playback, and requests went unanswered for seconds."""

    _TOKEN = "@@lite6-samples:{}@@"

    def __init__(self) -> None:
        self._cache: dict[str, tuple[Any, str]] = {}

    @staticmethod
    def _key(value: Any) -> Any:
        if isinstance(value, dict):
            return tuple((k, id(v), len(v)) for k, v in value.items())
        return None if value is None else (id(value), len(value))

    def signature(self, state: SimState) -> dict[str, Any]:
        """A cheap value that changes whenever the saved text would: the small fields as data,
        each sample list as its identity and length (they are replaced or appended to)."""
        from dataclasses import replace

        small = asdict(replace(state, trajectories={}, recording=None, last_recording=None, loaded_trajectory=None))
        for name in _SAMPLE_LISTS:
            small[name] = ("samples", self._key(getattr(state, name)))
        return small

    def text(self, state: SimState) -> str:
        """What state_text() writes (the same JSON data), the sample lists from the cache."""
        from dataclasses import replace

        small = asdict(replace(state, trajectories={}, recording=None, last_recording=None, loaded_trajectory=None))
        parts = {}
        for name in _SAMPLE_LISTS:
            value = getattr(state, name)
            key = self._key(value)
            cached = self._cache.get(name)
            if cached is None or cached[0] != key:
                cached = (key, _samples_json(value))
                self._cache[name] = cached
            small[name] = self._TOKEN.format(name)
            parts[json.dumps(self._TOKEN.format(name))] = cached[1]
        text = json.dumps(small, indent=1)
        for token, samples in parts.items():
            text = text.replace(token, samples, 1)
        return text
