"""Where a stopped run can continue: the next step to run and the recipe's digest.

By default one file per recipe and arm under $XDG_STATE_HOME/lite6/recipes/
(the arm by its inventory serial or name, else its target); a completed run removes it. `--resume` refuses a checkpoint written for a
different recipe or for a version of this one with different contents.

Inside loops, branches and procedures the step number alone does not say
where the run was: `pc` (the instruction in Plan.code), `vars` (the run-time
variables and loop counts) and `path` (`main:12 > repeat 3 of 12 > pick:4`)
say it; a checkpoint without them resumes at `next_step` as before.

For a motion step the checkpoint also carries `target`, what the step
means absolutely as resolved when it started (`{"joints": [...]}` or
`{"pose": [...]}` in wire units, mm and rad; `{"arc_start": pose}` for an
arc), and `finished`: "no", or "unknown" when the connection was lost and
the step may have ended meanwhile. The resumed run decides from the arm's
pose (recipe/runner.py).
"""

from __future__ import annotations

import hashlib
import json
import math
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..errors import BadInput
from ..paths import state_dir, write_atomically
from ..protocol.names import name_problem
from .actions import TARGETS  # what a step's record writes (Planned.target)
from .model import Plan

FORMAT = 1


def default_path(recipe: Path, environ: Mapping[str, str], arm: str | None = None) -> Path:
    """The recipe's checkpoint on `arm` (app/inventory.py arm_key; None: the default simulator):
    one per recipe and arm, so a group's arms each resume from their own step."""
    key = str(recipe.resolve()) + ("" if arm is None else "\0" + arm)
    tag = hashlib.sha256(key.encode()).hexdigest()[:10]
    stem = recipe.stem if name_problem(recipe.stem) is None else "recipe"  # the tag keeps it apart
    return Path(state_dir(environ, "recipes")) / f"{stem}-{tag}.json"


def record(plan: Plan, next_step: int, where: str, reason: str,
           state: Mapping[str, Any] | None = None, *, finished: str = "no",
           target: dict[str, list[float]] | None = None) -> dict[str, Any]:
    """`state`: the runner's stop_state (pc, store, path), kept when the recipe has control flow."""
    data = {"format": FORMAT, "recipe": str(plan.path), "digest": plan.digest, "next_step": next_step + 1,
            "steps": len(plan.steps), "stopped_at": where, "reason": reason, "finished": finished,
            "written": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
    if state and "pc" in state:
        data.update(pc=state["pc"], vars=dict(state.get("store") or {}), path=state.get("path"))
    if target is not None:
        data["target"] = {k: [float(v) for v in vs] for k, vs in target.items()}
    return data


def write(path: Path, data: dict[str, Any]) -> None:
    """Atomically: a sibling temporary file renamed over the old one."""
    write_atomically(path, json.dumps(data, indent=1) + "\n")


def resume_from(path: Path, plan: Plan) -> int:
    """The 0-based step to resume from, or BadInput saying why this checkpoint cannot be used."""
    return resume_state(path, plan)[0]


def resume_state(path: Path, plan: Plan) -> tuple[int, int | None, dict[str, Any] | None]:
    """The 0-based step, the instruction and the run-time variables to resume with (BadInput if not)."""
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise BadInput(f"no checkpoint to resume from ({path})",
                       hint="a checkpoint is written when a run stops early; --start-at N picks a step") from None
    except (OSError, ValueError) as exc:
        raise BadInput(f"cannot read the checkpoint {path}: {exc}") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT or not isinstance(data.get("next_step"), int):
        raise BadInput(f"{path} is not a lite6 recipe checkpoint")
    if data.get("recipe") != str(plan.path):
        raise BadInput(f"the checkpoint {path} is for another recipe ({data.get('recipe')})")
    if data.get("digest") != plan.digest or data.get("steps") != len(plan.steps):
        raise BadInput("the recipe changed since the checkpoint was written: refusing to resume",
                       hint="run it from the start, or choose a step with --start-at N")
    step = data["next_step"]
    if not 1 <= step <= len(plan.steps) + (1 if "pc" in data else 0):
        raise BadInput(f"the checkpoint names step {step}, but the recipe has {len(plan.steps)}")
    pc, store = data.get("pc"), data.get("vars")
    if pc is not None and not (isinstance(pc, int) and 0 <= pc <= len(plan.code) and isinstance(store, dict)
                               and set(store) <= set(plan.initial) | set(store)):
        raise BadInput(f"{path} is not a lite6 recipe checkpoint (its pc or vars are damaged)")
    return step - 1, pc, store


def carried(path: Path) -> dict[str, Any]:
    """The interrupted step's `target` and `finished` (after resume_from accepted the file)."""
    data = json.loads(path.read_text())
    out: dict[str, Any] = {"finished": "unknown" if data.get("finished") == "unknown" else "no"}
    target = data.get("target")
    if target is None:
        return out
    if not (isinstance(target, dict) and len(target) == 1 and set(target) <= set(TARGETS)
            and all(isinstance(vs, list) and len(vs) == 6 and all(_finite(v) for v in vs)
                    for vs in target.values())):
        raise BadInput(f"the checkpoint {path} has a malformed target: {json.dumps(target)[:80]}",
                       hint="run it from the start, or choose a step with --start-at N")
    out["target"] = {k: [float(v) for v in vs] for k, vs in target.items()}
    return out


def _finite(v: object) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def clear(path: Path) -> None:
    try:
        path.unlink()
    except FileNotFoundError:
        pass
