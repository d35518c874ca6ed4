"""Reading the control constructs: if, loops, break/continue/stop, variables, procedures, handlers.

Each reader checks its construct the way the action readers check theirs
(every problem at its file:line:column) and compiles it into program.py's
instructions around the steps. Every branch, loop body, procedure and
handler is read, whatever the run will take, so a recipe that validates has
no unchecked part.
"""

from __future__ import annotations

import os
from dataclasses import replace
from typing import TYPE_CHECKING

from . import fields as F
from .expr import READS, Expr, ExprError, compile_cond, compile_expr
from .loader import Map, Node, Scalar, Seq, flag, kind_of
from .model import Mark
from .program import (
    Assign,
    Branch,
    CycleEnd,
    Dyn,
    Event,
    Jump,
    LoopInfo,
    LoopNext,
    LoopStart,
    Resume,
    Stop,
    Watch,
)
from .reads import arg_range
from .steps import level, pin

if TYPE_CHECKING:
    from .validate import Expander, Frame, RecipeFile

BARE = ("break", "continue", "stop", "resume", "recover")  # steps that may be written without a value
SETS = ("set_var", "count", "read")
HANDLERS = ("on_error", "finally", "on", "stop_when", "unattended", "max_resumes")
# on_error's `resume` at one step, in a row (until that step finishes): then the error stands
# (recipes/README.md, handlers). A step that always fails is tried this often, never for ever.
DEFAULT_MAX_RESUMES = 3
MOST_RESUMES = 1000  # the most max_resumes: may say (the run's own limit, runner.MAX_RESUMES)
PIN_READS = {"controller_input": ("controller", True), "tool_input": ("tool", True),
             "controller_output": ("controller", False), "tool_output": ("tool", False)}


def mark_key(mark: Mark) -> str:
    """A place as a store key that does not depend on the working directory (checkpoints)."""
    return f"{os.path.basename(mark.file)}:{mark.line}:{mark.column}"


class LoopContext:
    """The jumps a loop's `break` and `continue` leave to patch."""

    def __init__(self) -> None:
        self.breaks: list[Jump] = []
        self.continues: list[Jump] = []

    def close_iteration(self, out: list) -> None:
        for jump in self.continues:
            jump.target = len(out)
        self.continues = []


# -- what a recipe sets, and what a step uses -------------------------------------------------------
def assigned_names(root: Map) -> dict[str, Scalar]:
    """Every name a step in this file sets (set_var, count, read ... as:), in any branch or handler."""
    found: dict[str, Scalar] = {}
    stack: list[Node] = [root.get(k) for k in ("steps", "procedures", "on_error", "finally", "on") if root.get(k)]
    while stack:
        node = stack.pop()
        if isinstance(node, Seq):
            stack.extend(node.items)
        elif isinstance(node, Map):
            for name, (_, value) in node.entries.items():
                if name == "set_var" and isinstance(value, Map):
                    for var, (vkey, _) in value.entries.items():
                        found.setdefault(var, vkey)
                elif name == "count":
                    target = value.get("name") if isinstance(value, Map) else value
                    if isinstance(target, Scalar) and isinstance(target.value, str):
                        found.setdefault(target.value, target)
                elif name == "read" and isinstance(value, Map) and isinstance(value.get("as"), Scalar):
                    target = value.get("as")
                    if isinstance(target.value, str):
                        found.setdefault(target.value, target)
                else:
                    stack.append(value)
    return {name: key for name, key in found.items() if name.isidentifier()}


def _texts(node: Node):
    stack = [node]
    while stack:
        n = stack.pop()
        if isinstance(n, Scalar):
            if isinstance(n.value, str) and "{" in n.value:
                yield n.value
        elif isinstance(n, Seq):
            stack.extend(n.items)
        else:
            stack.extend(v for _, v in n.entries.values())


def uses_dyn(node: Node | None, scope: dict, cache: dict | None = None) -> bool:
    """Does any {expression} in this node name a run-time variable? (`cache`: names by node, for
    the body of a loop that is read once per iteration.)"""
    if node is None:
        return False
    if cache is not None:
        names = cache.get(id(node))
        if names is None:
            names = cache[id(node)] = _names_in(node)
        return any(type(dict.get(scope, n)) is Dyn for n in names)
    return any(type(dict.get(scope, n)) is Dyn for n in _names_in(node))


def _names_in(node: Node) -> frozenset[str]:
    found: set[str] = set()
    for text in _texts(node):
        i = 0
        while (start := text.find("{", i)) >= 0:
            end = text.find("}", start)
            if end < 0:
                break
            try:
                found.update(n for n, _ in compile_expr(text[start + 1:end]).names)
            except ExprError:
                pass
            i = end + 1
    return frozenset(found)


# -- conditions and values -------------------------------------------------------------------------
def _source(node: Scalar) -> tuple[str, int]:
    """A condition's text without its braces, and its offset from the node's mark."""
    text = node.value
    base = 1 if node.quoted else 0
    stripped = text.strip()
    if stripped.startswith("{") and stripped.endswith("}"):
        start = text.index("{") + 1
        return text[start:text.rindex("}")], base + start
    return text, base


def expression(x: Expander, frame: Frame, node: Node | None, what: str, boolean: bool) -> Expr | None:
    """A condition (`boolean`) or a value: true/false, a number, or an expression that may read the arm."""
    p = x.problems
    if node is None:
        return None
    if isinstance(node, Scalar) and isinstance(node.value, bool):
        return Expr(node.text, ("num", node.value), ())
    if isinstance(node, Scalar) and isinstance(node.value, (int, float)):
        if boolean:
            p.add(node.mark, f"{what}: a condition is true or false, got {kind_of(node)}")
            return None
        return Expr(node.text, ("num", node.value), ())
    if not (isinstance(node, Scalar) and isinstance(node.value, str)):
        p.add(node.mark, f"{what}: expected {'a condition' if boolean else 'a value'}, got {kind_of(node)}")
        return None
    text, offset = _source(node)
    try:
        expr = compile_cond(text)
    except ExprError as exc:
        F.expression_problem(p, node, offset, exc)
        return None
    ok = True
    for name, pos in expr.names:
        if name in frame.scope.broken:
            return None
        if name not in frame.scope:
            F.expression_problem(p, node, offset, ExprError(f"unknown name '{name}'{F.suggest(name, frame.scope)}",
                                                            pos))
            ok = False
    if expr.calls:
        ok = check_reads(x, node, offset, expr.tree, frame.scope) and ok
    if ok and boolean and expr.kind == "number":
        p.add(node.mark, f"{what}: '{text.strip()}' is a number, not a condition (compare it: {text.strip()} > 0)")
        return None
    return expr if ok else None


def check_reads(x: Expander, node: Scalar, offset: int, tree: tuple, scope: dict) -> bool:
    """Every read's argument known before the run (a number, or names the run does not change) is
    range-checked here, against the table the run uses (reads.arg_range): nothing moves first."""
    ok = True
    stack = [tree]
    while stack:
        t = stack.pop()
        if not isinstance(t, tuple) or not t:
            continue
        allowed = arg_range(t[1]) if t[0] == "call" else None
        if allowed is not None and t[2] and _static(t[2][0], scope):
            try:
                n = Expr("", t[2][0], ()).evaluate(scope)
            except ExprError:
                n = None
            if n is not None and (isinstance(n, bool) or n != int(n) or int(n) not in allowed):
                what = "the pins are" if t[1] in PIN_READS else "expected"
                F.expression_problem(x.problems, node, offset, ExprError(
                    f"{t[1]}({F.show(n)}): {what} {allowed[0]} .. {allowed[-1]}", t[3]))
                ok = False
        stack.extend(c for c in t[1:] if isinstance(c, tuple))
    return ok


def _static(tree: tuple, scope: dict) -> bool:
    """No read and no run-time variable in this part of an expression: its value is known now."""
    stack = [tree]
    while stack:
        t = stack.pop()
        if not isinstance(t, tuple) or not t:
            continue
        if t[0] == "call" or (t[0] == "name" and (t[1] not in scope or type(dict.get(scope, t[1])) is Dyn)):
            return False
        stack.extend(c for c in t[1:] if isinstance(c, tuple))
    return True


# -- if --------------------------------------------------------------------------------------------
def read_if(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """if: {cond:, then: [...], elif: [{cond:, then: [...]}], else: [...]}."""
    p = x.problems
    m = F.mapping(p, node, "if", ("cond", "then"), ("elif", "else"))
    if m is None:
        return
    arms = [(m.get("cond"), m.get("then"))]
    elifs = m.get("elif")
    if elifs is not None:
        if not isinstance(elifs, Seq):
            p.add(elifs.mark, f"elif: expected a list of {{cond:, then:}}, got {kind_of(elifs)}")
        else:
            for item in elifs.items:
                em = F.mapping(p, item, "elif", ("cond", "then"), ())
                if em is not None:
                    arms.append((em.get("cond"), em.get("then")))
    ends: list[Jump] = []
    for i, (cond_node, body) in enumerate(arms):
        cond = expression(x, frame, cond_node, "cond", boolean=True)
        branch = Branch(cond, frame.scope, cond_node.mark if cond_node else key.mark) if cond else None
        if branch is not None:
            x.control(branch)
        x.steps(frame, body)
        if i < len(arms) - 1 or m.get("else") is not None:
            jump = Jump()
            x.control(jump)
            ends.append(jump)
        if branch is not None:
            branch.target = len(x.out)
    x.steps(frame, m.get("else"))
    for jump in ends:
        jump.target = len(x.out)


# -- loops -----------------------------------------------------------------------------------------
def _max(x: Expander, frame: Frame, m: Map, kind: str, key: Scalar) -> tuple[int | None, bool]:
    node = m.get("max")
    if node is None:
        unattended = x.top is not None and flag(x.top.root.get("unattended") or Scalar(key.mark, None, "")) is True
        if unattended:
            x.problems.add(key.mark, f"{kind}: this recipe is marked unattended: every loop that ends on a "
                           "condition needs max: N (the most iterations it may take)")
            return None, False
        return None, True
    got = F.integer(x.problems, node, frame.scope, "max", 1)
    return got, got is not None


def _loop(x: Expander, frame: Frame, key: Scalar, kind: str, body: Node | None, *, cond: Expr | None = None,
          cond_mark: Mark | None = None, before: bool = True, jump_if: bool = False, maximum: int | None = None,
          var: str | None = None, times: Expr | None = None) -> None:
    """The common shape: LoopStart; [test]; LoopNext; body; [CycleEnd]; [test] or jump back."""
    loop_key = f"loop@{mark_key(key.mark)}"
    info = LoopInfo(kind, key.mark, loop_key, maximum, counted=times is not None)
    x.runtime_loops.append(info)
    x.initial[loop_key] = 0
    outermost = x.loop_depth == 0 and x.handler is None
    x.control(LoopStart(loop_key))
    top = len(x.out)
    exits: list = []
    scope = frame.scope.with_name("__loop", Dyn(loop_key, 0))
    if times is not None:
        cond = Expr(times.source, ("<", ("name", "__loop", 0), times.tree, 0), times.names)
        cond_mark, before, jump_if = key.mark, True, False
    if cond is not None and before:
        exits.append(Branch(cond, scope, cond_mark or key.mark, jump_if=jump_if))
        x.control(exits[-1])
    step = LoopNext(info)
    x.control(step)
    inner = frame
    if var is not None:
        var_key = f"{loop_key}:{var}"
        x.initial[var_key] = 0
        step.index_key = var_key
        inner = replace(frame, scope=frame.scope.with_name(var, Dyn(var_key, 0)))
    ctx = LoopContext()
    x.loops.append(ctx)
    x.loop_depth += 1
    saved = x.enter(f"{x.trail[-1] if x.trail else '?'}:{key.mark.line}")
    x.enter((f"{kind} {{}}", loop_key))
    try:
        x.steps(inner, body)
    finally:
        x.leave(saved)
        x.loops.pop()
        x.loop_depth -= 1
    ctx.close_iteration(x.out)
    if outermost:
        x.control(CycleEnd())
    if cond is not None and not before:
        x.control(Branch(cond, scope, cond_mark or key.mark, target=top, jump_if=jump_if))
    else:
        x.control(Jump(top))
    end = len(x.out)
    step.end = end
    for jump in (*exits, *ctx.breaks):
        jump.target = end


def _body_anyway(x: Expander, frame: Frame, body: Node | None) -> None:
    """A loop refused for its header: its body is still checked, as a loop's body (one error per
    fault: its `break` is not also "outside a loop")."""
    x.loops.append(LoopContext())
    try:
        x.steps(frame, body)
    finally:
        x.loops.pop()


def read_while(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """while: {cond:, max:, steps: [...]} (tested before each iteration); until: the same, until true."""
    kind = key.text
    m = F.mapping(x.problems, node, kind, ("cond", "steps"), ("max",))
    if m is None:
        return
    cond = expression(x, frame, m.get("cond"), "cond", boolean=True)
    maximum, ok = _max(x, frame, m, kind, key)
    if cond is None or not ok:
        _body_anyway(x, frame, m.get("steps"))
        return
    _loop(x, frame, key, kind, m.get("steps"), cond=cond, cond_mark=m.get("cond").mark, maximum=maximum,
          jump_if=(kind == "until"))


def read_forever(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """forever: [steps] or {steps: [...], max: N}: until break, stop or an error."""
    if isinstance(node, Seq):
        m = Map(node.mark, {"steps": (key, node)})
    else:
        m = F.mapping(x.problems, node, "forever", ("steps",), ("max",))
        if m is None:
            return
    maximum, ok = _max(x, frame, m, "forever", key)
    if not ok:
        _body_anyway(x, frame, m.get("steps"))
        return
    _loop(x, frame, key, "forever", m.get("steps"), maximum=maximum)


def repeat_at_run_time(x: Expander, frame: Frame, node: Map, key: Scalar) -> None:
    """repeat: {until: cond, max:, as:, steps:} (tested after each iteration), or times: over run-time values."""
    p = x.problems
    m = F.mapping(p, node, "repeat", ("steps",), ("times", "until", "max", "as"))
    if m is None:
        return
    if "times" in m.entries and "until" in m.entries:
        p.add(m.entries["until"][0].mark, "repeat: times: or until:, not both")
        return
    if "times" not in m.entries and "until" not in m.entries:
        p.add(m.mark, "repeat needs 'times' or 'until'")
        return
    var = None
    as_node = m.get("as")
    if as_node is not None:
        var = F.text(p, as_node, "as")
        if var is not None and (not var.isidentifier() or var in frame.scope):
            p.add(as_node.mark, f"as: '{var}' is not a name (letters, digits and _)" if not var.isidentifier()
                  else f"as: '{var}' is already a var or an outer loop variable")
            var = None
    times = cond = None
    if "times" in m.entries:
        times = expression(x, frame, m.get("times"), "times", boolean=False)
        maximum, ok = (None, True) if "max" not in m.entries else _max(x, frame, m, "repeat", key)
    else:
        cond = expression(x, frame, m.get("until"), "until", boolean=True)
        maximum, ok = _max(x, frame, m, "repeat", key)
    if (times is None and cond is None) or not ok:
        _body_anyway(x, frame, m.get("steps"))
        return
    _loop(x, frame, key, "repeat", m.get("steps"), cond=cond, cond_mark=m.get("until").mark if cond else None,
          before=False, jump_if=False, maximum=maximum, var=var, times=times)


def read_break(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    if not (isinstance(node, Scalar) and node.value is None):
        x.problems.add(node.mark, f"{key.text} takes no value, got {kind_of(node)}")
        return
    if not x.loops:
        x.problems.add(key.mark, f"{key.text} outside a loop (a procedure or a called file cannot leave the "
                       "caller's loop)")
        return
    jump = Jump()
    x.control(jump)
    (x.loops[-1].breaks if key.text == "break" else x.loops[-1].continues).append(jump)


def read_stop(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """stop, stop: "message", or stop: {message:, exit: N}: end the recipe here, cleanly."""
    p = x.problems
    message, code, text = "stopped by the recipe", 0, None
    if isinstance(node, Map):
        m = F.mapping(p, node, "stop", (), ("message", "exit"))
        if m is None:
            return
        if m.get("message") is not None:
            message = F.interpolate(p, m.get("message"), frame.scope) if isinstance(m.get("message"), Scalar) \
                else F.text(p, m.get("message"), "message")
            text = m.get("message") if isinstance(m.get("message"), Scalar) else None
        if m.get("exit") is not None:
            code = F.integer(p, m.get("exit"), frame.scope, "exit", 0, 125)
    elif isinstance(node, Scalar) and node.value is not None:
        message, text = F.interpolate(p, node, frame.scope), node
    if message is None or code is None:
        return
    dynamic = text is not None and frame.scope.dynamic and uses_dyn(text, frame.scope)
    x.control(Stop(message, code, key.mark, text if dynamic else None, frame.scope if dynamic else None))


def read_resume(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    if x.handler != "on_error":
        x.problems.add(key.mark, "resume belongs in on_error: (it continues the recipe after a handled error)")
        return
    x.control(Resume(key.mark))


# -- variables -------------------------------------------------------------------------------------
def _target(x: Expander, frame: Frame, node: Node, what: str) -> tuple[str, str] | None:
    """A variable's name and its store key."""
    name = F.text(x.problems, node, what)
    if name is None:
        return None
    if not name.isidentifier():
        x.problems.add(node.mark, f"{what}: '{name}' is not a name (letters, digits and _)")
        return None
    v = dict.get(frame.scope, name)
    if type(v) is not Dyn:
        x.problems.add(node.mark, f"{what}: '{name}' is a loop variable or a procedure parameter, not a variable")
        return None
    return name, v.key


def read_set_var(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """set_var: {name: value, ...}: numbers, true/false or "{expressions}" (which may read the arm)."""
    m = F.mapping(x.problems, node, "set_var")
    if m is None:
        return
    if not m.entries:
        x.problems.add(m.mark, "set_var: name at least one variable (set_var: {parts: 0})")
    for name, (vkey, value) in m.entries.items():
        target = _target(x, frame, vkey, "set_var")
        expr = expression(x, frame, value, f"set_var {name}", boolean=False)
        if target is not None and expr is not None:
            x.control(Assign(target[1], expr, frame.scope, vkey.mark, f"{name} = {expr.source}"))


def read_count(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """count: name (add 1), or {name:, by: N}."""
    by: Expr | None = Expr("1", ("num", 1), ())
    if isinstance(node, Map):
        m = F.mapping(x.problems, node, "count", ("name",), ("by",))
        if m is None or m.get("name") is None:
            return
        name_node = m.get("name")
        if m.get("by") is not None:
            by = expression(x, frame, m.get("by"), "by", boolean=False)
    else:
        name_node = node
    target = _target(x, frame, name_node, "count")
    if target is None or by is None:
        return
    expr = Expr(f"{target[0]} + {by.source}", ("+", ("name", target[0], 0), by.tree, 0), ((target[0], 0),))
    x.control(Assign(target[1], expr, frame.scope, key.mark, f"count {target[0]}"))


READ_KINDS = {"input": ("controller_input", "tool_input", True), "output": ("controller_output", "tool_output", False),
              "analog": ("analog_input", "tool_analog", None)}


def read_read(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """read: {input: {controller: 2}, as: name} (also output:, analog: in volts)."""
    p = x.problems
    m = F.mapping(p, node, "read", ("as",), tuple(READ_KINDS))
    if m is None or m.get("as") is None:
        return
    kinds = [k for k in READ_KINDS if k in m.entries]
    if len(kinds) != 1:
        p.add(m.mark, "read names one of input:, output: or analog:")
        return
    kind = kinds[0]
    io = F.mapping(p, m.get(kind), f"read {kind}", (), ("tool", "controller"))
    target = _target(x, frame, m.get("as"), "as")
    if io is None or target is None:
        return
    controller_read, tool_read, inputs = READ_KINDS[kind]
    if inputs is None:  # analog: two inputs on the controller and on the tool
        sides = [k for k in ("tool", "controller") if k in io.entries]
        if len(sides) != 1:
            p.add(io.mark, "read analog names one of tool: or controller: (0 or 1)")
            return
        number = F.integer(p, io.entries[sides[0]][1], frame.scope, f"{sides[0]} analog input", 0, 1)
        where = None if number is None else (sides[0], number)
    else:
        where = pin(x, frame, io, f"read {kind}", inputs=inputs)
    if where is None:
        return
    fn = controller_read if where[0] == "controller" else tool_read
    expr = Expr(f"{fn}({where[1]})", ("call", fn, (("num", where[1]),), 0), ())
    x.control(Assign(target[1], expr, frame.scope, key.mark, f"{target[0]} = {fn}({where[1]})"))


# -- procedures ------------------------------------------------------------------------------------
def procedures(x: Expander, node: Node | None) -> dict[str, tuple[Scalar, Node]]:
    """procedures: {name: {params: [a, b] or {a: default}, steps: [...]}}, checked when first called."""
    if node is None:
        return {}
    m = F.mapping(x.problems, node, "procedures")
    if m is None:
        return {}
    out = {}
    for name, (key, value) in m.entries.items():
        if not name.isidentifier():
            x.problems.add(key.mark, f"procedure name '{name}' is not a name (letters, digits and _)")
            continue
        if F.mapping(x.problems, value, f"procedure {name}", ("steps",), ("params",)) is not None:
            out[name] = (key, value)
    return out


def _params(x: Expander, name: str, node: Map) -> dict[str, Node | None] | None:
    params = node.get("params")
    if params is None:
        return {}
    if isinstance(params, Seq):
        out: dict[str, Node | None] = {}
        for item in params.items:
            pname = F.text(x.problems, item, "params")
            if pname is not None and pname.isidentifier():
                out[pname] = None
            elif pname is not None:
                x.problems.add(item.mark, f"params: '{pname}' is not a name (letters, digits and _)")
        return out
    if isinstance(params, Map):
        return {k: v for k, (_, v) in params.entries.items()}
    x.problems.add(params.mark, f"params: expected a list of names or a mapping of defaults, got {kind_of(params)}")
    return None


def call_procedure(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """call: name, or call: {procedure: name, vars: {param: value}}: the procedure's steps, inlined here."""
    p = x.problems
    args: Map | None = None
    if isinstance(node, Map):
        m = F.mapping(p, node, "call", ("procedure",), ("vars",))
        if m is None or m.get("procedure") is None:
            return
        name_node = m.get("procedure")
        if m.get("vars") is not None:
            args = F.mapping(p, m.get("vars"), "call vars")
    else:
        name_node = node
    name = F.text(p, name_node, "procedure")
    if name is None:
        return
    if name not in frame.file.procedures:
        p.add(name_node.mark, f"no procedure '{name}' in {frame.file.display}"
              f"{F.suggest(name, frame.file.procedures)}")
        return
    if name in x.procs:
        chain = " -> ".join((*x.procs[x.procs.index(name):], name))
        p.add(name_node.mark, f"procedure '{name}' calls itself ({chain}): procedures are expanded where "
              "they are called, so they cannot recurse")
        return
    pkey, body = frame.file.procedures[name]
    assert isinstance(body, Map)
    params = _params(x, name, body)
    if params is None:
        return
    given = args.entries if args is not None else {}
    for arg, (akey, _) in given.items():
        if arg not in params:
            p.add(akey.mark, f"procedure '{name}' has no parameter '{arg}'{F.suggest(arg, params)}")
    scope = frame.scope
    assigned = assigned_names(Map(body.mark, {"steps": (pkey, body.get("steps") or Seq(body.mark, []))}))
    for param, default in params.items():
        value = given[param][1] if param in given else default
        if value is None:
            p.add(key.mark, f"call {name}: parameter '{param}' needs a value (vars: {{{param}: ...}})")
            continue
        if uses_dyn(value, frame.scope) or param in assigned:
            pk = f"proc@{mark_key(key.mark)}:{param}"
            expr = expression(x, frame, value, f"parameter '{param}'", boolean=False)
            if expr is None:
                continue
            first = F.number(x.problems.__class__(), value, frame.scope, param)
            x.initial[pk] = first if first is not None else 0
            x.control(Assign(pk, expr, frame.scope, key.mark, f"{param} = {expr.source}"))
            scope = scope.with_name(param, Dyn(pk, x.initial[pk]))
        else:
            v = F.number(p, value, frame.scope, f"parameter '{param}'")
            if v is not None:
                scope = scope.with_name(param, v)
    procs, x.procs = x.procs, (*x.procs, name)
    loops, x.loops = x.loops, []
    saved = x.enter(f"{x.trail[-1] if x.trail else '?'}:{key.mark.line}", name)
    outer, p.context = p.context, p.context or f" (in procedure {name}, called from {key.mark.where})"
    try:
        x.steps(replace(frame, scope=scope), body.get("steps"))
    finally:
        x.procs, x.loops, p.context = procs, loops, outer
        x.leave(saved)


# -- handlers and events: the recipe that is run -----------------------------------------------------
def only_at_the_top(x: Expander, rf: RecipeFile) -> None:
    for name in HANDLERS:
        if name in rf.root.entries:
            x.problems.add(rf.root.entries[name][0].mark, f"{name}: only the recipe that is run has handlers "
                           f"and events ({rf.display} is called)")


def _handler(x: Expander, frame: Frame, node: Node, kind: str) -> list:
    kept, x.out = x.out, []
    handler, x.handler = x.handler, kind
    loops, x.loops = x.loops, []
    depth, x.loop_depth = x.loop_depth, 0
    saved = x.enter(kind, kind)
    try:
        x.steps(frame, node)
        return x.out
    finally:
        x.out, x.handler, x.loops, x.loop_depth = kept, handler, loops, depth
        x.leave(saved)


def _watch(x: Expander, frame: Frame, node: Node, what: str) -> tuple[str, int, int] | None:
    m = F.mapping(x.problems, node, what, ("input", "value"), ("steps",) if what == "on" else ())
    if m is None or m.get("input") is None or m.get("value") is None:
        return None
    io = F.mapping(x.problems, m.get("input"), f"{what} input", (), ("tool", "controller"))
    where = pin(x, frame, io, f"{what} input", inputs=True) if io is not None else None
    value = level(x, frame, m.get("value"), "value")
    return None if where is None or value is None else (where[0], where[1], value)


def top_level(x: Expander, frame: Frame) -> dict:
    """on_error:, finally:, on: and stop_when: of the recipe that is run, and unattended:."""
    root, out = frame.file.root, {"units": frame.units}
    handlers = {}
    for kind in ("on_error", "finally"):
        if root.get(kind) is not None:
            handlers[kind] = _handler(x, frame, root.get(kind), kind)
    out["handlers"] = handlers
    events = []
    node = root.get("on")
    if node is not None:
        if not isinstance(node, Seq):
            x.problems.add(node.mark, f"on: expected a list of {{input:, value:, steps:}}, got {kind_of(node)}")
        else:
            for item in node.items:
                got = _watch(x, frame, item, "on")
                if isinstance(item, Map) and item.get("steps") is None:
                    x.problems.add(item.mark, "on needs 'steps'")
                    continue
                if got is not None:
                    events.append(Event(*got, item.mark, _handler(x, frame, item.get("steps"), "on")))
    out["events"] = events
    if root.get("stop_when") is not None:
        got = _watch(x, frame, root.get("stop_when"), "stop_when")
        if got is not None:
            out["stop_input"] = Watch(*got, root.get("stop_when").mark)
    if root.get("unattended") is not None:
        out["unattended"] = bool(F.switch(x.problems, root.get("unattended"), "unattended"))
    if root.get("max_resumes") is not None:
        got = F.integer(x.problems, root.get("max_resumes"), {}, "max_resumes", 0, MOST_RESUMES)
        if got is not None:
            out["max_resumes"] = got
    return out


CONSTRUCTS = {"if": read_if, "while": read_while, "until": read_while, "forever": read_forever,
              "break": read_break, "continue": read_break, "stop": read_stop, "resume": read_resume,
              "set_var": read_set_var, "count": read_count, "read": read_read}
_ = READS  # the reads a condition may call are listed in expr.py
