"""Where lite6 keeps its files (the XDG base directories), and the one way it writes them.

State (the simulated arms, shell history and poses, recipe checkpoints) lives
under $XDG_STATE_HOME/lite6/, the config file under $XDG_CONFIG_HOME/lite6/.
Every command reads the config path, so this module imports only `os`
(pathlib costs a one-off command ~5 ms); callers wrap the strings as they like.
"""

from __future__ import annotations

import os
from collections.abc import Mapping


def state_dir(environ: Mapping[str, str], *parts: str) -> str:
    """$XDG_STATE_HOME/lite6/PARTS... (~/.local/state when the variable is unset or empty)."""
    base = environ.get("XDG_STATE_HOME") or os.path.join(os.path.expanduser("~"), ".local", "state")
    return os.path.join(base, "lite6", *parts)


def config_path(environ: Mapping[str, str]) -> str:
    """$XDG_CONFIG_HOME/lite6/config.yaml (~/.config when the variable is unset or empty)."""
    base = environ.get("XDG_CONFIG_HOME") or os.path.join(os.path.expanduser("~"), ".config")
    return os.path.join(base, "lite6", "config.yaml")


def write_atomically(path: str | os.PathLike[str], data: str | bytes) -> None:
    """Replace `path` with `data`, never leaving a half-written file.

    The data goes to a temporary file in the same directory (created if need be), is flushed
    to disk, then renamed over `path`; if anything fails the temporary file is removed and
    the old file is left as it was.
    """
    import tempfile  # only when writing: it imports random, shutil and more

    path = os.fspath(path)
    folder, name = os.path.split(path)
    folder = folder or "."
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data.encode() if isinstance(data, str) else data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
