"""What the lite6.arm modules share: their common options, the connection, failures.

Each module is thin over lite6's Python API (`import lite6cli`); a lite6 error fails the task
with lite6's message, its exit code (docs/DESIGN.md §3) and its hint.
"""

from __future__ import annotations

from typing import Any

COMMON_ARGS: dict[str, dict[str, Any]] = {
    "target": {"type": "str", "required": True},
    "serial": {"type": "str"},
    "timeout": {"type": "float", "default": 3.0},
}


def argument_spec(**own: dict[str, Any]) -> dict[str, dict[str, Any]]:
    return {**COMMON_ARGS, **own}


def lite6_api(module: Any) -> Any:
    """The lite6cli package, or the task fails saying where it is missing."""
    try:
        import lite6cli
    except ImportError:
        module.fail_json(msg="lite6cli is not installed for the Python that runs this module "
                             "(set ansible_python_interpreter to the one that has it)")
    return lite6cli


def connect(module: Any) -> Any:
    """The arm of the task's target, its serial checked (a lite6.Arm, used in a with block)."""
    lite6 = lite6_api(module)
    p = module.params
    return lite6.connect(p["target"], timeout=p["timeout"], serial=p.get("serial"))


def fail(module: Any, exc: BaseException, **result: Any) -> None:
    """Fail the task with lite6's message, exit code and hint."""
    hint = getattr(exc, "hint", None)
    module.fail_json(msg=str(exc), exit_code=int(getattr(exc, "exit_code", 1)),
                     **({"hint": hint} if hint else {}), **result)
