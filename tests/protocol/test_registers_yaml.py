"""docs/registers.yaml is the one source of the register table; the Python table is generated.

docs/gen_registers.py writes lite6cli/protocol/register_table.py from the YAML (importing YAML
at start-up would cost too much, and docs/ is not in the wheel). These tests fail when the
module on disk is not what the generator writes from the YAML on disk (someone edited one
without the other), and check the loaded table against the YAML independently of the
generator: the same numbers, and for each register its name, group, description, modes,
"SDK only" and every field of every layout and variant (name, type, count, unit, byte order,
optional, when). Prose (notes, manual examples, disagreements) is the YAML's alone.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest
import yaml

from lite6cli.protocol.fields import Field
from lite6cli.protocol.registers import REGISTERS, Register

ROOT = Path(__file__).resolve().parents[2]
YAML_PATH = ROOT / "docs/registers.yaml"
# the byte order a type has when no endian is given (docs/PROTOCOL.md §3); registers.py omits it
NATURAL = {"u16": "be", "i16": "be", "u32": "be", "i32": "be", "u64": "be", "fp32": "le"}


def load_yaml() -> dict[int, dict]:
    doc = yaml.safe_load(YAML_PATH.read_text(encoding="utf-8"))
    return {entry["number"]: entry for entry in doc["registers"]}


YAML = load_yaml()
TABLE = {r.number: r for r in REGISTERS}


def yaml_field(f: dict) -> dict:
    """What a YAML field states, in registers.py's terms (notes are prose and not compared)."""
    return {
        "name": f["name"],
        "type": f["type"],
        "count": f["count"],
        "unit": f.get("unit"),
        "endian": f.get("endian") or NATURAL.get(f["type"]),
        "optional": bool(f.get("optional", False)),
        "when": f.get("when"),
    }


def table_field(f: Field) -> dict:
    return {
        "name": f.name, "type": f.type, "count": f.count, "unit": f.unit,
        "endian": f.endian or NATURAL.get(f.type), "optional": f.optional, "when": f.when,
    }


def yaml_layouts(entry: dict, direction: str) -> list[tuple[str | None, list[dict]]]:
    """The main layout (no condition) and the variants, each as (when, fields)."""
    main = [(None, [yaml_field(f) for f in entry.get(direction) or []])]
    variants = [(v["when"], [yaml_field(f) for f in v["fields"]])
                for v in entry.get(f"{direction}_variants") or []]
    return main + variants


def table_layouts(reg: Register, direction: str) -> list[tuple[str | None, list[dict]]]:
    return [(layout.when, [table_field(f) for f in layout.fields]) for layout in reg.layouts(direction)]


def _generator():
    spec = importlib.util.spec_from_file_location("gen_registers", ROOT / "docs/gen_registers.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_generated_table_is_up_to_date():
    gen = _generator()
    expected = gen.generate(YAML_PATH.read_text(encoding="utf-8"))
    on_disk = (ROOT / "lite6cli/protocol/register_table.py").read_text(encoding="utf-8")
    assert on_disk == expected, "register_table.py is out of date: run python docs/gen_registers.py"


def test_each_register_is_one_line_of_the_generated_table():
    # a table read down its rows: a row spread over lines repeats the same shapes ~140 times
    text = (ROOT / "lite6cli/protocol/register_table.py").read_text(encoding="utf-8")
    body = text[text.index("ROWS = (\n") + len("ROWS = (\n"):text.rindex(")\n")]
    rows = [line for line in body.splitlines() if not line.lstrip().startswith("#")]
    assert len(rows) == len(YAML)
    assert [int(line.split(",", 1)[0].strip(" (")) for line in rows] == list(YAML)


def test_the_generator_refuses_a_name_yaml_reads_as_a_boolean():
    gen = _generator()
    text = YAML_PATH.read_text(encoding="utf-8").replace('{name: "on",', "{name: on,", 1)
    with pytest.raises(SystemExit, match="not text"):
        gen.generate(text)


def test_the_same_registers_both_ways():
    assert len(YAML) == 140
    assert sorted(YAML) == sorted(TABLE), (
        f"only in docs/registers.yaml: {sorted(set(YAML) - set(TABLE))}; "
        f"only in registers.py: {sorted(set(TABLE) - set(YAML))}"
    )


def test_every_field_name_is_text():
    # an unquoted `on` reads as True in YAML 1.1: such a name would silently compare unequal
    for number, entry in YAML.items():
        for direction in ("request", "response"):
            for _when, fields in yaml_layouts(entry, direction):
                for f in fields:
                    assert isinstance(f["name"], str), (number, f["name"])


@pytest.mark.parametrize("number", sorted(YAML))
def test_register_agrees(number):
    entry, reg = YAML[number], TABLE[number]
    assert (reg.name, reg.group, reg.description) == (entry["name"], entry["group"], entry["description"])
    assert entry["hex"] == number  # YAML reads `hex: 0x15` as the integer 21
    modes = entry.get("modes")
    assert reg.modes == (tuple(modes) if modes is not None else None)
    assert reg.sdk_only == str(entry.get("notes") or "").startswith("SDK only")
    for direction in ("request", "response"):
        assert table_layouts(reg, direction) == yaml_layouts(entry, direction), direction
