"""Register handlers of the simulated controller, one module per register group.

Importing this package registers every handler in dispatch.HANDLERS.
"""

from . import control, moves, queries, settings, system, tool_io, traj  # noqa: F401
