"""`lite6 apply FILE.yaml`: a declarative arm configuration, checked whole, then made true.

The file is a mapping of `lite6 set` settings to their values (docs/AUTOMATION.md §4): a list for
several values, a scalar for one, a list of [PIN, VALUE] pairs for a setting of one pin. It is checked completely first, every mistake named at its
file:line:column (an unknown setting with a did-you-mean), and nothing is sent while one remains;
then each setting goes through app/converge.py, the read-compare-write `lite6 set` uses: read
first, written only where it differs, in the file's order.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any

from ..errors import BadInput
from ..records import Record
from . import converge
from .settings import SETTINGS, Value
from .values import Units

if TYPE_CHECKING:
    from ..client.arm import Arm

MAX_BYTES = 200_000  # an arm configuration is a short YAML file


class Entry(Record):
    """One setting of the file with where it was written (1-based line and column)."""

    __slots__ = ("what", "values", "line", "column")

    def __init__(self, what: str, values: list[Value], line: int, column: int) -> None:
        self.what = what
        self.values = values
        self.line = line
        self.column = column


def _values(raw: Any) -> list[Value] | None:
    """A list of scalars, or one scalar (a string of several words splits: `box 20 20 40 0 0 0`)."""
    if isinstance(raw, list):
        return list(raw) if all(isinstance(v, (int, float, str, bool)) for v in raw) else None
    if isinstance(raw, str):
        return raw.split()
    if isinstance(raw, (int, float, bool)):
        return [raw]
    return None


def parse(data: Any, source: str, marks: Mapping[str, tuple[int, int]], units: Units) -> list[Entry]:
    """The entries of a loaded file; every mistake at once, each at its line:column (BadInput)."""
    if data is None:
        data = {}
    if not isinstance(data, dict):
        line, column = marks.get("", (1, 1))
        raise BadInput(f"{source}:{line}:{column}: expected a mapping of settings to values "
                       "(tcp-offset: [0, 0, 60, 0, 0, 0])")
    problems, entries = [], []
    for key, raw in data.items():
        what = str(key)
        line, column = marks.get(what, (1, 1))
        key_line, key_column = marks.get(f"{what}:key", (line, column))
        if what not in SETTINGS:
            import difflib

            close = difflib.get_close_matches(what, list(SETTINGS), 1, 0.6)
            problems.append(f"{source}:{key_line}:{key_column}: unknown setting {what!r}"
                            + (f" (did you mean {close[0]!r}?)" if close else ""))
            continue
        if SETTINGS[what].confirm:
            problems.append(f"{source}:{key_line}:{key_column}: {what} is not applied from a file "
                            f"({SETTINGS[what].confirm}): use `lite6 set {what} ... --yes`")
            continue
        per_pin = SETTINGS[what].metavar.startswith("PIN ")
        # a setting of one pin among many takes a list of [PIN, VALUE] pairs: one entry each
        group = raw if per_pin and isinstance(raw, list) and raw and all(isinstance(x, list) for x in raw) else [raw]
        for i, item in enumerate(group):
            line, column = marks.get(f"{what}[{i}]", (line, column)) if group is raw else (line, column)
            values = _values(item)
            if values is None:
                problems.append(f"{source}:{line}:{column}: {what}: expected a value or a list of values")
                continue
            try:
                converge.build(units, what, values)
            except BadInput as exc:
                problems.append(f"{source}:{line}:{column}: {what}: {exc}")
                continue
            entries.append(Entry(what, values, line, column))
    if problems:
        raise BadInput("\n".join(problems) + "\nnothing was sent")
    return entries


def _marks(text: str) -> dict[str, tuple[int, int]]:
    """Each top-level key's value position (`KEY`) and the key's own (`KEY:key`), 1-based."""
    import yaml

    node = yaml.compose(text, Loader=yaml.SafeLoader)
    out: dict[str, tuple[int, int]] = {}
    if node is None:
        return out
    out[""] = (node.start_mark.line + 1, node.start_mark.column + 1)
    if isinstance(node, yaml.MappingNode):
        for key, value in node.value:
            name = str(key.value)
            out[name] = (value.start_mark.line + 1, value.start_mark.column + 1)
            out[f"{name}:key"] = (key.start_mark.line + 1, key.start_mark.column + 1)
            for i, item in enumerate(value.value if isinstance(value, yaml.SequenceNode) else ()):
                out[f"{name}[{i}]"] = (item.start_mark.line + 1, item.start_mark.column + 1)
    return out


def parse_text(text: str, source: str, units: Units) -> list[Entry]:
    import yaml

    try:
        data = yaml.safe_load(text)
        marks = _marks(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"{source}:{mark.line + 1}:{mark.column + 1}" if mark else source
        raise BadInput(f"{where}: not YAML: {getattr(exc, 'problem', exc)} (nothing was sent)") from None
    return parse(data, source, marks, units)


def load(path: str, units: Units) -> list[Entry]:
    """The entries of the file at `path`, checked (BadInput naming file:line:column)."""
    from ..paths import read_short_text

    return parse_text(read_short_text(path, MAX_BYTES, "an arm configuration"), path, units)


def from_mapping(config: Mapping[str, Any], source: str, units: Units) -> list[Entry]:
    """The entries of a configuration given as data (the Python API, the Ansible module)."""
    return parse(dict(config), source, {}, units)


def apply(reading: converge.Reading | None, units: Units, entries: list[Entry], check: bool,
          arm: Callable[[], Arm]) -> list[converge.Change]:
    """Compare every entry first (a setting that cannot be read back is written, or refused with
    --check), then write the ones that differ to `arm()`, in the file's order; `reading` None: a
    dry run, nothing read (every setting is sent to the dry run's printer)."""
    changes = []
    for e in entries:
        try:
            changes.append(converge.compare(reading, units, e.what, e.values, check))
        except BadInput as exc:
            raise BadInput(f"line {e.line}: {exc}") from None
    if not check:
        for change in changes:
            converge.write(arm(), change)
    return changes


def document(source: str, changes: list[converge.Change], check: bool, diff: bool) -> dict[str, Any]:
    return {"apply": source, "changed": any(c.changed for c in changes),
            **({"check": True} if check else {}),
            "settings": [c.document(check, diff) for c in changes]}
