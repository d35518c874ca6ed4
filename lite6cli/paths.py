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


# Files the tool writes for the user are 0600 and its folders 0700, whatever the umask: the arm's
# state, logs, locks, trajectories, checkpoints, captures, recordings (docs/DESIGN.md §3).
FILE_MODE, DIR_MODE = 0o600, 0o700


def private_dirs(folder: str | os.PathLike[str]) -> None:
    """Create `folder` and any missing parents 0700 (os.makedirs leaves parents to the umask)."""
    folder = os.path.abspath(os.fspath(folder))
    missing = []
    while not os.path.isdir(folder):
        missing.append(folder)
        parent = os.path.dirname(folder)
        if parent == folder:
            break
        folder = parent
    for path in reversed(missing):
        try:
            os.mkdir(path, DIR_MODE)
        except FileExistsError:
            continue  # made meanwhile by another process
        os.chmod(path, DIR_MODE)  # the umask may have taken bits away (or none: then this is a no-op)


def open_private(path: str | os.PathLike[str], mode: str = "w", **kwargs):
    """open() for a file the tool writes for the user: created 0600 (an existing one made 0600),
    its folder 0700. `mode` is "w", "a", "wb" or "ab"."""
    path = os.fspath(path)
    private_dirs(os.path.dirname(path) or ".")
    flags = os.O_WRONLY | os.O_CREAT | (os.O_APPEND if "a" in mode else os.O_TRUNC)
    fd = os.open(path, flags, FILE_MODE)
    try:
        os.fchmod(fd, FILE_MODE)
        return os.fdopen(fd, mode, **kwargs)
    except BaseException:
        os.close(fd)
        raise


def write_atomically(path: str | os.PathLike[str], data: str | bytes, durable: bool = True) -> None:
    """Replace `path` with `data`, never leaving a half-written file.

    The data goes to a temporary file in the same directory (created if need be), is flushed
    to disk (unless not `durable`: a record rewritten many times a second that nothing needs
    after a power cut), then renamed over `path`; if anything fails the temporary file is
    removed and the old file is left as it was.
    """
    import tempfile  # only when writing: it imports random, shutil and more

    path = os.fspath(path)
    folder, name = os.path.split(path)
    folder = folder or "."
    private_dirs(folder)
    fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data.encode() if isinstance(data, str) else data)
            fh.flush()
            if durable:
                os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


# -- a running simulator's record: NAME.run beside its state NAME.json (docs/DESIGN.md §3) ---------
# Plain `key=value` lines, written by the simulator (sim/daemon.py) once it listens and removed
# when it exits, read by every command on the default target (app/simhost.py): no json import.
RECORD_FIELDS = {"pid": int, "port": int, "started": float, "speed": float, "idle": float, "token": str}


def read_record(path: str) -> dict[str, float] | None:
    """The record at `path` (pid, port, started, speed, idle), None if missing or unreadable."""
    try:
        with open(path, encoding="ascii") as fh:
            text = fh.read()
    except (OSError, ValueError):
        return None
    out: dict[str, float] = {}
    for line in text.splitlines():
        key, sep, value = line.partition("=")
        kind = RECORD_FIELDS.get(key)
        if sep and kind is not None:
            try:
                out[key] = kind(value)
            except ValueError:
                return None
    return out if "pid" in out and "port" in out else None


def format_record(values: Mapping[str, float]) -> str:
    return "".join(f"{key}={values[key]}\n" for key in RECORD_FIELDS if key in values)


def sim_file(environ: Mapping[str, str], name: str, ext: str) -> str:
    """$XDG_STATE_HOME/lite6/sim/NAME.EXT: the simulator NAME's state (.json), record (.run),
    lock (.lock) and log (.log)."""
    return os.path.join(state_dir(environ, "sim"), name + ext)


def lock_file(path: str, wait: float) -> int | None:
    """An exclusive lock (flock) on `path`, created if need be: its descriptor (close it to
    release), or None if another process held it for `wait` seconds. Without fcntl (Windows),
    a descriptor without a lock."""
    import time

    private_dirs(os.path.dirname(path))
    fd = os.open(path, os.O_RDWR | os.O_CREAT, FILE_MODE)
    try:
        os.fchmod(fd, FILE_MODE)
    except OSError:
        pass
    try:
        import fcntl
    except ImportError:  # pragma: no cover - POSIX only
        return fd
    deadline = time.monotonic() + wait
    while True:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            return fd
        except BlockingIOError:
            if time.monotonic() >= deadline:
                os.close(fd)
                return None
            time.sleep(0.01)


def process_alive(pid: int) -> bool:
    """Is the process a record names still running (not exited, not a zombie)?"""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # someone else's process: alive
        return True
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rpartition(")")[2].split()[0] != "Z"
    except (OSError, IndexError):
        return True


def read_short_text(path: str, limit: int, kind: str, the: str = "") -> str:
    """A short text file (a scene, an arm configuration): BadInput when it is over `limit` bytes
    (`kind`: "a scene") or cannot be read (`the`: how the message names it, "the scene ")."""
    from .errors import BadInput

    try:
        if os.path.getsize(path) > limit:
            raise BadInput(f"{path}: over {limit:,} bytes; {kind} is a short YAML file")
        with open(path, encoding="utf-8") as f:
            return f.read()
    except (OSError, UnicodeDecodeError) as exc:
        raise BadInput(f"cannot read {the}{path}: {getattr(exc, 'strerror', None) or exc}") from None
