"""The documents the code cites are in docs/, and the sections it cites are in them.

A citation is `docs/NAME.md §N` (N like 10 or 6.3), possibly followed by more
sections (`docs/PROTOCOL.md §8 and §9`, `docs/KINEMATICS.md §2 (DH table), §3`).
Code and tests cite nothing outside the repository: no "issue N", no `../shared`,
and every document they name (a .md file, the register table) is a path that exists
from the repository root (so `PROTOCOL.md` alone fails: it is `docs/PROTOCOL.md`).
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
SECTION = r"§\d+(?:\.\d+)*"
CITATION = re.compile(
    r"docs/([\w-]+\.md)`{0,2}"
    rf"((?:\s*(?:,|and|or|/)?\s*{SECTION}(?:\s+step \d+)?(?:\s*\([^()\n]*\))?)+)"
)
HEADING = re.compile(r"^#{2,4}\s+(\d+(?:\.\d+)*)\.?\s", re.MULTILINE)
# a document named in code: a path (from the repository root) to a .md file or the register table
DOC_PATH = re.compile(r"(?<![\w/.-])(?:\.\.?/)*(?:[\w-]+/)*(?:[\w-]+\.md|registers\.yaml)\b")
ISSUE = re.compile(r"\bissues? #?\d+", re.IGNORECASE)


def code_files() -> list[Path]:
    return sorted([*ROOT.glob("lite6cli/**/*.py"), *ROOT.glob("tests/**/*.py")])


def cited_files() -> list[Path]:
    return [*code_files(), ROOT / "README.md", *sorted(DOCS.glob("*.md"))]


def citations(text: str) -> list[tuple[str, str]]:
    """(document, section) for every section cited after a docs/ document name."""
    out = []
    for m in CITATION.finditer(text):
        out += [(m.group(1), s[1:]) for s in re.findall(SECTION, m.group(2))]
    return out


def sections(doc: str) -> set[str]:
    return set(HEADING.findall((DOCS / doc).read_text(encoding="utf-8")))


def rel(path: Path) -> str:
    return str(path.relative_to(ROOT))


def test_the_parsers_work():
    text = ("see docs/PROTOCOL.md §8 and §9, docs/KINEMATICS.md §2 (DH table), §3 (TCP offset) "
            "and ``docs/DESIGN.md`` §3; docs/PROTOCOL.md §10.3 gives; docs/KINEMATICS.md §7 step 6, §6")
    assert citations(text) == [("PROTOCOL.md", "8"), ("PROTOCOL.md", "9"), ("KINEMATICS.md", "2"),
                               ("KINEMATICS.md", "3"), ("DESIGN.md", "3"), ("PROTOCOL.md", "10.3"),
                               ("KINEMATICS.md", "7"), ("KINEMATICS.md", "6")]
    assert {"1", "2.3", "10", "10.3", "15", "15.10"} <= sections("PROTOCOL.md")
    assert {"1", "7"} <= sections("KINEMATICS.md") and {"3"} <= sections("DESIGN.md")
    assert DOC_PATH.findall("PROTOCOL.md 10, ../shared/protocol/registers.yaml; docs/DESIGN.md §3, "
                            "recipes/README.md, `docs/KINEMATICS.md`") \
        == ["PROTOCOL.md", "../shared/protocol/registers.yaml", "docs/DESIGN.md", "recipes/README.md",
            "docs/KINEMATICS.md"]
    assert ISSUE.search("Targets (issue 2)") and ISSUE.search("see issues #12")


@pytest.mark.parametrize("path", cited_files(), ids=rel)
def test_every_cited_section_exists(path):
    text = path.read_text(encoding="utf-8")
    missing = []
    for doc, section in citations(text):
        if not (DOCS / doc).is_file():
            missing.append(f"docs/{doc} (no such file)")
        elif section not in sections(doc):
            missing.append(f"docs/{doc} §{section}")
    assert not missing, f"{rel(path)} cites {missing}"


def test_the_code_cites_docs():
    assert any(citations(p.read_text(encoding="utf-8")) for p in code_files())  # the scan finds some


@pytest.mark.parametrize("path", [p for p in code_files() if p != Path(__file__)], ids=rel)
def test_nothing_cited_lies_outside_the_repository(path):
    """(This file is left out: its examples are not citations; test_the_parsers_work covers it.)"""
    text = path.read_text(encoding="utf-8")
    problems = [m.group(0) for m in ISSUE.finditer(text)]
    problems += ["../shared"] * text.count("../shared")
    problems += [f"{name} (no such file from the repository root)" for name in DOC_PATH.findall(text)
                 if not (ROOT / name).resolve().is_relative_to(ROOT) or not (ROOT / name).is_file()]
    assert not problems, f"{rel(path)}: {problems}"


@pytest.mark.parametrize("doc", sorted(DOCS.glob("*.md")), ids=rel)
def test_the_tests_a_document_names_exist(doc):
    """docs/PROTOCOL.md §15 says where each difference is tested: those tests must be there."""
    missing = []
    for path, name in re.findall(r"`(tests/[\w/]+\.py)(?:::(\w+))?`", doc.read_text(encoding="utf-8")):
        file = ROOT / path
        if not file.is_file():
            missing.append(path)
        elif name and not re.search(rf"^def {name}\(", file.read_text(encoding="utf-8"), re.MULTILINE):
            missing.append(f"{path}::{name}")
    assert not missing, f"{rel(doc)} names {missing}"


def test_readme_layout_names_every_module():
    """README's Layout lists every module of the package (by name, within its folder's entry)."""
    text = (ROOT / "README.md").read_text()
    layout = text[text.index("## Layout"):text.index("## Benchmarks")]
    entries = {}  # folder -> the text of its entry
    folder = None
    for line in layout.splitlines():
        head = line.split(" ", 1)[0]
        if head.startswith("lite6cli/"):
            folder = head.rstrip("/") if head.endswith("/") else head
            entries[folder] = line
        elif folder is not None and line.startswith(" "):
            entries[folder] += " " + line
    missing = []
    for path in sorted((ROOT / "lite6cli").rglob("*.py")):
        rel = path.relative_to(ROOT)
        if path.name == "__init__.py":
            continue
        parent = str(rel.parent)
        if str(rel) in entries:
            continue
        owner = next((f for f in sorted(entries, key=len, reverse=True) if parent.startswith(f)), None)
        sub = str(path.relative_to(ROOT / owner)) if owner else None
        named = owner is not None and (path.name in entries[owner] or sub in entries[owner]
                                       or f"{path.parent.name}/<" in entries[owner])
        if not named:
            missing.append(str(rel))
    assert not missing, f"README.md's Layout does not name: {missing}"
