"""Small value objects without `dataclasses`.

Why: importing `dataclasses` pulls in `inspect` (and with it ast, dis, tokenize),
about 12 ms of a one-off command such as `lite6 get position`, which is
otherwise little more than starting Python. A record lists its fields in
`__slots__` and writes its own `__init__`; this base compares, hashes and shows
it by value, as a frozen dataclass would (records are not enforced read-only,
so treat them as values). A record class lists all of its fields: subclassing
one record from another would compare only the subclass's own slots.
"""

from __future__ import annotations


class Record:
    __slots__: tuple[str, ...] = ()

    def _record_values(self) -> tuple:
        return tuple(getattr(self, name) for name in self.__slots__)

    def __eq__(self, other: object) -> bool:
        if other.__class__ is not self.__class__:
            return NotImplemented
        return self._record_values() == other._record_values()  # type: ignore[attr-defined]

    def __hash__(self) -> int:
        return hash(self._record_values())

    def __repr__(self) -> str:
        shown = ", ".join(f"{name}={getattr(self, name)!r}" for name in self.__slots__)
        return f"{type(self).__name__}({shown})"
