"""Where the shell keeps its files: $XDG_STATE_HOME/lite6/ (history, poses)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from .. import paths


def state_dir(environ: Mapping[str, str]) -> Path:
    return Path(paths.state_dir(environ))


def history_path(environ: Mapping[str, str]) -> Path:
    """LITE6_HISTFILE, else $XDG_STATE_HOME/lite6/history."""
    override = environ.get("LITE6_HISTFILE")
    return Path(override).expanduser() if override else state_dir(environ) / "history"


def poses_path(environ: Mapping[str, str]) -> Path:
    return state_dir(environ) / "poses.json"
