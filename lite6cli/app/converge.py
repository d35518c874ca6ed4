"""A setting made true: read it from the arm, compare, write only what differs (docs/AUTOMATION.md §4).

One implementation for `lite6 set`, `lite6 apply`, the Python API's `Arm.set`/`Arm.apply` and the
Ansible modules: an unchanged setting sends nothing (so an arm is not reset to state 5 by a TCP
offset it already has), `--check` reads and writes nothing, and the value read back is in the
order and the unit `set` takes, so a `lite6 facts` document's `settings` can be applied as it is.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

from ..errors import BadInput, Lite6Error
from ..records import Record
from . import values as A
from .settings import ON_OFF, SETTINGS, Value
from .values import Units

if TYPE_CHECKING:
    from ..client.arm import Arm
    from .env import Environment

# the wire carries float32: a value read back within this of the one asked for is the same
ABS_TOLERANCE = 5e-4
REL_TOLERANCE = 1e-6


class Reading:
    """What the arm answers, read once for every setting compared in one call (one report, one
    reduced-mode read), in the caller's units."""

    def __init__(self, open_arm: Callable[[], Arm], units: Units) -> None:
        self._open = open_arm  # opened on the first read: every value is checked before connecting
        self.units = units
        self._report: Any = None
        self._reduced: dict[str, Any] | None = None

    @property
    def arm(self) -> Arm:
        return self._open()

    def report(self) -> Any:
        if self._report is None:
            from ..protocol.reports import decode_report

            frame = self.arm.report_once("rich")
            if frame is None:
                raise BadInput("no report stream to read the settings from (nothing was sent)")
            self._report = decode_report(frame)
        return self._report

    def reduced(self) -> dict[str, Any]:
        if self._reduced is None:
            self._reduced = dict(self.arm.call("get_reduced_state"))
        return self._reduced

    def pose(self, wire: Sequence[float]) -> list[float]:
        return A.pose_from_wire(self.units, wire)

    def angles(self, wire: Sequence[float]) -> list[float]:
        return [A.angle_from_wire(self.units, v) for v in wire]

    def common_ints(self, param_type: int) -> list[int]:
        from ..protocol import common

        return common.decode_ints(bytes(self.arm.call("get_common_param", {"param_type": param_type})["value"]))


def _mount(r: Reading) -> list[float]:
    from ..protocol.units import gravity_mount

    return r.angles(gravity_mount(r.report().gravity_direction))


def _fp32_common(r: Reading, param_type: int) -> list[float]:
    from ..protocol import common

    raw = bytes(r.arm.call("get_common_param", {"param_type": param_type})["value"])
    return [common.decode_fp32(raw)]


def _history(param_type: int) -> Callable[[Reading], list[float]]:
    return lambda r: [float((r.common_ints(param_type) + [0])[0])]


def _readers() -> dict[str, Callable[[Reading], list[float]]]:
    from ..protocol import common

    return {
        "tcp-offset": lambda r: r.pose(r.report().tcp_offset),
        "world-offset": lambda r: r.pose(r.report().world_offset),
        "tcp-load": lambda r: list(r.report().tcp_load[:4]),
        "gravity": lambda r: list(r.report().gravity_direction),
        "mount": _mount,
        "collision-sensitivity": lambda r: [r.report().collision_sensitivity],
        "teach-sensitivity": lambda r: [r.report().teach_sensitivity],
        "self-collision": lambda r: [r.report().self_collision],
        "simulation": lambda r: [r.report().simulation],
        "reduced-mode": lambda r: [r.arm.call("get_reduced_mode")["on"]],
        "tcp-boundary": lambda r: list(r.reduced()["tcp_boundary"]),
        "reduced-tcp-speed": lambda r: [r.reduced()["max_tcp_speed"]],
        "reduced-joint-speed": lambda r: r.angles([r.reduced()["max_joint_speed"]]),
        "reduced-joint-ranges": lambda r: r.angles(r.reduced()["joint_ranges"][:12]),
        "fence": lambda r: [r.reduced()["fence_on"]],
        "collision-rebound": lambda r: [r.reduced()["collision_rebound_on"]],
        "approx-motion": lambda r: [r.arm.call("get_allow_approx_motion")["on"]],
        "report-currents": lambda r: [r.arm.call("get_report_tau_or_i")["tau_or_i"]],
        "linear-speed-limit-factor": lambda r: _fp32_common(r, common.LINEAR_SPD_LIMIT_FACTOR),
        "cmd-mat-history": _history(common.CMD_MAT_HISTORY),
        "fdb-mat-history": _history(common.FDB_MAT_HISTORY),
    }


def _io_function(inputs: bool) -> Callable[[Reading, Sequence[Value]], list[Any]]:
    """A controller pin's function now, as `set` takes it: [PIN, NAME] for the pin asked about."""
    def read(r: Reading, values: Sequence[Value]) -> list[Any]:
        from .pins import IN_FUNCTIONS, OUT_FUNCTIONS, function_name

        pin = int(float(values[0]))
        codes = r.arm.controller_io()["input_functions" if inputs else "output_functions"]
        return [pin, function_name(IN_FUNCTIONS if inputs else OUT_FUNCTIONS, codes[pin])]

    return read


# settings of one pin among many: read for the pin the values name
PIN_READERS = {"controller-input-function": _io_function(True), "controller-output-function": _io_function(False)}

READABLE = ("tcp-offset", "world-offset", "tcp-load", "gravity", "mount", "collision-sensitivity",
            "teach-sensitivity", "self-collision", "simulation", "reduced-mode", "tcp-boundary",
            "reduced-tcp-speed", "reduced-joint-speed", "reduced-joint-ranges", "fence",
            "collision-rebound", "approx-motion", "report-currents", "linear-speed-limit-factor",
            "cmd-mat-history", "fdb-mat-history")  # the settings lite6 can read back, in facts' order
_READERS: dict[str, Callable[[Reading], list[float]]] = {}


def current(reading: Reading, what: str, values: Sequence[Value] = ()) -> list[Any] | None:
    """The setting's value on the arm now, in `set`'s order and units; None when lite6 cannot read
    it back (not readable, or the controller does not answer that read: it is written then)."""
    if not _READERS:
        _READERS.update(_readers())
    if what in PIN_READERS:
        try:
            return PIN_READERS[what](reading, values)
        except (Lite6Error, KeyError, IndexError, ValueError):
            return None
    if what not in _READERS:
        return None
    try:
        # 4 places: what float32 means at these sizes (2 pi rad on the wire reads -360.00001 deg,
        # which `set` would refuse as outside -360 .. 360), well inside the tolerance below
        return [round(float(x), 4) + 0.0 for x in _READERS[what](reading)]
    except (Lite6Error, KeyError, TypeError):  # an older controller: no such field, register or report
        return None


def _number(v: Any) -> float | None:
    """A typed value (a word, a number, on/off, a YAML boolean) as a number to compare, or None."""
    if isinstance(v, bool):
        return float(v)
    if isinstance(v, str) and v.lower() in ON_OFF:
        return float(ON_OFF[v.lower()])
    try:
        return float(v)
    except (TypeError, ValueError):
        return None


def _equal(typed: Any, found: Any) -> bool:
    a, b = _number(typed), _number(found)
    if a is not None and b is not None:  # float32 on the wire: a small tolerance
        return abs(a - b) <= ABS_TOLERANCE + REL_TOLERANCE * abs(b)
    return str(typed).lower() == str(found).lower()  # a name (an IO function)


def same(before: Sequence[Any], values: Sequence[Value]) -> bool:
    """Whether the typed values are what the arm has."""
    return len(values) == len(before) and all(_equal(a, b) for a, b in zip(values, before))


class Change(Record):
    """One setting compared (and written unless checking): `before` None where it cannot be read."""

    __slots__ = ("what", "values", "register", "params", "before", "changed")

    def __init__(self, what: str, values: list[Value], register: str, params: dict[str, Any],
                 before: list[Any] | None, changed: bool) -> None:
        self.what = what
        self.values = values
        self.register = register
        self.params = params
        self.before = before
        self.changed = changed

    def document(self, check: bool, diff: bool) -> dict[str, Any]:
        return {"set": self.what, "values": list(self.values), "register": self.register,
                "changed": self.changed, **({"check": True} if check else {}),
                **({"before": self.before} if diff or check else {})}


def build(units: Units, what: str, values: Sequence[Value]) -> tuple[str, dict[str, Any]]:
    """The setting's frame, every value checked (BadInput, nothing sent), a did-you-mean for a name."""
    if what not in SETTINGS:
        import difflib

        close = difflib.get_close_matches(what, list(SETTINGS), 1, 0.6)
        raise BadInput(f"no setting {what!r}" + (f" (did you mean {close[0]!r}?)" if close else ""),
                       hint=f"settings: {', '.join(SETTINGS)}")
    return SETTINGS[what].build(units, values)


def compare(reading: Reading | None, units: Units, what: str, values: Sequence[Value], check: bool) -> Change:
    """Build and check the frame, then read the arm (None: a dry run, nothing read) and compare."""
    register, params = build(units, what, values)
    if check and reading is None:
        raise dry_check()
    before = current(reading, what, values) if reading is not None else None
    if check and before is None and reading is not None:
        raise BadInput(f"set {what} --check: lite6 cannot read {what} back to compare (nothing was sent)")
    return Change(what, list(values), register, params, before, before is None or not same(before, values))


def words(values: Sequence[Any]) -> str:
    """Values as `set` takes them, for a person: `0 0 60 0 0 0`, `on`, `8 teach`."""
    return " ".join(("on" if v else "off") if isinstance(v, bool) else f"{v:g}" if isinstance(v, float)
                    else str(v) for v in values)


def dry_check() -> BadInput:
    """--check with --dry-run: one reads the arm, the other connects to nothing."""
    return BadInput("--check reads the arm, which a dry run does not connect to (nothing was sent)",
                    hint="--dry-run shows the frames; --check says what would change")


def write(arm: Arm, change: Change) -> None:
    """Send a changed setting; one that resets the arm (state 5) is made ready again."""
    if not change.changed:
        return
    arm.call(change.register, change.params)
    if SETTINGS[change.what].resets:
        arm.call("set_state", {"state": 0})


def emit_check(env: Environment, what: str, before: Any, after: Any) -> None:
    """`--check` of a command that changes one thing (a mode, a state, an output): say whether it
    would change it, from what was read; nothing is written (docs/AUTOMATION.md §4)."""
    from .output import emit

    if env.dry_run:
        raise dry_check()
    changed = before != after

    def shown(v: Any) -> str:
        return ", ".join(f"{k} {'yes' if x is True else 'no' if x is False else x}" for k, x in v.items()) \
            if isinstance(v, dict) else str(v)

    data = {"check": True, "what": what, "changed": changed, "before": before, "after": after}
    emit(env, data, lambda e, d: e.stdout.write(
        f"{what}: would change from {shown(before)} to {shown(after)}\n" if changed
        else f"{what}: already {shown(after)} (nothing would be sent)\n"))
