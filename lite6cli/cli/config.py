"""The config file $XDG_CONFIG_HOME/lite6/config.yaml: defaults under the command line and env."""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

KEYS = {"robot": str, "timeout": (int, float), "radians": bool, "json": bool, "sim_speed": (int, float)}


def config_path(environ: Mapping[str, str]) -> Path:
    base = environ.get("XDG_CONFIG_HOME") or os.path.join(os.path.expanduser("~"), ".config")
    return Path(base) / "lite6" / "config.yaml"


def load_config(environ: Mapping[str, str], warn: Callable[[str], None]) -> dict[str, Any]:
    """The file's settings; a missing file is empty, a bad one is a warning (and ignored)."""
    path = config_path(environ)
    if not path.exists():
        return {}
    import yaml  # only when there is a file to read

    try:
        data = yaml.safe_load(path.read_text()) or {}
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
