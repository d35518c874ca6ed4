"""The one environment object every command receives: streams, terminal, options, the arm."""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Mapping

TYPE_CHECKING = False  # annotations only: importing typing costs a one-off command ~3 ms
if TYPE_CHECKING:
    from typing import Any, TextIO

    from ..client.arm import Arm
    from .values import Units

TRUE_WORDS = ("1", "true", "yes", "on")
DEFAULT_TIMEOUT = 3.0


def env_flag(environ: Mapping[str, str], name: str) -> bool:
    return environ.get(name, "").strip().lower() in TRUE_WORDS


class Environment:
    """Streams, terminal facts and global options of one command run.

    `arm_outlives_command`: the connection (and an in-process simulator's clock) goes on after
    the command ends — true in the shell, whose lines share one held arm.

    A plain class rather than a dataclass: `dataclasses` costs a one-off command ~12 ms to import.
    """

    arm_outlives_command = False
    cycle_key: str | None = None  # the shell's key that asks a running recipe to end after its cycle

    def __init__(self, *, stdout: TextIO | None = None, stderr: TextIO | None = None,
                 environ: Mapping[str, str] | None = None, json: bool = False,
                 stdout_isatty: bool = False, stderr_isatty: bool = False, robot: str | None = None,
                 radians: bool = False, timeout: float = DEFAULT_TIMEOUT, trace: bool = False,
                 dry_run: bool = False, verbose: int = 0, _config: dict[str, Any] | None = None,
                 _arm: Arm | None = None):
        self.stdout: TextIO = sys.stdout if stdout is None else stdout
        self.stderr: TextIO = sys.stderr if stderr is None else stderr
        self.environ: Mapping[str, str] = os.environ if environ is None else environ
        self.json = json
        self.stdout_isatty = stdout_isatty
        self.stderr_isatty = stderr_isatty
        self.robot = robot
        self.radians = radians
        self.timeout = timeout
        self.trace = trace
        self.dry_run = dry_run
        self.verbose = verbose
        self._config = _config
        self._arm = _arm
        self.scene_option: str | None = None  # --scene FILE
        self._scene: Any = False  # the loaded kinematics.keepout.Scene (None: none); False: not yet read
        self.typed: Callable[[], str | None] | None = None  # the front end's "which command is this?"
        # the command line's "does it only --check?"; None: no command line (the Python API), whose
        # connections leave the inventory's vars to the script (app/hostvars.py)
        self.checking: Callable[[], bool] | None = None
        self.inventory_option: str | None = None  # -i FILE (app/inventory.py)
        self.feedback_mask = 0  # --feedback TYPES: register 254's mask for this command's connection (app/feedback.py)
        self.wait_lease = 0.0  # --wait-lease SECONDS: wait this long for another mover's lease (app/lease.py)

    @classmethod
    def from_os(cls, argv: list[str] | None = None) -> Environment:
        from .signals import guard_stdout

        env = cls(stdout=guard_stdout())
        env.stdout_isatty = _isatty(env.stdout)
        env.stderr_isatty = _isatty(env.stderr)
        args = sys.argv[1:] if argv is None else argv
        # known before parsing, so that even usage errors come out as JSON
        env.json = env_flag(env.environ, "LITE6_JSON") or "--json" in args
        return env

    def apply_options(self, robot: str | None = None, radians: bool | None = None,
                      timeout: float | None = None, trace: bool = False, dry_run: bool = False,
                      verbose: int = 0, scene: str | None = None) -> None:
        """The global options, each over its LITE6_* variable and the config file.

        (The Click group and the quick path both end here, so they cannot disagree.)
        """
        self.robot = robot
        config = self.config if not dry_run else {}
        self.radians = bool(radians) or env_flag(self.environ, "LITE6_RADIANS") or bool(config.get("radians"))
        self.timeout = timeout or self._timeout(config)
        self._check_sim_speed(config)
        self.trace = trace or env_flag(self.environ, "LITE6_TRACE")
        self.dry_run = dry_run
        self.verbose = verbose
        if scene != self.scene_option:
            self.scene_option, self._scene = scene, False
        if config.get("json"):
            self.json = True

    def use_scene(self, scene: Any) -> None:
        """The scene for the rest of this command (a recipe's own objects added to the cell's)."""
        self._scene = scene

    def scene(self) -> Any:
        """The keep-out scene in force (kinematics.keepout.Scene) or None; read once, on first use,
        so a command that moves nothing never reads it (app/scene.py)."""
        if self._scene is False:
            from ..paths import state_dir
            from . import scene as scenes
            from .inventory import lookup

            host = lookup(self.robot, self.inventory_option, self.environ, self.config)
            own = host.vars.get("lite6_scene") if host is not None else None
            path = scenes.scene_file(self.scene_option, self.environ, self.config, own)
            self._scene = scenes.load(path, cache=state_dir(self.environ, "cache")) if path else None
        return self._scene

    def _timeout(self, config: Mapping[str, Any]) -> float:
        """LITE6_TIMEOUT, else the config file's timeout, else 3 s: a bad value is exit 2, not ignored."""
        from .values import MAX_TIMEOUT, MIN_TIMEOUT, setting_number

        raw = self.environ.get("LITE6_TIMEOUT")
        if raw is not None and raw.strip():
            return setting_number("LITE6_TIMEOUT", raw, MIN_TIMEOUT, MAX_TIMEOUT, "s")
        if "timeout" in config:
            return setting_number("timeout (config file)", config["timeout"], MIN_TIMEOUT, MAX_TIMEOUT, "s")
        return DEFAULT_TIMEOUT

    def _check_sim_speed(self, config: Mapping[str, Any]) -> None:
        """LITE6_SIM_SPEED and the config file's sim_speed, checked before anything connects."""
        from .values import MAX_SIM_SPEED, setting_number

        raw = self.environ.get("LITE6_SIM_SPEED")
        if raw is not None and raw.strip():
            setting_number("LITE6_SIM_SPEED", raw, 0.0, MAX_SIM_SPEED, low_open=True)
        elif "sim_speed" in config:
            setting_number("sim_speed (config file)", config["sim_speed"], 0.0, MAX_SIM_SPEED, low_open=True)

    @property
    def units(self) -> Units:
        """The angle unit of typed values, for the checks in app/values.py."""
        from .values import units_for

        return units_for(self.radians)

    @property
    def color(self) -> bool:
        """Pretty (rich) output: only on a terminal, and never when NO_COLOR is set."""
        return self.stdout_isatty and "NO_COLOR" not in self.environ and not self.json

    @property
    def config(self) -> dict[str, Any]:
        if self._config is None:
            from .config import load_config

            self._config = load_config(self.environ, self.warn)
        return self._config

    def warn(self, message: str) -> None:
        self.info(f"lite6: warning: {message}")

    def info(self, message: str) -> None:
        """Progress and logs: stderr, never stdout. A terminal that has gone (a closed window, a
        dropped ssh: EIO) must not turn into an error on the way to stopping the arm."""
        try:
            self.stderr.write(message + "\n")
        except OSError:
            pass

    def arm(self) -> Arm:
        """The connected arm (opened on first use, closed when the command ends)."""
        if self._arm is None:
            from .connect import open_arm

            self._arm = open_arm(self)
            self.name_command(self._arm)
        return self._arm

    def held_arm(self) -> Arm | None:
        """The arm if this command has opened it, without opening it."""
        return self._arm

    def name_command(self, arm: Arm) -> None:
        """Messages from the arm name the command as typed, not the register behind it."""
        if self.typed is not None:
            arm.command = self.typed()

    def reconnect(self) -> Arm:
        """Drop the connection (it may be dead) and open a fresh one to the same target."""
        old, self._arm = self._arm, None
        if old is not None:
            old.conn.close()
        from .connect import open_arm

        # never starts the default target's simulator again: one stopped meanwhile took its
        # arm's motion with it (SimulatorGone says so), and a new one would not be that arm
        self._arm = open_arm(self, start=False)
        self.name_command(self._arm)
        return self._arm

    def close(self) -> None:
        if self._arm is not None:
            arm, self._arm = self._arm, None
            arm.conn.close()


def _isatty(stream: TextIO) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False
