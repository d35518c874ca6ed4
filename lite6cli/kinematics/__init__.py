"""Lite 6 kinematics: rotation algebra, the arm's FK/IK and limits, motion profiles, circle geometry.

Five modules, one job each (docs/KINEMATICS.md):

- :mod:`.rotations`: roll/pitch/yaw, rotation vectors, quaternions, poses <-> 4x4 transforms;
- :mod:`.arm`: DH geometry, joint and speed limits, forward and closed-form inverse kinematics;
- :mod:`.profiles`: trapezoids, synchronised joint moves, straight Cartesian lines;
- :mod:`.geometry`: the circle through three points (plain math, no numpy);
- :mod:`.batch`: arm's FK and IK over a whole stretch of ticks at once (the simulator's
  rehearsals; not re-exported here).

Every public name is re-exported here (``kin.fk``, ``from lite6cli.kinematics import ik``), but
loaded on first use: ``import lite6cli.kinematics.geometry`` runs this file first, and the client
needs that import without numpy (``lite6 move arc``).
"""

from __future__ import annotations

import importlib

# each public name, by the module that defines it
_HOMES: dict[str, tuple[str, ...]] = {
    "rotations": ("axis_angle_to_matrix", "axis_angle_to_rpy", "matrix_to_axis_angle", "matrix_to_pose",
                  "matrix_to_quat", "matrix_to_rpy", "pose_to_matrix", "quat_slerp", "quat_to_matrix",
                  "rotation_angle", "rpy_to_axis_angle", "rpy_to_matrix"),
    "arm": ("A2", "A3", "D1", "D4", "D6", "DH_MODIFIED", "JOINT_LIMITS", "L2", "L3", "MAX_JOINT_ACC",
            "MAX_JOINT_SPEED", "MAX_TCP_ACC", "MAX_TCP_SPEED", "PHI", "fk", "fk_matrix", "ik", "ik_all",
            "ik_matrix", "joint_step_ok", "link_frames", "within_limits", "wrap_to_limits"),
    "profiles": ("CartesianLine", "JointMove", "LineMove", "Trapezoid", "trapezoid_duration"),
    "geometry": ("Circle", "arc_percent", "arc_points", "circle_through", "compose_tool", "rotate_rpy"),
}
_HOME_OF = {name: module for module, names in _HOMES.items() for name in names}

__all__ = sorted(_HOME_OF)


def __getattr__(name: str) -> object:
    """Load a re-exported name from its module on first use, then keep it here."""
    home = _HOME_OF.get(name)
    if home is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{home}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
