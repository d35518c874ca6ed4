"""The public Python API (docs/API.md); `import lite6cli as lite6` reaches it lazily."""

from .arm import Arm, State, connect
from .errors import EXIT_CODES, ConnectionLost, ControllerError, Interrupted, MotionTimeout, UsageError
from .motion import Motion
from .pose import Joints, Pose
from .recipes import RecipeEvent, RecipeResult, check_recipe, iter_recipe, run_recipe

__all__ = ["Arm", "Motion", "State", "connect", "EXIT_CODES", "ConnectionLost", "ControllerError",
           "Interrupted", "MotionTimeout", "UsageError", "Joints", "Pose", "RecipeEvent", "RecipeResult",
           "run_recipe", "iter_recipe", "check_recipe"]
