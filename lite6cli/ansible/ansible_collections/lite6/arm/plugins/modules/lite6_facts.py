#!/usr/bin/python
"""lite6_facts: `lite6 facts` of one arm, as the fact `lite6`."""

from __future__ import annotations

DOCUMENTATION = r"""
module: lite6_facts
short_description: Read everything a play branches on from a UFACTORY Lite 6 arm
description:
  - Reads versions, serial numbers, state, mode, error and warning, the settings lite6 reads back,
    motion limits, reduced mode and IO, as C(lite6 facts) does, and sets them as the fact C(lite6).
  - Reads only; nothing is written to the arm.
version_added: "0.1.0"
extends_documentation_fragment:
  - lite6.arm.arm
author:
  - lite6 developers
"""

EXAMPLES = r"""
- name: Read the arm
  lite6.arm.lite6_facts:
    target: "{{ lite6_target }}"
    serial: "{{ lite6_serial | default(omit) }}"

- name: Stop here when the arm reports an error
  ansible.builtin.fail:
    msg: "error {{ lite6.error_code }}: {{ lite6.error }}"
  when: lite6.error_code != 0
"""

RETURN = r"""
ansible_facts:
  description: The fact C(lite6), the document C(lite6 --json facts) prints.
  returned: success
  type: dict
  contains:
    lite6:
      description: serial, version, state, mode, error_code, tcp_offset, payload, reduced_mode,
        fence, limits, io, settings (the values C(lite6_settings) takes), units.
      type: dict
"""

from ansible.module_utils.basic import AnsibleModule
from ansible_collections.lite6.arm.plugins.module_utils.arm import argument_spec, connect, fail


def main() -> None:
    module = AnsibleModule(argument_spec=argument_spec(), supports_check_mode=True)
    try:
        with connect(module) as arm:
            facts = arm.facts()
    except Exception as exc:  # a lite6 error (or a lost link): the task fails with its message
        fail(module, exc)
        return
    module.exit_json(changed=False, ansible_facts={"lite6": facts})


if __name__ == "__main__":
    main()
