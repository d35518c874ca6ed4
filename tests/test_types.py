"""Types: mypy over the whole package, with a ratchet (docs/DESIGN.md §5).

The configuration is pyproject.toml's [tool.mypy] (mypy's defaults, the package's files). Two
rules: the layers in CLEAN have no error at all, and the package's error count is at most the
number recorded in tests/mypy_ratchet.txt, which may only go down (lower it when you fix
errors; the test says so when the count fell below it). CI prints the count:
`python tests/test_types.py` (also runnable by hand). mypy's cache goes to a temporary folder,
never into the source tree.
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
import zlib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RATCHET = ROOT / "tests" / "mypy_ratchet.txt"
# layers that must stay free of errors (prefixes of paths under the repository root)
CLEAN = ("lite6cli/protocol/", "lite6cli/client/")
_ERROR = re.compile(r"^(lite6cli/[^:]+):\d+: error:", re.M)


def run_mypy() -> tuple[list[str], str]:
    """The files of each error (one entry per error) and mypy's whole output."""
    cache = Path(tempfile.gettempdir()) / f"lite6-mypy-cache-{zlib.crc32(str(ROOT).encode()):08x}"
    r = subprocess.run([sys.executable, "-m", "mypy", "--cache-dir", str(cache), "--no-error-summary"],
                       cwd=ROOT, capture_output=True, text=True, timeout=1200)
    if r.returncode not in (0, 1) or "error: " in r.stderr:
        raise RuntimeError(f"mypy did not run: {r.stderr or r.stdout}")
    return _ERROR.findall(r.stdout), r.stdout


def recorded() -> int:
    return int(RATCHET.read_text().split()[0])


def verdict(files: list[str]) -> tuple[bool, str]:
    """(passed, the line CI prints)."""
    limit = recorded()
    in_clean = [f for f in files if f.startswith(CLEAN)]
    line = (f"mypy: {len(files)} errors in lite6cli (recorded: at most {limit}); "
            f"{len(in_clean)} in {', '.join(CLEAN)}")
    return len(files) <= limit and not in_clean, line


def test_mypy_count_does_not_grow_and_the_clean_layers_have_none():
    files, output = run_mypy()
    passed, line = verdict(files)
    print(line)
    clean_errors = [ln for ln in output.splitlines() if ln.startswith(CLEAN) and ": error:" in ln]
    assert not clean_errors, "\n".join(clean_errors)
    assert len(files) <= recorded(), f"{line}: a change added type errors\n{output}"
    if len(files) < recorded():
        print(f"the count fell: write {len(files)} into {RATCHET.relative_to(ROOT)}")


def test_the_verdict_counts_and_blames_the_clean_layers():
    limit = recorded()
    assert verdict(["lite6cli/recipe/x.py"] * limit)[0]
    assert not verdict(["lite6cli/recipe/x.py"] * (limit + 1))[0]
    assert not verdict(["lite6cli/protocol/fields.py"])[0]


if __name__ == "__main__":
    found, _ = run_mypy()
    ok, summary = verdict(found)
    print(summary)
    sys.exit(0 if ok else 1)
