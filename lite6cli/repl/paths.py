"""Where the shell keeps its files: $XDG_STATE_HOME/lite6/ (history, poses)."""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path


def state_dir(environ: Mapping[str, str]) -> Path:
    base = environ.get("XDG_STATE_HOME") or os.path.join(os.path.expanduser("~"), ".local", "state")
    return Path(base) / "lite6"


def history_path(environ: Mapping[str, str]) -> Path:
    """LITE6_HISTFILE, else $XDG_STATE_HOME/lite6/history."""
    override = environ.get("LITE6_HISTFILE")
    return Path(override).expanduser() if override else state_dir(environ) / "history"


def poses_path(environ: Mapping[str, str]) -> Path:
    return state_dir(environ) / "poses.json"


def write_atomically(path: Path, text: str) -> None:
    """Write via a temporary file in the same directory, then rename (never a half-written file)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        tmp.write_text(text)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
