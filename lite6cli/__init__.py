"""lite6: command line, shell, simulator and Python API for the UFACTORY Lite 6 arm.

`import lite6cli as lite6` is cheap: the API (lite6cli/api/, docs/API.md) loads on first use
of one of its names (PEP 562), so `lite6 --version` and `--help` never pay for it.
"""

__version__ = "0.1.0"

TYPE_CHECKING = False
if TYPE_CHECKING:
    from .api import (
        EXIT_CODES,
        Arm,
        ConnectionLost,
        ControllerError,
        Interrupted,
        Joints,
        Motion,
        MotionTimeout,
        Pose,
        RecipeEvent,
        RecipeResult,
        State,
        UsageError,
        check_recipe,
        connect,
        iter_recipe,
        run_recipe,
    )

__all__ = ["__version__", "Arm", "Motion", "State", "connect", "EXIT_CODES", "ConnectionLost", "ControllerError",
           "Interrupted", "MotionTimeout", "UsageError", "Joints", "Pose", "RecipeEvent", "RecipeResult",
           "run_recipe", "iter_recipe", "check_recipe"]


def __getattr__(name: str) -> object:
    if name in __all__:
        from . import api

        value = getattr(api, name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'lite6cli' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
