"""Names that become file names: the one check every front end and the simulator apply.

A trajectory, a simulator (NAME.json, NAME.log ...) or any other name lite6 joins to a folder
must stay one plain file name in that folder: not `.` or `..`, no separator, no NUL or other
control character, not hidden (a leading `.`, also what write_atomically's temporaries look
like), and short enough for every file system with room for the suffixes added to it.
Pure: no imports, so the codec's users and the quick path can call it.
"""

from __future__ import annotations

MAX_NAME = 80  # characters; the controller's trajectory file name field is 81 bytes with its NUL


def name_problem(name: object, limit: int = MAX_NAME) -> str | None:
    """Why `name` cannot be used as a file name (a phrase to follow the name), None if it can."""
    if not isinstance(name, str):
        return "is not text"
    if not name:
        return "is empty"
    if name in (".", ".."):
        return "names a folder, not a file"
    if len(name) > limit:
        return f"is longer than {limit} characters"
    for ch in name:
        if ch in "/\\":
            return "holds a path separator"
        if ch == "\0":
            return "holds a NUL character"
        if ord(ch) < 32 or 127 <= ord(ch) < 160:
            return f"holds a control character ({ord(ch):#04x})"
    if name.startswith("."):
        return "starts with '.'"
    if name != name.strip():
        return "starts or ends with a space"
    return None
