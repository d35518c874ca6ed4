"""The secret a served simulator's admin channel asks of every request (docs/DESIGN.md §3).

The admin port is loopback TCP, which every local user can reach: a simulator makes a random
token when it starts and writes it to a file only its owner can read, named by its control
port, in the owner's runtime folder ($XDG_RUNTIME_DIR/lite6, else /tmp/lite6-UID; a folder
0700, checked to be the user's own). The client side reads it from there and sends it with
each request; a request without it is refused.
"""

from __future__ import annotations

import os
import secrets
import tempfile

from .. import paths


def runtime_dir() -> str:
    """The owner's folder for simulator tokens (created 0700; another user's is refused)."""
    base = os.environ.get("XDG_RUNTIME_DIR")
    if base and os.path.isdir(base):
        folder = os.path.join(base, "lite6")
    else:
        folder = os.path.join(tempfile.gettempdir(), f"lite6-{os.getuid()}")
    paths.private_dirs(folder)
    info = os.lstat(folder)
    if info.st_uid != os.getuid() or info.st_mode & 0o077:
        raise PermissionError(f"{folder} is not a folder only you can use (owner {info.st_uid}, "
                              f"mode {info.st_mode & 0o777:o}): remove it")
    return folder


def token_path(control_port: int) -> str:
    return os.path.join(runtime_dir(), f"admin-{control_port}.token")


def publish(control_port: int) -> tuple[str, str]:
    """A fresh token for the simulator on `control_port`, written 0600: (token, its file)."""
    token = secrets.token_hex(16)
    path = token_path(control_port)
    paths.write_atomically(path, token + "\n")
    return token, path


def read(control_port: int) -> str | None:
    """The token of the simulator on `control_port`, if this user has it."""
    try:
        with open(token_path(control_port), encoding="ascii") as fh:
            return fh.read().strip() or None
    except (OSError, ValueError):
        return None


def withdraw(control_port: int, token: str) -> None:
    """Remove the token file if it is still this simulator's."""
    if read(control_port) == token:
        try:
            os.unlink(token_path(control_port))
        except OSError:
            pass
