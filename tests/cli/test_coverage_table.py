"""docs/COVERAGE.md stays true: it lists exactly the vendor SDK's public XArmAPI entries, every
`lite6 ...` command it names exists in the Click tree (verbs, subcommands, `get`/`set` names,
options), and the counts it states are its rows'."""

from __future__ import annotations

import inspect
import re

import click

from lite6cli.cli.main import cli

from ..helpers import ROOT

TABLE = ROOT / "docs/COVERAGE.md"
COUNTS = re.compile(r"\*\*Counts:\*\* (\d+) public entries; (\d+) do not apply to a Lite 6; of the (\d+) that "
                    r"do, (\d+) have a friendly command and (\d+) are missing\.")
SPAN = re.compile(r"`(lite6 [^`]*)`")


def _sections() -> dict[str, list[list[str]]]:
    """Table rows (cells, stripped) under each `## ` heading."""
    out: dict[str, list[list[str]]] = {}
    heading = ""
    for line in TABLE.read_text().splitlines():
        if line.startswith("## "):
            heading = line[3:].strip()
        elif line.startswith("| `"):
            out.setdefault(heading, []).append([c.strip() for c in line.strip().strip("|").split("|")])
    return out


APPLY = _sections()["Entries that apply to a Lite 6"]
NOT_APPLY = _sections()["Entries that do not apply to a Lite 6"]


def _name(cell: str) -> str:
    return cell.strip("`")


def _placeholder(word: str) -> bool:
    return word.isupper() or word in ("-",)


def resolve(line: str) -> str | None:
    """None if `line` ("lite6 get position", "lite6 move line --check-only") names an existing
    command with existing options and choices, else what is wrong."""
    words = line.split()[1:]
    command: click.Command = cli
    ctx = click.Context(cli, info_name="lite6")
    positionals: list[click.Argument] = []
    path = "lite6"
    for word in words:
        if word.startswith("-"):
            opts = {o for p in command.params if isinstance(p, click.Option) for o in (*p.opts, *p.secondary_opts)}
            if word not in opts:
                return f"`{path}` has no option {word}"
            continue
        if isinstance(command, click.Group) and not positionals:
            sub = command.get_command(ctx, word)
            if sub is None:
                return f"`{path}` has no subcommand {word!r}"
            command, path = sub, f"{path} {word}"
            ctx = click.Context(sub, parent=ctx, info_name=word)
            positionals = [p for p in sub.params if isinstance(p, click.Argument)]
            continue
        if not positionals:
            return f"`{path}` takes no argument {word!r}"
        param = positionals[0]
        if isinstance(param.type, click.Choice):
            if word not in param.type.choices:
                return f"`{path}`: {word!r} is not one of its {param.name.upper()} names"
        elif not _placeholder(word) and not re.fullmatch(r"[\w.,:/-]+", word):
            return f"`{path}`: {word!r} is not a value"
        if param.nargs == 1:
            positionals = positionals[1:]
    return None


def test_the_tables_list_exactly_the_sdks_public_entries():
    from xarm.wrapper import XArmAPI

    public = {n for n in dir(XArmAPI) if not n.startswith("_")}
    rows = [(_name(r[0]), r[1]) for r in APPLY + NOT_APPLY]
    names = [n for n, _ in rows]
    assert len(names) == len(set(names)), "an entry is listed twice"
    assert set(names) == public, (sorted(public - set(names)), sorted(set(names) - public))
    for name, kind in rows:
        is_property = isinstance(inspect.getattr_static(XArmAPI, name), property)
        assert kind == ("property" if is_property else "method"), name


def test_the_counts_stated_are_the_rows():
    m = COUNTS.search(TABLE.read_text())
    assert m, "the counts line is missing"
    total, excluded, applies, friendly, missing = map(int, m.groups())
    assert total == len(APPLY) + len(NOT_APPLY) and excluded == len(NOT_APPLY) and applies == len(APPLY)
    got_missing = [r for r in APPLY if r[2] == "missing"]
    assert missing == len(got_missing) and friendly == len(APPLY) - len(got_missing)
    assert all(SPAN.search(r[2]) for r in APPLY if r[2] != "missing"), "a friendly row names no command"
    listed = set(re.findall(r"`(\w+)`", TABLE.read_text().split("## Missing", 1)[1]))
    assert listed == {_name(r[0]) for r in got_missing}
    assert all(r[2] for r in NOT_APPLY), "an entry that does not apply says why"
    readme = COUNTS.search((ROOT / "README.md").read_text())
    assert readme and readme.groups() == m.groups(), "README.md's counts are not the table's"


def test_resolve_tells_a_missing_command_from_an_existing_one():
    assert resolve("lite6 get position") is None and resolve("lite6 --radians") is None
    assert resolve("lite6 calibrate tcp compute --apply") is None
    assert "no subcommand 'nosuch'" in resolve("lite6 nosuch")
    assert "is not one of its WHAT names" in resolve("lite6 get nosuch")
    assert "has no option --nosuch" in resolve("lite6 move line --nosuch")
    assert "no subcommand 'nosuch'" in resolve("lite6 calibrate tcp nosuch")


def test_every_command_named_exists():
    lines = {span for row in APPLY for cell in row[2:] for span in SPAN.findall(cell)}
    problems = sorted(f"{line}: {why}" for line in lines if (why := resolve(line)) is not None)
    assert problems == [], "\n".join(problems)


def _row_modules() -> list:
    """The modules comparing rows with the SDK (tests/interop/row_cases.py's shapes)."""
    import importlib

    names = ["test_strict_rows", "test_modbus_tcp_sdk"] + sorted(
        p.stem for p in (ROOT / "tests/interop").glob("test_rows_*.py"))
    return [importlib.import_module(f"tests.interop.{n}") for n in names]


def _cases() -> list:
    return [c for m in _row_modules() for c in [*getattr(m, "CASES", []), *getattr(m, "SHOWN", [])]
            if hasattr(c, "entry")]


def test_a_compared_row_runs_the_command_the_row_names():
    # each comparison runs one of the commands its row names (the words before the options)
    rows = {_name(r[0]): r for r in APPLY}
    for case in _cases():
        row = rows[case.entry]
        named = [[w for w in span.split()[1:] if not w.startswith("-") and not _placeholder(w)]
                 for span in SPAN.findall(row[2])]
        words = [w for w in case.args if not w.startswith("-")]
        assert any(words[:len(n)] == n for n in named), (case.entry, row[2], case.args)


def test_every_friendly_row_is_compared_with_the_sdk_entry():
    from ..interop.row_cases import covered

    compared = set().union(*(covered(m) for m in _row_modules()))
    friendly = {_name(r[0]) for r in APPLY if r[2] != "missing"}
    assert not compared - friendly, sorted(compared - friendly)  # a comparison of a row not claimed
    print(f"{len(compared & friendly)} of {len(friendly)} friendly rows compared")
    assert friendly <= compared, sorted(friendly - compared)
