#!/usr/bin/python
"""lite6_recipe: run a recipe on an arm, or rehearse it (`lite6 run`, `lite6 recipe check`)."""

from __future__ import annotations

DOCUMENTATION = r"""
module: lite6_recipe
short_description: Run or rehearse a lite6 recipe on a UFACTORY Lite 6 arm
description:
  - With C(state=ran), runs the recipe on the arm and waits for its end, as C(lite6 run); any way
    the task ends early (a failed step, a lost link, the task killed) stops the arm.
  - With C(state=checked), or in check mode, validates the recipe and rehearses it on a
    throwaway simulator that starts as the arm is, as C(lite6 recipe check); the arm does not move.
  - Detached runs (C(lite6 run --detach)) and polling them are not in this module yet.
version_added: "0.1.0"
extends_documentation_fragment:
  - lite6.arm.arm
options:
  path:
    description:
      - The recipe file (YAML), on the host that runs the module.
    type: path
    required: true
  state:
    description:
      - C(ran) runs the recipe; C(checked) only rehearses it.
    type: str
    choices: [ran, checked]
    default: ran
  speed_scale:
    description:
      - Scale every speed of the recipe by this factor (as C(lite6 run --speed-scale)).
    type: float
    default: 1.0
author:
  - lite6 developers
"""

EXAMPLES = r"""
- name: Rehearse first
  lite6.arm.lite6_recipe:
    target: "{{ lite6_target }}"
    path: recipes/pick_and_place.yaml
    state: checked

- name: Run it
  lite6.arm.lite6_recipe:
    target: "{{ lite6_target }}"
    path: recipes/pick_and_place.yaml
"""

RETURN = r"""
steps_run:
  description: Steps run (state=ran).
  returned: when run
  type: int
elapsed:
  description: Seconds the run took (state=ran).
  returned: when run
  type: float
rehearsal:
  description: The rehearsal (state=checked or check mode) with steps, simulated total seconds and the end pose.
  returned: when checked
  type: dict
"""

from ansible.module_utils.basic import AnsibleModule
from ansible_collections.lite6.arm.plugins.module_utils.arm import argument_spec, connect, fail, lite6_api


def main() -> None:
    module = AnsibleModule(argument_spec=argument_spec(
        path={"type": "path", "required": True},
        state={"type": "str", "choices": ["ran", "checked"], "default": "ran"},
        speed_scale={"type": "float", "default": 1.0}), supports_check_mode=True)
    lite6 = lite6_api(module)
    p = module.params
    rehearse = module.check_mode or p["state"] == "checked"
    try:
        with connect(module) as arm:
            if rehearse:
                result = {"changed": False, "rehearsal": lite6.check_recipe(p["path"], arm)}
            else:
                run = lite6.run_recipe(p["path"], arm, speed_scale=p["speed_scale"])
                result = {"changed": True, "steps_run": run.steps_run, "elapsed": round(run.elapsed, 3)}
    except Exception as exc:  # the run stopped the arm before raising (docs/API.md §7)
        fail(module, exc)
        return
    module.exit_json(**result)


if __name__ == "__main__":
    main()
