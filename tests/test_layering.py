"""Layering and start-up contracts: the codec is pure, `--help` stays light, CI runs README's command."""

from __future__ import annotations

import ast
import functools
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
    assert "pytest" in cmds[1] and "-n auto" in cmds[1]  # in parallel, locally and in CI alike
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
    "kinematics": {"protocol.units", "records"},  # records: the scene's values without dataclasses
    "client": {"protocol", "errors", "records", "kinematics.geometry"},
    "sim": {"protocol", "kinematics", "errors", "records", "paths"},
    "app": {"protocol", "client", "errors", "records", "paths", "kinematics.geometry",
            "kinematics.keepout",  # the keep-out check every front end runs (lazily: numpy)
            "kinematics.sweeps"},  # and the paths of streams, velocities and playbacks it checks
    "cli": {"app", "client", "protocol", "errors", "records", "paths", "plot"},
    "repl": {"app", "client", "protocol", "errors", "records", "paths", "cli.main",
             "recipe.vocabulary", "recipe.vocab"},  # the tree, by design; :record writes recipe steps
    "recipe": {"app", "client", "protocol", "kinematics", "errors", "records", "paths", "plot"},
    # pictures below the front ends: `plot` and `recipe plot` draw with it (matplotlib, lazily)
    "plot": {"app", "kinematics", "errors", "records", "paths"},  # paths: a picture is written 0600
    "gcode": {"app", "client", "protocol", "kinematics.geometry", "errors", "records",
              "recipe.simcheck"},
    # the Python API: a front end for scripts (docs/API.md); it runs recipes through the runner
    "api": {"app", "client", "protocol", "kinematics", "recipe", "errors", "records", "paths"},
    "ansible": {"api"},  # the Ansible collection's modules: thin over the Python API (`import lite6cli`)
    "__init__": {"api"},  # PEP 562: the API's names, loaded on first use
    "__main__": {"cli"},
}
# Single modules with one more edge each, by design.
EXTRA = {
    "app.connect": {"sim.embedded"},  # the composition root: opens the embedded simulator for `sim`
    "app.rehearse": {"sim.embedded"},  # a check-only move's path, rehearsed on a throwaway simulator
    # the admin channel's client side (no model, no numpy) and the rule for a simulator's name
    "app.simadmin": {"sim.admin_client", "sim.store"},
    # a playback's samples from a simulator's admin port, for the keep-out check (no model, no numpy)
    "app.trajectory": {"sim.admin_client"},
    "cli.commands.sim": {"sim"},  # the `sim` verb serves, resets and inspects the simulator
    "cli.commands.shell": {"repl"},
    "cli.commands.run": {"recipe"},
    "cli.commands.recipe": {"recipe"},
    "cli.commands.view": {"recipe"},  # `lite6 view RECIPE` draws the rehearsal
    "cli.commands.gcode": {"gcode"},  # the verb that starts the G-code front end
    "recipe.simcheck": {"sim.embedded"},  # the throwaway rehearsal of `recipe check`
}


# Inside a package (docs/ARCHITECTURE.md §1, "Inside the packages"): a verb imports no sibling verb;
# the one verb in two files is `sim`, whose `input|object|guide|script` subcommands are sim_inputs.py.
VERB_PARTS = {"cli.commands.sim": {"cli.commands.sim_inputs"}}
# Commands started as processes, not imported (module -> the `python -m lite6cli` words it runs).
PROCESS_EDGES = {"app.simhost": "sim serve", "app.jobs": "job exec",  # the background simulator; a detached run
                 # the Ansible module's job: `run --detach`, `job status|stop` (a job outlives the task)
                 "ansible.ansible_collections.lite6.arm.plugins.modules.lite6_recipe": "--json"}
SRC = ROOT / "lite6cli"


def _module_name(path: Path, src: Path = SRC) -> str:
    rel = path.relative_to(src).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__" and len(parts) > 1:
        parts.pop()
    return ".".join(parts)


@functools.cache
def _parsed(path: Path) -> ast.Module:
    """A file's syntax tree, parsed once per run (every rule walks every file)."""
    return ast.parse(path.read_text(), str(path))


@functools.cache
def _is_module(dotted: str, src: Path = SRC) -> bool:
    base = src / Path(*dotted.split("."))
    return base.with_suffix(".py").exists() or (base / "__init__.py").exists()


@functools.cache
def _imports(path: Path, src: Path = SRC) -> tuple[tuple[int, str], ...]:
    """(line, imported module relative to lite6cli) for every lite6cli import in the file."""
    return tuple(_scan_imports(path, src))


def _scan_imports(path: Path, src: Path):
    name = _module_name(path, src)
    package = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
    for node in ast.walk(_parsed(path)):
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
                yield node.lineno, sub if _is_module(sub, src) else module
        elif isinstance(node, ast.Call) and _dynamic_import(node) is not None:
            yield node.lineno, _dynamic_import(node)


def _dynamic_import(call: ast.Call) -> str | None:
    """`importlib.import_module("lite6cli.x.y")` (or an f-string starting so): the module, as far
    as the string says it (`f"lite6cli.cli.commands.{verb}"` is `cli.commands`)."""
    f = call.func
    if not (isinstance(f, ast.Name) and f.id == "import_module"
            or isinstance(f, ast.Attribute) and f.attr == "import_module") or not call.args:
        return None
    arg = call.args[0]
    parts = arg.values if isinstance(arg, ast.JoinedStr) else [arg]
    head = parts[0].value if parts and isinstance(parts[0], ast.Constant) and isinstance(parts[0].value, str) else ""
    if not head.startswith("lite6cli."):
        return None  # relative to __name__ (inside the package), or not ours
    text = head[len("lite6cli."):]
    return text if len(parts) == 1 else text.rpartition(".")[0]


def _within(target: str, allowed: set[str]) -> bool:
    return any(target == a or target.startswith(a + ".") for a in allowed)


def _sources(src: Path) -> list[Path]:
    return sorted(src.rglob("*.py"))


def _where(path: Path, line: int, src: Path) -> str:
    return f"lite6cli/{path.relative_to(src)}:{line}"


def layering_violations(src: Path = SRC) -> list[str]:
    bad: list[str] = []
    for path in _sources(src):
        name = _module_name(path, src)
        layer = name.split(".")[0]
        allowed = ALLOWED[layer] | {layer} | set().union(*(v for k, v in EXTRA.items() if _within(name, {k})))
        for line, target in _imports(path, src):
            edge = f"{_where(path, line, src)} {name} -> {target}"
            if target and not _within(target, allowed) and edge not in bad:
                bad.append(edge)
    return bad


def verb_violations(src: Path = SRC) -> list[str]:
    """Imports of one cli/commands/ module by another: shared parts belong in cli/options.py or app/."""
    bad: list[str] = []
    for path in _sources(src / "cli" / "commands"):
        name = _module_name(path, src)
        if name == "cli.commands":
            continue
        for line, target in _imports(path, src):
            sibling = target.startswith("cli.commands.") and not _within(name, {target})
            if sibling and not _within(target, VERB_PARTS.get(name, set())):
                bad.append(f"{_where(path, line, src)} {name} -> {target}")
    return bad


def e402_violations(src: Path = SRC) -> list[str]:
    """`noqa: E402` hides an import below code: the sign of a cycle worked around, not removed."""
    return [f"{_where(p, n, src)}" for p in _sources(src)
            for n, text in enumerate(p.read_text().splitlines(), 1) if "noqa: E402" in text]


def _sim_classes(src: Path) -> dict[str, ast.ClassDef]:
    """Every class defined under sim/, by name."""
    return {node.name: node for path in _sources(src / "sim")
            for node in ast.walk(_parsed(path)) if isinstance(node, ast.ClassDef)}


def _names(expr: ast.AST | None) -> set[str]:
    """The names an expression mentions (a quoted annotation's words too)."""
    if expr is None:
        return set()
    found = set()
    for n in ast.walk(expr):
        if isinstance(n, ast.Name):
            found.add(n.id)
        elif isinstance(n, ast.Constant) and isinstance(n.value, str):
            found |= set(re.findall(r"\w+", n.value))
    return found


def _interface(cls: ast.ClassDef, classes: set[str]) -> set[str]:
    """A sim/ class's interface: the public names its body defines (methods, properties,
    constants) and the attributes `__init__` sets to plain data. An attribute holding another
    simulator object (`self.controller = Controller(...)`) is its inside, not its interface."""
    names: set[str] = set()
    for item in cls.body:
        if isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef)) and not item.name.startswith("_"):
            names.add(item.name)
        elif isinstance(item, (ast.Assign, ast.AnnAssign)):
            targets = item.targets if isinstance(item, ast.Assign) else [item.target]
            names |= {t.id for t in targets if isinstance(t, ast.Name)}
        if isinstance(item, ast.FunctionDef) and item.name == "__init__":
            inner = classes | {a.arg for a in item.args.args + item.args.kwonlyargs if _names(a.annotation) & classes}
            for node in ast.walk(item):
                if isinstance(node, (ast.Assign, ast.AnnAssign)):
                    targets = node.targets if isinstance(node, ast.Assign) else [node.target]
                    for t in targets:
                        if (isinstance(t, ast.Attribute) and isinstance(t.value, ast.Name) and t.value.id == "self"
                                and not t.attr.startswith("_") and not _names(node.value) & inner):
                            names.add(t.attr)
    return names


def _reaches(path: Path, src: Path, tree: ast.Module, makers: dict[str, str],
             interfaces: dict[str, set[str]]) -> list[str]:
    """sim_reach_violations in one module: `makers` are the names that make simulator objects
    (name -> the sim/ class it makes)."""
    for node in ast.walk(tree):  # local functions that return a simulator object
        if isinstance(node, ast.FunctionDef) and _names(node.returns) & set(makers):
            makers[node.name] = makers[min(_names(node.returns) & set(makers))]
    held: dict[str, str] = {}  # local names holding one -> its class
    attrs: dict[str, str] = {}  # self.<attr> holding one -> its class

    def sim_class(expr: ast.AST | None) -> str | None:
        if isinstance(expr, ast.Name):
            return held.get(expr.id)
        if isinstance(expr, ast.Attribute) and isinstance(expr.value, ast.Name) and expr.value.id == "self":
            return attrs.get(expr.attr)
        return None

    def made(expr: ast.AST | None) -> str | None:
        if isinstance(expr, ast.Call):
            f = expr.func
            if isinstance(f, ast.Name) and f.id in makers:
                return makers[f.id]
            if isinstance(f, ast.Attribute) and isinstance(f.value, ast.Name) and f.value.id in makers:
                return makers[f.value.id]  # EmbeddedSim.throwaway(...)
        return sim_class(expr)

    def bind(target: ast.AST | None, cls: str | None) -> None:
        if cls is None:
            return
        if isinstance(target, ast.Name):
            held[target.id] = cls
        elif isinstance(target, ast.Attribute) and isinstance(target.value, ast.Name) and target.value.id == "self":
            attrs[target.attr] = cls

    def annotated(annotation: ast.AST | None) -> str | None:
        named = _names(annotation) & set(makers)
        return makers[min(named)] if named else None

    for _ in range(3):  # a few rounds: `self.sim = sim` after `sim: EmbeddedSim`
        for node in ast.walk(tree):
            if isinstance(node, ast.arg):
                bind(ast.Name(node.arg), annotated(node.annotation))
            elif isinstance(node, ast.AnnAssign):
                bind(node.target, annotated(node.annotation) or made(node.value))
            elif isinstance(node, ast.withitem):
                bind(node.optional_vars, made(node.context_expr))
            elif isinstance(node, ast.Assign):
                pairs = [(t, node.value) for t in node.targets]
                while pairs:
                    target, value = pairs.pop()
                    if isinstance(target, ast.Tuple) and isinstance(value, ast.Tuple):
                        pairs += list(zip(target.elts, value.elts))
                    else:
                        bind(target, made(value))
    bad: list[str] = []
    for node in ast.walk(tree):
        cls = sim_class(node.value) if isinstance(node, ast.Attribute) else None
        if cls is not None and node.attr not in interfaces[cls]:
            bad.append(f"{_where(path, node.lineno, src)} {ast.unparse(node)}: not {cls}'s interface")
    return bad


def sim_reach_violations(src: Path = SRC) -> list[str]:
    """Above sim/, a simulator object is used only through its class's interface (_interface):
    `sim.now`, `sim.run_for(...)`, never `sim.controller...` (docs/ARCHITECTURE.md §1).

    A value counts as a simulator object when it is annotated with, or made by calling, a sim/
    class imported here (or a sim/ function or local function annotated to return one);
    `self.x = <such>` too.
    """
    classes = _sim_classes(src)
    interfaces = {name: _interface(c, set(classes)) for name, c in classes.items()}
    returns = {node.name: min(_names(node.returns) & set(classes))
               for path in _sources(src / "sim") for node in ast.walk(_parsed(path))
               if isinstance(node, ast.FunctionDef) and _names(node.returns) & set(classes)}
    bad: list[str] = []
    for path in _sources(src):
        if _module_name(path, src).split(".")[0] == "sim":
            continue
        tree = _parsed(path)
        makers: dict[str, str] = {}  # names bound here to a sim/ class, or a sim/ function returning one
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module and "sim" in node.module.split("."):
                for a in node.names:
                    if a.name in classes or a.name in returns:
                        makers[a.asname or a.name] = a.name if a.name in classes else returns[a.name]
        if makers:
            bad += _reaches(path, src, tree, makers, interfaces)
    return bad


def _runtime_imports(path: Path, src: Path):
    """_imports without those under `if TYPE_CHECKING:` (annotations: never run)."""
    tree = _parsed(path)
    typing_only = {n.lineno for block in ast.walk(tree) if isinstance(block, ast.If)
                   and "TYPE_CHECKING" in ast.unparse(block.test)
                   for stmt in block.body for n in ast.walk(stmt) if hasattr(n, "lineno")}
    return [(line, target) for line, target in _imports(path, src) if line not in typing_only]


def import_cycles(src: Path = SRC) -> list[list[str]]:
    """Modules that import each other at run time, at module level or inside functions alike (a
    lazy import only hides a cycle): the strongly connected parts of the import graph."""
    graph: dict[str, set[str]] = {}
    for path in _sources(src):
        graph.setdefault(_module_name(path, src), set()).update(t for _, t in _runtime_imports(path, src) if t)

    def module(target: str) -> str:
        while target and target not in graph:  # `from .x import name`: the module x
            target = target.rpartition(".")[0]
        return target

    edges = {m: {module(t) for t in ts} - {"", m} for m, ts in graph.items()}
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(v: str) -> None:  # Tarjan's algorithm
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in sorted(edges[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            part = []
            while True:
                w = stack.pop()
                part.append(w)
                if w == v:
                    break
            if len(part) > 1:
                found.append(sorted(part))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return sorted(found)


def process_edges(src: Path = SRC) -> dict[str, str]:
    """Modules that start `python -m lite6cli WORDS...`: an edge at run time that no import shows."""
    found: dict[str, str] = {}
    for path in _sources(src):
        for node in ast.walk(_parsed(path)):
            if isinstance(node, (ast.List, ast.Tuple)):
                words = [e.value if isinstance(e, ast.Constant) else None for e in node.elts]
                for i in range(len(words) - 1):
                    if words[i] == "-m" and words[i + 1] == "lite6cli":
                        verb = [w for w in words[i + 2:i + 4] if isinstance(w, str)]
                        found[_module_name(path, src)] = " ".join(verb)
    return found


def test_every_layer_exists_in_the_contract():
    layers = {_module_name(p).split(".")[0] for p in SRC.rglob("*.py")}
    assert layers <= set(ALLOWED), layers - set(ALLOWED)


def test_imports_follow_the_layers():
    bad = layering_violations()
    assert not bad, "imports against the layers (docs/ARCHITECTURE.md §1):\n" + "\n".join(bad)


def test_no_verb_imports_a_sibling_verb():
    bad = verb_violations()
    assert not bad, "verbs importing verbs (shared parts go to cli/options.py or app/):\n" + "\n".join(bad)


def test_no_import_is_hidden_below_code():
    bad = e402_violations()
    assert not bad, "`noqa: E402` in the package (a cycle worked around):\n" + "\n".join(bad)


def test_nothing_above_sim_reaches_into_the_simulator():
    bad = sim_reach_violations()
    assert not bad, "simulator internals used from above sim/ (docs/ARCHITECTURE.md §1):\n" + "\n".join(bad)


def test_no_import_cycles_even_lazy_ones():
    assert import_cycles() == []


def test_process_edges_are_the_listed_ones():
    assert process_edges() == PROCESS_EDGES
    text = (ROOT / "docs/ARCHITECTURE.md").read_text()
    for module, words in PROCESS_EDGES.items():
        assert f"`{module.replace('.', '/')}.py`" in text and f"`-m lite6cli {words}`" in text


# -- the checks themselves, on a planted tree (a copy: the source tree is never written) ---------

def _tree(tmp_path: Path, files: dict[str, str]) -> Path:
    src = tmp_path / "lite6cli"
    for rel, text in files.items():
        for parent in Path(rel).parents:
            if str(parent) != ".":
                (src / parent / "__init__.py").parent.mkdir(parents=True, exist_ok=True)
                (src / parent / "__init__.py").touch()
        (src / rel).write_text(text)
    return src


def test_the_layering_check_sees_lazy_and_relative_imports(tmp_path):
    """The scanner itself: a function-level relative import of a higher layer is found."""
    src = _tree(tmp_path, {"protocol/_probe.py": "def f():\n    from ..cli import main\n", "cli/main.py": ""})
    assert layering_violations(src) == ["lite6cli/protocol/_probe.py:2 protocol._probe -> cli.main"]


def test_the_layering_check_sees_an_import_by_name(tmp_path):
    src = _tree(tmp_path, {"protocol/_probe.py": "import importlib\n"
                                                 "def f(v):\n    return importlib.import_module(f'lite6cli.cli.{v}')\n",
                           "cli/main.py": ""})
    assert layering_violations(src) == ["lite6cli/protocol/_probe.py:3 protocol._probe -> cli"]


def test_the_verb_check_sees_a_verb_importing_a_verb(tmp_path):
    src = _tree(tmp_path, {"cli/commands/move.py": "X = 1\n",
                           "cli/commands/traj.py": "def f():\n    from .move import X\n",
                           "cli/commands/pause.py": "from lite6cli.cli.commands import move\n",
                           "cli/options.py": "", "cli/commands/ok.py": "from ..options import Y\n"})
    assert verb_violations(src) == ["lite6cli/cli/commands/pause.py:1 cli.commands.pause -> cli.commands.move",
                                    "lite6cli/cli/commands/traj.py:2 cli.commands.traj -> cli.commands.move"]


def test_the_e402_check_sees_a_hidden_import(tmp_path):
    src = _tree(tmp_path, {"cli/a.py": "X = 1\nfrom .b import Y  # noqa: E402\n", "cli/b.py": "Y = 2\n"})
    assert e402_violations(src) == ["lite6cli/cli/a.py:2"]


def test_the_reach_check_sees_chains_into_a_simulator(tmp_path):
    src = _tree(tmp_path, {
        "sim/model.py": "class Controller:\n    pass\n",
        "sim/embedded.py": "from .model import Controller\nclass EmbeddedSim:\n    def advance(self): ...\n"
                           "    @property\n    def now(self): ...\n    def __init__(self):\n"
                           "        self.controller = Controller()\n        self.name = 'check'\n",
        "recipe/simcheck.py": (
            "from ..sim.embedded import EmbeddedSim\n"
            "def make() -> EmbeddedSim:\n    return EmbeddedSim()\n"
            "def ok(sim: EmbeddedSim):\n    sim.advance()\n    return sim.now, sim.name\n"
            "def chain(sim: EmbeddedSim):\n    sim.controller.s.io = 1\n"
            "def made():\n    s = make()\n    return s.clock\n"
            "class C:\n    def __init__(self, sim: EmbeddedSim):\n        self.result, self.sim = 0, sim\n"
            "    def f(self):\n        return self.sim.controller.scheduled, self.result.x.y\n"),
    })
    assert sorted(b.split(" ", 1)[1] for b in sim_reach_violations(src)) == [
        "s.clock: not EmbeddedSim's interface",
        "self.sim.controller: not EmbeddedSim's interface",
        "sim.controller: not EmbeddedSim's interface",
    ]


def test_the_cycle_check_sees_a_lazy_cycle_and_not_a_typing_one(tmp_path):
    src = _tree(tmp_path, {"repl/completer.py": "from .meta import META\n",
                           "repl/meta.py": "META = {}\ndef f():\n    from .completer import x\n",
                           "repl/session.py": "from .link import Link\n",
                           "repl/link.py": "TYPE_CHECKING = False\nif TYPE_CHECKING:\n    from .session import S\n"})
    assert import_cycles(src) == [["repl.completer", "repl.meta"]]


def test_the_process_edge_check_sees_an_argv(tmp_path):
    src = _tree(tmp_path, {"app/host.py": "import sys\nARGV = [sys.executable, '-m', 'lite6cli', 'sim', 'serve']\n"})
    assert process_edges(src) == {"app.host": "sim serve"}


def architecture_unnamed(src: Path = SRC, doc: Path = ROOT / "docs/ARCHITECTURE.md") -> list[str]:
    """Modules docs/ARCHITECTURE.md §1's module table does not name (in its package's row, as
    `name`, or a folder given as a pattern such as `vocab/<family>.py`)."""
    text = doc.read_text()
    table = text[text.index("| package | modules |"):]
    rows = {}
    for line in table.splitlines()[2:]:
        if not line.startswith("| `"):
            break
        package, modules = line.strip("|").split("|", 1)
        rows[package.strip().strip("`").rstrip("/")] = modules
    missing = []
    for path in _sources(src):
        if path.name == "__init__.py":
            continue
        folder = "/".join(("lite6cli", *path.relative_to(src).parent.parts)) if path.parent == src else \
            "/".join(path.relative_to(src).parent.parts)
        row, sub = rows.get(folder), ""
        while row is None and "/" in folder:  # a subfolder written as a pattern in its parent's row
            folder, _, last = folder.rpartition("/")
            sub = f"{last}/" + sub
            row = rows.get(folder)
        named = row is not None and (f"`{sub}<" in row if sub else (f"`{path.stem}`" in row or "`<" in row))
        if not named:
            missing.append(str(path.relative_to(src.parent)))
    return missing


def test_architecture_names_every_module():
    missing = architecture_unnamed()
    assert not missing, f"docs/ARCHITECTURE.md §1's module table does not name: {missing}"


def test_the_module_table_check_sees_an_unnamed_module(tmp_path):
    src = _tree(tmp_path, {"app/env.py": "", "app/new.py": "", "recipe/vocab/wait.py": "", "sim/handlers/x.py": "",
                           "errors.py": ""})
    doc = tmp_path / "table.txt"
    doc.write_text("| package | modules |\n|---|---|\n| `lite6cli/` | `errors` |\n| `app/` | `env` |\n"
                   "| `recipe/` | `vocab/<family>.py` |\n| `sim/` | `model` |\n\nImports point down.\n")
    assert architecture_unnamed(src, doc) == ["lite6cli/app/new.py", "lite6cli/sim/handlers/x.py"]
