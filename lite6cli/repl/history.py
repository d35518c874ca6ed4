"""The history file: prompt-toolkit's FileHistory, but a file that cannot be written is a warning."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from pathlib import Path

from prompt_toolkit.history import FileHistory


class SafeFileHistory(FileHistory):
    """Reads what it can; if writing fails it warns once and keeps history in memory."""

    def __init__(self, path: Path, warn: Callable[[str], None]):
        super().__init__(str(path))
        self.path, self.warn = path, warn
        self.writable = True
        try:
            from ..paths import open_private

            with open_private(path, "ab"):  # 0600: what was typed is the user's alone
                pass
        except OSError as exc:
            self._broken(exc)

    def _broken(self, exc: OSError) -> None:
        if self.writable:
            self.writable = False
            self.warn(f"cannot write the history file {self.path}: {exc.strerror or exc}; "
                      "history is kept for this session only")

    def load_history_strings(self) -> Iterable[str]:
        try:
            return list(super().load_history_strings())
        except (OSError, UnicodeDecodeError) as exc:
            self.warn(f"cannot read the history file {self.path}: {exc}")
            return []

    def store_string(self, string: str) -> None:
        if not self.writable:
            return
        try:
            super().store_string(string)
        except OSError as exc:
            self._broken(exc)
