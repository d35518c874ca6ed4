#!/usr/bin/python
"""lite6_recipe: run a recipe on an arm, rehearse it, or run it as a job and poll it (`lite6 run`,
`lite6 recipe check`, `lite6 run --detach`, `lite6 job`)."""

from __future__ import annotations

DOCUMENTATION = r"""
module: lite6_recipe
short_description: Run or rehearse a lite6 recipe on a UFACTORY Lite 6 arm
description:
  - With C(state=ran), runs the recipe on the arm and waits for its end, as C(lite6 run); any way
    the task ends early (a failed step, a lost link, the task killed) stops the arm.
  - With C(state=checked), or in check mode, validates the recipe and rehearses it on a
    throwaway simulator that starts as the arm is, as C(lite6 recipe check); the arm does not move.
  - With C(state=detached), checks the recipe and starts it as a lite6 job (C(lite6 run --detach)) that
    outlives the task, and returns its C(job) id at once; C(state=polled) with that C(job) reports how
    it stands (C(finished) false while it runs, for an C(until) loop; a job that failed or was stopped
    fails the task); C(state=stopped) stops it (the arm stopped, the checkpoint kept for a resume).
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
      - C(ran) runs the recipe; C(checked) only rehearses it; C(detached) starts it as a job;
        C(polled) and C(stopped) look at or stop the job given by C(job).
    type: str
    choices: [ran, checked, detached, polled, stopped]
    default: ran
  job:
    description:
      - The job id C(state=detached) returned (C(state=polled) and C(state=stopped)).
    type: str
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

- name: Start a long recipe as a job
  lite6.arm.lite6_recipe:
    target: "{{ lite6_target }}"
    path: recipes/palletize.yaml
    state: detached
  register: started

- name: Poll it until it ends
  lite6.arm.lite6_recipe:
    target: "{{ lite6_target }}"
    path: recipes/palletize.yaml
    state: polled
    job: "{{ started.job }}"
  register: job
  until: job.finished
  retries: 120
  delay: 5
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
job:
  description: The job's id (state=detached, polled, stopped).
  returned: for a job
  type: str
status:
  description: The job's status as C(lite6 job status) gives it (running, finished, failed, stopped), with
    its step, exit code, log and checkpoint.
  returned: for a job
  type: dict
finished:
  description: Whether the job has ended (state=polled).
  returned: when polled
  type: bool
"""

from ansible.module_utils.basic import AnsibleModule
from ansible_collections.lite6.arm.plugins.module_utils.arm import argument_spec, connect, fail, lite6_api


def _lite6(module: AnsibleModule, *words: str) -> dict:
    """`lite6 --json WORDS` as its own process (a job outlives this task), its JSON document."""
    import json
    import sys

    code, out, err = module.run_command([sys.executable, "-m", "lite6cli", "--json", *words])
    try:
        doc = json.loads(out.strip().splitlines()[-1]) if out.strip() else {}
    except ValueError:
        doc = {}
    if code != 0 and not doc.get("job"):
        message = (doc.get("error") or {}).get("message") if isinstance(doc.get("error"), dict) else None
        module.fail_json(msg=message or err.strip() or f"lite6 {' '.join(words)} exited {code}", exit_code=code)
    return doc


def _job(module: AnsibleModule, lite6, p: dict) -> dict:
    if p["state"] == "detached":
        if module.check_mode:  # nothing starts: the rehearsal says what the job would do
            with connect(module) as arm:
                return {"changed": False, "rehearsal": lite6.check_recipe(p["path"], arm)}
        with connect(module):  # the serial checked before a job is started on this arm
            pass
        doc = _lite6(module, "-r", p["target"], "--timeout", repr(p["timeout"]), "run", p["path"],
                     "--speed-scale", repr(p["speed_scale"]), "--detach")
        return {"changed": True, "job": doc["job"], "status": doc}
    if not p.get("job"):
        module.fail_json(msg=f"state={p['state']} needs the job's id (job: the id state=detached returned)",
                         exit_code=2)
    if p["state"] == "polled":
        doc = _lite6(module, "job", "status", p["job"])
        if doc.get("status") in ("failed", "stopped"):
            module.fail_json(msg=f"job {p['job']} {doc['status']} (exit {doc.get('exit')}): "
                                 f"{doc.get('message') or 'see its log ' + str(doc.get('log'))}",
                             job=p["job"], status=doc, finished=True, exit_code=doc.get("exit") or 1)
        return {"changed": False, "job": p["job"], "status": doc, "finished": doc.get("status") == "finished"}
    before = _lite6(module, "job", "status", p["job"])
    if before.get("status") != "running" or module.check_mode:
        return {"changed": before.get("status") == "running", "job": p["job"], "status": before}
    return {"changed": True, "job": p["job"], "status": _lite6(module, "job", "stop", p["job"])}


def main() -> None:
    module = AnsibleModule(argument_spec=argument_spec(
        path={"type": "path", "required": True},
        state={"type": "str", "choices": ["ran", "checked", "detached", "polled", "stopped"], "default": "ran"},
        job={"type": "str"},
        speed_scale={"type": "float", "default": 1.0}), supports_check_mode=True)
    lite6 = lite6_api(module)
    p = module.params
    if p["state"] in ("detached", "polled", "stopped"):
        try:
            result = _job(module, lite6, p)
        except Exception as exc:
            fail(module, exc)
            return
        module.exit_json(**result)
        return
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
