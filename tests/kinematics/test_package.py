"""lite6cli.kinematics re-exports every public name of its four modules, each loaded on first use."""

from __future__ import annotations

import importlib
import inspect
import subprocess
import sys
from pathlib import Path

import pytest

from lite6cli import kinematics as k

ROOT = Path(__file__).resolve().parents[2]
MODULES = ("rotations", "arm", "profiles", "geometry")


def public_names(module) -> set[str]:
    """Functions, classes and upper-case constants the module defines itself (not imports)."""
    names = set()
    for name, value in vars(module).items():
        if name.startswith("_"):
            continue
        if inspect.isfunction(value) or inspect.isclass(value):
            if value.__module__ == module.__name__:
                names.add(name)
        elif name.isupper() and isinstance(value, (int, float, tuple)):
            names.add(name)
    return names


def test_all_is_every_public_name_of_the_four_modules():
    defined = set()
    for m in MODULES:
        defined |= public_names(importlib.import_module(f"lite6cli.kinematics.{m}"))
    assert set(k.__all__) == defined
    for name in ("Circle", "circle_through", "arc_percent", "fk", "ik", "Trapezoid", "rpy_to_matrix"):
        assert name in k.__all__


@pytest.mark.parametrize("module", MODULES)
def test_each_name_is_the_object_its_module_defines(module):
    mod = importlib.import_module(f"lite6cli.kinematics.{module}")
    for name in public_names(mod):
        assert getattr(k, name) is getattr(mod, name)


def test_unknown_names_raise_attribute_error():
    with pytest.raises(AttributeError, match="no_such_name"):
        k.no_such_name  # noqa: B018
    with pytest.raises(ImportError):
        exec("from lite6cli.kinematics import no_such_name", {})


def test_star_import_and_dir_list_every_name():
    code = "from lite6cli.kinematics import *; import lite6cli.kinematics as k; print(sorted(set(k.__all__) - set(dir())), sorted(set(k.__all__) - set(dir(k))))"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["[]", "[]"]
