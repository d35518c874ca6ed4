"""A scene file's YAML document kept beside the exact text it was read from (app/scene.py).

Why: a one-off move with a scene would otherwise import and run a YAML reader on every command,
which costs more than the keep-out check itself (docs/KINEMATICS.md §8). The entry is used only
when the file's text is exactly the text it was read from, and the scene is checked again from
the document every time (kinematics.keepout.parse), so the cache never decides what a scene is.
One small file per scene path holding a Python literal (read by ast.literal_eval, which runs
nothing; `ast` is loaded already where json would cost an import), 0600 in a 0700 folder
(paths.write_atomically); a cache that cannot be read or written is only slower.
"""

from __future__ import annotations

import os
from typing import Any

from ..paths import write_atomically

MISSING: Any = object()  # lookup's answer when there is no usable entry (None is a document)
MAX_TEXT = 64_000  # characters: a larger scene is read each time (the entry holds the text twice)


def _file(folder: str, path: str) -> tuple[str, str]:
    import zlib  # a C module: cheaper than hashlib for naming a file

    key = os.path.abspath(path)
    return os.path.join(folder, f"scene-{zlib.crc32(key.encode()):08x}.txt"), key


def lookup(folder: str, path: str, text: str) -> Any:
    """The document read from `text` at `path`, or MISSING."""
    name, key = _file(folder, path)
    try:
        with open(name, encoding="utf-8") as f:
            raw = f.read()
    except (OSError, UnicodeDecodeError):
        return MISSING
    import ast

    try:
        entry = ast.literal_eval(raw)
    except (ValueError, TypeError, SyntaxError, MemoryError, RecursionError):
        return MISSING
    if not isinstance(entry, dict) or entry.get("path") != key or entry.get("text") != text or "data" not in entry:
        return MISSING
    return entry["data"]


def store(folder: str, path: str, text: str, data: Any) -> None:
    """Keep `data`, the document read from `text` at `path`, when a literal holds it exactly."""
    if len(text) > MAX_TEXT:
        return
    import ast

    try:
        if ast.literal_eval(repr(data)) != data:  # YAML has more kinds of value (dates, ...)
            return
    except (ValueError, TypeError, SyntaxError, MemoryError, RecursionError):
        return
    name, key = _file(folder, path)
    try:
        write_atomically(name, repr({"path": key, "text": text, "data": data}))
    except OSError:
        pass
