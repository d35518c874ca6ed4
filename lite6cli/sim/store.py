"""The simulated arm's persistent state, and its atomic JSON file.

Everything a user can set or observe lives here as plain data, so that the
embedded target can save it at exit and the next command carries on from it.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from typing import Any

from .. import paths
from ..protocol.units import JOINT_MAX_ACC

ZERO6 = (0.0,) * 6
FIRMWARE = "2.5.5"
ARM_SN = "LI1006SIM00001"
BOX_SN = "DL1000SIM00001"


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
    tool_baud_index: int = 4  # 115200
    object_present: int = 0  # a test sets this: the vacuum gripper then senses a held object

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

    def to_json(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> SimState:
        """Rebuild from saved data; unknown keys are ignored, missing ones take defaults."""
        def build(klass, d):
            kw = {}
            for f in fields(klass):
                if f.name not in d:
                    continue
                v = d[f.name]
                if f.name == "settings":
                    v = build(Settings, v)
                elif f.name == "io":
                    v = build(IOState, v)
                elif isinstance(v, list) and f.name not in _SAMPLE_LISTS:
                    v = tuple(v)
                kw[f.name] = v
            return klass(**kw)

        return build(cls, data)


def state_dir(environ: dict[str, str] | os._Environ | None = None) -> Path:
    return Path(paths.state_dir(os.environ if environ is None else environ, "sim"))


def state_path(name: str = "default", environ=None) -> Path:
    if not name or "/" in name or name.startswith("."):
        raise ValueError(f"bad simulator name {name!r}")
    return state_dir(environ) / f"{name}.json"


class StateFileError(Exception):
    """The state file exists but cannot be read; the caller starts a fresh arm."""


def load_state(path: Path) -> SimState | None:
    """The saved state, None if there is none; StateFileError if it is corrupt."""
    try:
        text = path.read_text()
    except FileNotFoundError:
        return None
    except OSError as exc:
        raise StateFileError(f"cannot read {path}: {exc}") from None
    try:
        return SimState.from_json(json.loads(text))
    except (ValueError, TypeError, AttributeError) as exc:
        raise StateFileError(f"{path} is corrupt ({exc})") from None


def save_state(state: SimState, path: Path) -> None:
    """Write atomically: a temporary file in the same directory, then rename."""
    paths.write_atomically(path, json.dumps(state.to_json(), indent=1))
