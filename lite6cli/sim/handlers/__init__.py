"""Register handlers of the simulated controller, one module per register group.

Importing this package registers every handler in dispatch.HANDLERS.
"""

from . import control, io, moves, queries, settings, system, traj  # noqa: F401
