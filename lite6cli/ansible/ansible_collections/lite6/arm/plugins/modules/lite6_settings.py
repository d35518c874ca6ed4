#!/usr/bin/python
"""lite6_settings: make an arm's settings true, as `lite6 apply` does."""

from __future__ import annotations

DOCUMENTATION = r"""
module: lite6_settings
short_description: Make settings of a UFACTORY Lite 6 arm true
description:
  - Takes the settings of C(lite6 set) (tcp-offset, tcp-load, collision-sensitivity,
    reduced-mode, tcp-boundary, fence, ...) with their values, checks them all before anything
    is sent, reads each from the arm and writes only those that differ, as C(lite6 apply).
  - C(changed) is true when one was written (or would be, in check mode); with C(--diff) each
    changed setting shows its value before and after.
  - A setting lite6 cannot read back is written every time (reported changed), and refused in
    check mode.
version_added: "0.1.0"
extends_documentation_fragment:
  - lite6.arm.arm
options:
  settings:
    description:
      - A mapping of C(lite6 set) settings to their values, a list for several values.
      - Unknown settings are refused with a did-you-mean, and nothing is sent.
    type: dict
    required: true
attributes:
  diff_mode:
    description: With --diff each setting written (or that would be) is shown before and after.
    support: full
author:
  - lite6 developers
"""

EXAMPLES = r"""
- name: The cell's tool and payload
  lite6.arm.lite6_settings:
    target: "{{ lite6_target }}"
    serial: "{{ lite6_serial | default(omit) }}"
    settings:
      tcp-offset: [0, 0, 60, 0, 0, 0]
      tcp-load: [0.5, 0, 0, 30]
      collision-sensitivity: 3
"""

RETURN = r"""
settings:
  description: One entry per setting, in the order given (C(lite6 apply --json)'s).
  returned: always
  type: list
  elements: dict
  contains:
    set:
      description: The setting.
      type: str
    values:
      description: The values asked for.
      type: list
    before:
      description: The values read from the arm first (null when it cannot be read back).
      type: list
    changed:
      description: Whether it was written (would be, in check mode).
      type: bool
"""

from ansible.module_utils.basic import AnsibleModule
from ansible_collections.lite6.arm.plugins.module_utils.arm import argument_spec, connect, fail


def _line(name: str, values: list | None) -> str:
    shown = "(cannot be read back)" if values is None else " ".join(
        ("on" if v else "off") if isinstance(v, bool) else f"{v:g}" if isinstance(v, float) else str(v) for v in values)
    return f"{name}: {shown}\n"


def _diff(settings: list[dict]) -> dict[str, str]:
    """Ansible's text diff: one line per changed setting, before and after."""
    changed = [s for s in settings if s["changed"]]
    return {"before": "".join(_line(s["set"], s.get("before")) for s in changed),
            "after": "".join(_line(s["set"], s["values"]) for s in changed)}


def main() -> None:
    module = AnsibleModule(argument_spec=argument_spec(settings={"type": "dict", "required": True}),
                           supports_check_mode=True)
    try:
        with connect(module) as arm:
            doc = arm.apply(module.params["settings"], check=module.check_mode)
    except Exception as exc:  # a refused value (nothing sent), a wrong arm, a lost link
        fail(module, exc)
        return
    module.exit_json(changed=doc["changed"], settings=doc["settings"], diff=_diff(doc["settings"]))


if __name__ == "__main__":
    main()
