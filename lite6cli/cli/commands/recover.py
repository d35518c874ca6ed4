"""`lite6 recover`: the documented recovery sequence, each step explained."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.output import emit
from ...errors import ControllerError
from ...protocol import codes
from ..options import check_option, json_option


@click.command(epilog="\b\nExample:\n  lite6 recover   # after an error: clean, enable, ready")
@check_option
@json_option
@click.pass_obj
def command(env: Environment, check: bool) -> None:
    """Clear the error and warning, enable the motors, set state ready; then check the result."""
    if check:  # what the sequence would change: the codes, the state (motors: `enable --check`)
        from ...app.converge import emit_check

        if env.dry_run:
            return emit_check(env, "arm", None, None)
        st = env.arm().status()
        before = {"error_code": st["error_code"], "warn_code": st["warn_code"], "ready": st["state"] in (0, 1, 2)}
        return emit_check(env, "arm", before, {"error_code": 0, "warn_code": 0, "ready": True})
    arm = env.arm()
    before_err, before_warn = arm.codes()
    steps = arm.recover()
    result = steps[-1]
    data = {"before": {"error_code": before_err, "error": codes.error(before_err).meaning,
                       "warn_code": before_warn}, "steps": steps, "recovered": result["error_code"] == 0
            and result["state"] not in (4, 5)}

    def human(e: Environment, d) -> None:
        if d["before"]["error_code"]:
            e.stdout.write(f"error {d['before']['error_code']}: {d['before']['error']}\n")
        for s in d["steps"][:-1]:
            e.stdout.write(f"  {s['step']:<22} ok\n")
        r = d["steps"][-1]
        e.stdout.write(f"result: state {r['state']} {codes.STATES.get(r['state'], codes.STATES[4]).name}, "
                       f"error {r['error_code']}, warning {r['warn_code']}\n")

    emit(env, data, human)
    if not data["recovered"]:
        raise ControllerError(f"the arm did not recover: error {result['error_code']}, state {result['state']}",
                              hint=codes.error(result["error_code"]).hint or "check the arm")
