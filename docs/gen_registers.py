"""Write lite6cli/protocol/register_table.py from docs/registers.yaml, the one source of the table.

The YAML is typed by hand (facts, notes, manual examples, disagreements); the Python module is
this script's output and is never edited: importing YAML at start-up would cost too much
(docs/ARCHITECTURE.md §2), and the docs folder is not in the wheel. Only what the code reads is
carried over: number, name, group, description, modes, "SDK only" (notes that start so), and
every field of every layout and variant. tests/protocol/test_registers_yaml.py fails when the
module on disk is not what this script writes from the YAML on disk. Each register is one line
of the module (a table read down its rows), so the module does not repeat a row's shape line by
line.

Run from the repository root:  python docs/gen_registers.py   (--check: exit 1 if out of date)
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

import yaml

ROOT = Path(__file__).resolve().parent.parent
YAML_PATH = ROOT / "docs" / "registers.yaml"
OUT_PATH = ROOT / "lite6cli" / "protocol" / "register_table.py"

# the byte order a type has when the table names none (docs/PROTOCOL.md §3, protocol/fields.py);
# i32 is the one type whose order differs by direction, so it always keeps what the YAML says
NATURAL = {"u16": "be", "i16": "be", "u32": "be", "u64": "be", "fp32": "le"}

HEADER = '''\
"""The register table as data: GENERATED from docs/registers.yaml by docs/gen_registers.py.

Do not edit: change docs/registers.yaml and run `python docs/gen_registers.py`
(tests/protocol/test_registers_yaml.py fails while this file is out of date).
registers.py turns each row into a Register; docs/PROTOCOL.md explains the fields.
"""

from __future__ import annotations

from .fields import Field as F
from .fields import Layout as L

# one register a line: (number, name, group, description, request fields, response fields,
#  request variants, response variants, modes or None, sdk_only)
ROWS = (
'''


def field_code(f: dict[str, Any]) -> str:
    """One `F(...)` call: positional name, type, count, unit; keywords for the rest."""
    name = f["name"]
    if not isinstance(name, str):  # an unquoted `on` reads as True in YAML 1.1
        raise SystemExit(f"field name {name!r} is not text: quote it in {YAML_PATH.name}")
    args = [repr(name), repr(f["type"])]
    count, unit = f.get("count", 1), f.get("unit")
    if count != 1 or unit is not None:
        args.append(repr(count))
    if unit is not None:
        args.append(repr(unit))
    endian = f.get("endian")
    if endian is not None and (f["type"] == "i32" or NATURAL.get(f["type"]) != endian):
        args.append(f"endian={endian!r}")
    if f.get("optional"):
        args.append("optional=True")
    if f.get("when") is not None:
        args.append(f"when={f['when']!r}")
    return f"F({', '.join(args)})"


def fields_code(fields: list[dict[str, Any]] | None) -> str:
    if not fields:
        return "()"
    return f"({', '.join(field_code(f) for f in fields)},)"


def variants_code(variants: list[dict[str, Any]] | None) -> str:
    if not variants:
        return "()"
    layouts = (f"L({fields_code(v['fields'])}, {v['when']!r})" for v in variants)
    return f"({', '.join(layouts)},)"


def row_code(e: dict[str, Any]) -> str:
    """One register, one line: a table reads down its rows, and a row spread over lines repeats
    the same few shapes hundreds of times (what `duplicates` counts)."""
    modes = e.get("modes")
    sdk_only = str(e.get("notes") or "").startswith("SDK only")
    cells = (
        str(e["number"]), repr(e["name"]), repr(e["group"]), repr(e["description"]),
        fields_code(e.get("request")), fields_code(e.get("response")),
        variants_code(e.get("request_variants")), variants_code(e.get("response_variants")),
        repr(tuple(modes) if modes is not None else None), repr(sdk_only),
    )
    return f"    ({', '.join(cells)}),\n"


def generate(yaml_text: str) -> str:
    """The module's text for a registers.yaml text."""
    entries = yaml.safe_load(yaml_text)["registers"]
    numbers = [e["number"] for e in entries]
    if len(set(numbers)) != len(numbers):
        raise SystemExit(f"{YAML_PATH.name}: a register number appears twice")
    out = [HEADER]
    group = None
    for e in entries:
        if e["hex"] != e["number"]:  # YAML reads `hex: 0x15` as 21
            raise SystemExit(f"register {e['number']}: hex {e['hex']:#x} does not match")
        if e["group"] != group:
            group = e["group"]
            out.append(f"    # -- {group} {'-' * (60 - len(group))}\n")
        out.append(row_code(e))
    out.append(")\n")
    return "".join(out)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 if the module is out of date")
    args = ap.parse_args(argv)
    text = generate(YAML_PATH.read_text(encoding="utf-8"))
    if args.check:
        current = OUT_PATH.read_text(encoding="utf-8") if OUT_PATH.exists() else ""
        if current != text:
            print(f"{OUT_PATH.relative_to(ROOT)} is out of date: run python docs/gen_registers.py")
            return 1
        return 0
    OUT_PATH.write_text(text, encoding="utf-8")
    print(f"wrote {OUT_PATH.relative_to(ROOT)} ({text.count(chr(10))} lines)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
