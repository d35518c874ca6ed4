"""An inventory host's settings made true when a command connects to it by name (docs/AUTOMATION.md §1).

`lite6_tcp_offset: [X, Y, Z, ROLL, PITCH, YAW]` (mm, degrees) and `lite6_payload: [MASS, CX,
CY, CZ]` (kg, mm; a number alone is the mass, at the centre of mass the arm has) are read from the arm
first and written only where they differ, as `lite6 set tcp-offset` / `set tcp-load` are
(app/converge.py, the one read-compare-write), so a repeat sends nothing. A change is made only by the holder of the arm's lease (app/lease.py,
taken for the write and released) and never while the arm moves or while the command only checks
(`--check`): then it is said on stderr and left. A command that connects by target (`-r
tcp://...`) applies nothing: the vars belong to the inventory's name. The command line's front
ends (the CLI, the shell, a job) apply them; the Python API, and the Ansible modules over it,
do not: a script or a playbook says what it wants itself (`Arm.apply`, `lite6_settings`).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

from ..errors import BadInput
from .settings import SETTINGS
from .values import units_for

TYPE_CHECKING = False
if TYPE_CHECKING:
    from ..client.arm import Arm
    from .env import Environment
    from .inventory import Host

VARS = {"lite6_tcp_offset": ("tcp-offset", 6), "lite6_payload": ("tcp-load", 4)}  # var -> (setting, count)
UNITS = units_for(False)  # an inventory is written in mm and degrees, whatever --radians says


def wanted(host: Host) -> list[tuple[str, str, list[float]]]:
    """(var, setting, values) for each var the host sets, checked: BadInput (exit 2) names a bad one."""
    out = []
    for var, (what, count) in VARS.items():
        raw = host.vars.get(var)
        if raw is None:
            continue
        mass_only = var == "lite6_payload" and isinstance(raw, (int, float)) and not isinstance(raw, bool)
        if mass_only:
            raw = [raw, 0, 0, 0]  # the mass alone: the centre is left as the arm has it (apply)
        if not (isinstance(raw, list) and len(raw) == count
                and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in raw)):
            raise BadInput(f"inventory host {host.name!r}: {var} must be a list of {count} numbers "
                           f"({SETTINGS[what].metavar}), not {raw!r}")
        values = [float(v) for v in raw]
        SETTINGS[what].build(UNITS, values)  # the ranges `set` checks (BadInput, nothing sent)
        out.append((var, what, values[:1] if mass_only else values))
    return out


def apply(env: Environment, arm: Arm, host: Host, vars_: list[tuple[str, str, list[float]]]) -> list[str]:
    """Make the host's vars (`wanted(host)`) true on `arm`, just connected, through the one
    read-compare-write (app/converge.py); the settings written."""
    if env.checking is None:  # not a command line: the Python API (and Ansible's modules) say their own
        return []
    from .converge import Reading, compare, current, write

    reading = Reading(lambda: arm, UNITS)  # one report read for both
    changes = []
    for var, what, values in vars_:
        if len(values) == 1:  # lite6_payload: MASS, at the centre of mass the arm has
            values = values + (current(reading, what) or [0.0] * 4)[1:4]
        change = compare(reading, UNITS, what, values, check=False)
        if change.changed:
            changes.append((var, change))
    if not changes:
        return []
    names = ", ".join(var for var, _ in changes)
    checking = env.checking is not None and env.checking()
    if checking or arm.state() == 1:
        why = "--check writes nothing" if checking else "the arm is moving"
        env.warn(f"{host.name}: the inventory's {names} differ from the arm's; not applied: {why}")
        return []
    from .lease import LeaseHeld, take

    try:
        fd = take(env.environ, host.serial or str(arm.target), 0.0, f"lite6 (the inventory's {names})")
    except LeaseHeld as exc:
        env.warn(f"{host.name}: the inventory's {names} not applied: {exc}")
        return []
    try:
        for var, change in changes:
            write(arm, change)
            env.info(f"lite6: {host.name}: {var} made true: {_shown(change.values)} (was {_shown(change.before)})")
    finally:
        os.close(fd)
    return [change.what for _, change in changes]


def _shown(values: Sequence[Any] | None) -> str:
    return "unknown" if values is None else " ".join(f"{v:g}" for v in (round(x, 4) for x in values))

