"""Every sim module imports alone in a fresh interpreter (no order-dependent cycle), and the model
knows nothing of the wire or the handlers."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SIM = ROOT / "lite6cli" / "sim"
MODULES = sorted(
    "lite6cli." + ".".join(p.relative_to(SIM.parent).with_suffix("").parts).removesuffix(".__init__")
    for p in SIM.rglob("*.py")
)


def run(code: str) -> str:
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_the_module_list_is_complete():
    assert {"lite6cli.sim.model", "lite6cli.sim.wire", "lite6cli.sim.handlers",
            "lite6cli.sim.handlers.control", "lite6cli.sim.tool_io"} <= set(MODULES)


@pytest.mark.parametrize("module", MODULES)
def test_each_module_imports_first(module):
    run(f"import {module}")


def test_the_model_loads_neither_the_wire_nor_the_handlers():
    out = run("import sys, lite6cli.sim.model; "
              "print(sorted(m for m in sys.modules if m.startswith(('lite6cli.sim.wire', 'lite6cli.sim.handlers'))))")
    assert out.strip() == "[]"


def test_the_wire_registers_every_handler():
    out = run("from lite6cli.sim.dispatch import HANDLERS; import lite6cli.sim.wire; print(len(HANDLERS))")
    assert int(out) > 100


def test_no_import_hides_at_the_bottom_of_a_sim_module():
    offenders = [str(p.relative_to(ROOT)) for p in SIM.rglob("*.py") if "noqa: E402" in p.read_text()]
    assert offenders == []
