"""The config file $XDG_CONFIG_HOME/lite6/config.yaml: defaults under the command line and env."""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping

from ..paths import config_path

TYPE_CHECKING = False  # annotations only: importing typing costs a one-off command ~3 ms
if TYPE_CHECKING:
    from typing import Any

KEYS = {"robot": str, "timeout": (int, float), "radians": bool, "json": bool, "sim_speed": (int, float),
        "sim_idle": (int, float), "sim_inprocess": bool, "scene": str}


def load_config(environ: Mapping[str, str], warn: Callable[[str], None]) -> dict[str, Any]:
    """The file's settings; a missing file is empty, a bad one is a warning (and ignored)."""
    path = config_path(environ)
    if not os.path.exists(path):
        return {}
    import yaml  # only when there is a file to read

    try:
        with open(path, encoding="utf-8") as f:
            data = yaml.safe_load(f.read()) or {}
    except (OSError, yaml.YAMLError) as exc:
        warn(f"ignoring {path}: {exc}")
        return {}
    if not isinstance(data, dict):
        warn(f"ignoring {path}: expected a mapping of settings")
        return {}
    out = {}
    for key, value in data.items():
        if key not in KEYS:
            warn(f"{path}: unknown setting {key!r} (known: {', '.join(KEYS)})")
        elif not isinstance(value, KEYS[key]) or isinstance(value, bool) and KEYS[key] is not bool:
            warn(f"{path}: {key} has the wrong type")
        else:
            out[key] = value
    return out
