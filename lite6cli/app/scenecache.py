"""A scene file's YAML document kept beside the exact text it was read from (app/scene.py).

Why: a one-off move with a scene would otherwise import and run a YAML reader on every command,
which costs more than the keep-out check itself (docs/KINEMATICS.md §8). The entry is used only
when the file's text is exactly the text it was read from, and the scene is checked again from
the document every time (kinematics.keepout.parse), so the cache never decides what a scene is.
One small file per scene path in `marshal` form (built in, read in microseconds; json would cost
an import and ast.literal_eval a compile), 0600 in a 0700 folder (paths.write_atomically), so
it is trusted as Python trusts the bytecode it caches in __pycache__; a cache that cannot be
read or written is only slower.
"""

from __future__ import annotations

import os
from typing import Any

from ..paths import write_atomically

MISSING: Any = object()  # lookup's answer when there is no usable entry (None is a document)
MAX_TEXT = 64_000  # characters: a larger scene is read each time (the entry holds the text twice)


def _file(folder: str, path: str) -> tuple[str, str]:
    """The entry's file for `path` (named by an FNV-1a hash of it: no module to import; two paths
    of one name only overwrite each other's entry, which names its path) and the path it keeps."""
    key = os.path.abspath(path)
    h = 0xCBF29CE484222325
    for byte in key.encode():
        h = ((h ^ byte) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return os.path.join(folder, f"scene-{h:016x}.marshal"), key


def lookup(folder: str, path: str, text: str) -> Any:
    """The document read from `text` at `path`, or MISSING."""
    name, key = _file(folder, path)
    try:
        with open(name, "rb") as f:
            raw = f.read()
    except OSError:
        return MISSING
    import marshal

    try:
        entry = marshal.loads(raw)
    except (ValueError, EOFError, TypeError):
        return MISSING
    if not isinstance(entry, dict) or entry.get("path") != key or entry.get("text") != text or "data" not in entry:
        return MISSING
    return entry["data"]


def store(folder: str, path: str, text: str, data: Any) -> None:
    """Keep `data`, the document read from `text` at `path`, when marshal holds it exactly."""
    if len(text) > MAX_TEXT:
        return
    import marshal

    try:
        if marshal.loads(marshal.dumps(data)) != data:  # YAML has more kinds of value (dates, ...)
            return
    except (ValueError, EOFError, TypeError):
        return
    name, key = _file(folder, path)
    try:
        write_atomically(name, marshal.dumps({"path": key, "text": text, "data": data}))
    except OSError:
        pass
