"""The recipe actions, one module per family; importing this package registers each in vocabulary.py.

Every module defines, for each of its actions, the reader, the executor, the
time estimate and the recording writer, then calls `vocabulary.register`.
The import order is the order validation lists the actions in its hints.
"""

# isort: off
from . import motion, tool, gpio, wait, settings, log, recover, traj, servo, velocity  # noqa: F401
