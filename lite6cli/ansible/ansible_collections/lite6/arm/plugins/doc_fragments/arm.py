"""The options every lite6.arm module takes: where the arm is and which arm it must be."""

from __future__ import annotations


class ModuleDocFragment:
    DOCUMENTATION = r"""
options:
  target:
    description:
      - Where the arm is, as lite6 writes a target ("tcp://HOST[:PORT]", "sim://NAME", "sim").
      - Usually the inventory's C(lite6_target) host variable.
    type: str
    required: true
  serial:
    description:
      - The serial number the arm must answer (the inventory's C(lite6_serial)).
      - Another arm at that address is refused before anything is sent, and the task fails.
    type: str
  timeout:
    description:
      - Seconds for connecting and for every request (0.05 to 3600).
    type: float
    default: 3.0
attributes:
  check_mode:
    description: With --check the module reads the arm and says what it would change; it writes nothing.
    support: full
requirements:
  - lite6cli (the Python that runs the module must have it; see C(ansible_python_interpreter))
"""
