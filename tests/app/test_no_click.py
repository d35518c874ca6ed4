"""Recipes and the application layer load without Click (only the command tree needs it)."""

from __future__ import annotations

import subprocess
import sys

from ..helpers import ROOT


def loaded_after(code: str) -> set[str]:
    probe = f"import sys\n{code}\nprint(' '.join(sorted(sys.modules)))"
    r = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert r.returncode == 0, r.stderr
    return set(r.stdout.split())


def test_loading_and_validating_a_recipe_imports_no_click():
    mods = loaded_after("from lite6cli.recipe.validate import load_plan\n"
                        "plan = load_plan('recipes/pick_and_place.yaml')\nassert plan.steps")
    assert "lite6cli.recipe.validate" in mods and "lite6cli.app.settings" in mods
    assert "click" not in mods
    assert not {m for m in mods if m == "lite6cli.cli" or m.startswith("lite6cli.cli.")}


def test_the_application_layer_imports_no_click():
    mods = loaded_after("import lite6cli.app.env, lite6cli.app.output, lite6cli.app.outcome, "
                        "lite6cli.app.values, lite6cli.app.settings, lite6cli.app.pins, lite6cli.app.connect")
    assert "click" not in mods and "prompt_toolkit" not in mods
