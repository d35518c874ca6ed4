"""Layering and start-up contracts: the codec is pure, `--help` stays light, CI runs README's command."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
HEAVY = ("numpy", "rich", "click", "prompt_toolkit", "yaml", "socket")


def imported_modules(code: str) -> set[str]:
    r = subprocess.run([sys.executable, "-X", "importtime", "-c", code], capture_output=True, text=True,
                       cwd=ROOT, timeout=60)
    assert r.returncode == 0, r.stderr
    names = set()
    for line in r.stderr.splitlines():
        m = re.match(r"import time:\s+\d+ \|\s+\d+ \|(\s*)(\S+)", line)
        if m:
            names.add(m.group(2).split(".")[0])
    return names


def test_protocol_imports_nothing_heavy():
    mods = imported_modules("import lite6cli.protocol, lite6cli.protocol.describe")
    assert "lite6cli" in mods  # the measurement works
    assert not mods & set(HEAVY), mods & set(HEAVY)


def startup_modules(*args: str) -> set[str]:
    code = f"import sys; sys.argv=['lite6', *{list(args)!r}]; from lite6cli.cli import main; main()"
    r = subprocess.run([sys.executable, "-X", "importtime", "-c", code], capture_output=True, text=True,
                       cwd=ROOT, timeout=60)
    assert r.returncode == 0
    return {m.group(1).split(".")[0] for m in re.finditer(r"\|\s*([\w.]+)\s*$", r.stderr, re.M)}


def test_help_imports_click_but_nothing_heavy():
    mods = startup_modules("--help")
    assert "click" in mods
    assert not mods & {"numpy", "rich", "prompt_toolkit", "yaml", "matplotlib"}


def test_version_does_not_even_import_click():
    mods = startup_modules("--version")
    assert "lite6cli" in mods and "click" not in mods


def _readme_commands() -> list[str]:
    text = (ROOT / "README.md").read_text()
    section = re.search(r"#+\s*Quick start.*?\n(.*?)(?=\n#+\s|\Z)", text, re.S | re.I).group(1)
    blocks = re.findall(r"```[a-z]*\n(.*?)```", section, re.S)
    return [ln.strip() for b in blocks for ln in b.splitlines() if ln.strip() and not ln.startswith("#")]


def test_readme_quick_start_is_two_commands_and_ci_runs_the_second():
    cmds = _readme_commands()
    assert len(cmds) == 2
    assert "pytest" in cmds[1]
    ci = [ln.strip() for ln in (ROOT / ".ci" / "run").read_text().splitlines()
          if ln.strip() and not ln.lstrip().startswith("#")]
    assert cmds[1] in ci


# The package DAG (docs/ARCHITECTURE.md §1): who may import whom. A layer is the first name
# under lite6cli/ (a package, or a root module such as errors.py). Each edge is checked for every
# import in the tree: module-level, inside functions and under TYPE_CHECKING alike.
ROOT_HELPERS = {"errors", "records", "paths"}
ALLOWED = {
    "errors": set(),
    "records": set(),
    "paths": {"errors"},
    "protocol": {"errors", "records"},
    "kinematics": {"protocol.units"},
    "client": {"protocol", "errors", "records", "kinematics.geometry"},
    "sim": {"protocol", "kinematics", "errors", "records", "paths"},
    "app": {"protocol", "client", "errors", "records", "paths", "kinematics.geometry"},
    "cli": {"app", "client", "protocol", "errors", "records", "paths", "plot"},
    "repl": {"app", "client", "protocol", "errors", "records", "paths", "cli.main",
             "recipe.vocabulary", "recipe.vocab"},  # the tree, by design; :record writes recipe steps
    "recipe": {"app", "client", "protocol", "kinematics", "errors", "records", "paths", "plot"},
    # pictures below the front ends: `plot` and `recipe plot` draw with it (matplotlib, lazily)
    "plot": {"app", "kinematics", "errors", "records"},
    "gcode": {"app", "client", "protocol", "kinematics.geometry", "errors", "records"},
    "__init__": set(),
    "__main__": {"cli"},
}
# Single modules with one more edge each, by design.
EXTRA = {
    "app.connect": {"sim.embedded"},  # the composition root: opens the embedded simulator for `sim`
    "app.rehearse": {"sim.embedded"},  # a check-only move's path, rehearsed on a throwaway simulator
    "cli.commands.sim": {"sim"},  # the `sim` verb serves, resets and inspects the simulator
    "cli.commands.shell": {"repl"},
    "cli.commands.run": {"recipe"},
    "cli.commands.recipe": {"recipe"},
    "cli.commands.gcode": {"gcode"},  # the verb that starts the G-code front end
    "recipe.simcheck": {"sim.embedded"},  # the throwaway rehearsal of `recipe check`
}


def _module_name(path: Path) -> str:
    rel = path.relative_to(ROOT / "lite6cli").with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__" and len(parts) > 1:
        parts.pop()
    return ".".join(parts)


def _is_module(dotted: str) -> bool:
    base = ROOT / "lite6cli" / Path(*dotted.split("."))
    return base.with_suffix(".py").exists() or (base / "__init__.py").exists()


def _imports(path: Path):
    """(line, imported module relative to lite6cli) for every lite6cli import in the file."""
    import ast

    name = _module_name(path)
    package = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("lite6cli."):
                    yield node.lineno, alias.name[len("lite6cli."):]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[:len(package) - node.level + 1] if node.level > 1 else package
                module = ".".join([*base, *([node.module] if node.module else [])])
            elif node.module and node.module.startswith("lite6cli"):
                module = node.module[len("lite6cli."):] if "." in node.module else ""
            else:
                continue
            for alias in node.names:
                sub = f"{module}.{alias.name}" if module else alias.name
                yield node.lineno, sub if _is_module(sub) else module


def _within(target: str, allowed: set[str]) -> bool:
    return any(target == a or target.startswith(a + ".") for a in allowed)


def layering_violations() -> list[str]:
    bad: list[str] = []
    for path in sorted((ROOT / "lite6cli").rglob("*.py")):
        name = _module_name(path)
        layer = name.split(".")[0]
        allowed = ALLOWED[layer] | {layer} | set().union(*(v for k, v in EXTRA.items() if _within(name, {k})))
        for line, target in _imports(path):
            edge = f"lite6cli/{path.relative_to(ROOT / 'lite6cli')}:{line} {name} -> {target}"
            if target and not _within(target, allowed) and edge not in bad:
                bad.append(edge)
    return bad


def test_every_layer_exists_in_the_contract():
    layers = {_module_name(p).split(".")[0] for p in (ROOT / "lite6cli").rglob("*.py")}
    assert layers <= set(ALLOWED), layers - set(ALLOWED)


def test_imports_follow_the_layers():
    bad = layering_violations()
    assert not bad, "imports against the layers (docs/ARCHITECTURE.md §1):\n" + "\n".join(bad)


def test_the_layering_check_sees_lazy_and_relative_imports(tmp_path):
    """The scanner itself: a function-level relative import of a higher layer is found."""
    probe = ROOT / "lite6cli" / "protocol" / "_layering_probe.py"
    probe.write_text("def f():\n    from ..cli import main\n")
    try:
        assert any("protocol._layering_probe -> cli.main" in b for b in layering_violations())
    finally:
        probe.unlink()
