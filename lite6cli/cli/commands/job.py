"""`lite6 job list|status|wait|stop`: the detached runs `run RECIPE --detach` starts (app/jobs.py)."""

from __future__ import annotations

from typing import Any

import click

from ...app import jobs
from ...app.env import Environment
from ...app.output import emit
from ...errors import EXIT_CONNECTION
from ..options import TIMEOUT, json_option

EPILOG = ("\b\nExamples:\n  lite6 run recipes/palletize.yaml --detach   # prints the job's id\n"
          "  lite6 job list\n  lite6 job status last   # the newest job; or its id, or the id's beginning\n"
          "  lite6 job wait last --timeout 600\n  lite6 job stop last")


@click.group(epilog=EPILOG)
def command() -> None:
    """Detached recipe runs (`lite6 run RECIPE --detach`): list, status, wait, stop.

    A job runs in a process of its own, detached from the terminal, so it
    goes on after the command that started it; its log, its step events and
    its checkpoint are kept under $XDG_STATE_HOME/lite6/jobs/ID/. ID may be
    shortened to any beginning that names one job; `last` is the newest.
    """


def _line(doc: dict[str, Any]) -> str:
    """One job in a line: id, status, step, recipe, arm."""
    step = f"step {doc['step']} of {doc['of']}" if doc.get("step") and doc.get("of") else "-"
    code = f" (exit {doc['exit']})" if doc.get("exit") not in (None, 0) else ""
    return f"{doc['job']}  {doc['status']}{code}  {step}  {doc.get('recipe')}  on {doc.get('robot') or 'the default arm'}"


def _details(env: Environment, doc: dict[str, Any]) -> None:
    env.stdout.write(_line(doc) + "\n")
    if doc.get("label"):
        env.stdout.write(f"  step: {doc['label']}\n")
    if doc.get("message"):
        env.stdout.write(f"  {doc['message']}\n")
    if doc.get("arm_stopped") is False:
        env.stdout.write("  the arm may not have been stopped: check it now\n")
    if doc.get("hint"):
        env.stdout.write(f"  {doc['hint']}\n")
    env.stdout.write(f"  pid {doc.get('pid')}, started {doc.get('started')}" +
                     (f", ended {doc['ended']}" if doc.get("ended") else "") + "\n")
    env.stdout.write(f"  log {doc['log']}\n  checkpoint {doc.get('checkpoint')}\n")


@command.command("list", epilog="\b\nExamples:\n  lite6 job list\n  lite6 --json job list\n"
                                 "  lite6 job list --ids --running   # the ids only, one a line")
@click.option("--running", is_flag=True, help="Only the jobs still running.")
@click.option("--ids", is_flag=True, help="Only their ids, one a line (for a shell's $(...)).")
@json_option
@click.pass_obj
def list_(env: Environment, running: bool, ids: bool) -> None:
    """Every job kept, oldest first: id, status, step, recipe, arm."""
    docs = [jobs.status(env.environ, i) for i in jobs.all_ids(env.environ)]
    docs = [d for d in docs if d["status"] == "running" or not running]
    if ids and not env.json:
        env.stdout.write("".join(d["job"] + "\n" for d in docs))
        return
    emit(env, {"jobs": docs}, lambda e, d: e.stdout.write("".join(_line(j) + "\n" for j in d["jobs"])
                                                          or "no jobs\n"))


@command.command(epilog="\b\nExamples:\n  lite6 job status last\n  lite6 --json job status last")
@click.argument("job_id", metavar="ID")
@json_option
@click.pass_obj
def status(env: Environment, job_id: str) -> None:
    """Running, finished, failed or stopped; the step; the exit code; its files."""
    emit(env, jobs.status(env.environ, jobs.resolve(env.environ, job_id)), _details)


@command.command(epilog="\b\nExamples:\n  lite6 job wait last\n  lite6 job wait last --timeout 600\n"
                        "  lite6 job wait $(lite6 job list --ids)   # every job: the largest exit code")
@click.argument("job_ids", nargs=-1, required=True, metavar="ID...")
@click.option("--timeout", "wait_for", type=TIMEOUT, default=None, metavar="SECONDS",
              help="Give up waiting after SECONDS (exit 3; the job goes on).")
@json_option
@click.pass_obj
def wait(env: Environment, job_ids: tuple[str, ...], wait_for: float | None) -> None:
    """Wait until the jobs end; exit with the job's exit code (several: the largest).

    Ctrl-C, or --timeout, ends the waiting only: the job goes on.
    """
    ids = [jobs.resolve(env.environ, i) for i in job_ids]
    docs = jobs.wait(env.environ, ids, wait_for)
    late = [d["job"] for d in docs if d["status"] == "running"]
    data: dict[str, Any] = docs[0] if len(docs) == 1 else {"jobs": docs}
    if late:
        data = {**data, "timed_out": True}

    def human(e: Environment, d: dict[str, Any]) -> None:
        for doc in docs:
            _details(e, doc)

    emit(env, data, human)
    if late:
        env.info(f"lite6: job {', '.join(late)} still running after {wait_for:g} s (it goes on; "
                 f"`lite6 job stop {late[0]}` stops it)")
        raise click.exceptions.Exit(EXIT_CONNECTION)
    code = max(1 if d["exit"] is None else d["exit"] for d in docs)
    if code:
        raise click.exceptions.Exit(code)


@command.command(epilog="\b\nExamples:\n  lite6 job stop last\n  lite6 --json job stop last")
@click.argument("job_ids", nargs=-1, required=True, metavar="ID...")
@click.option("--timeout", "wait_for", type=TIMEOUT, default=30.0, show_default=True, metavar="SECONDS",
              help="How long the job has to stop its arm and end.")
@json_option
@click.pass_obj
def stop(env: Environment, job_ids: tuple[str, ...], wait_for: float) -> None:
    """Stop the jobs: each stops its arm, confirms it, writes its checkpoint, then ends.

    A job that has already ended is left as it is.
    """
    ids = [jobs.resolve(env.environ, i) for i in job_ids]
    docs = [jobs.stop(env.environ, i, wait_for) for i in ids]

    def human(e: Environment, d: dict[str, Any]) -> None:
        for doc in docs:
            if not doc["signalled"]:
                e.stdout.write(f"job {doc['job']} had already ended ({doc['status']}): nothing to stop\n")
            _details(e, doc)

    emit(env, docs[0] if len(docs) == 1 else {"jobs": docs}, human)


@command.command("exec", hidden=True)
@click.argument("job_id", metavar="ID")
@click.pass_obj
def exec_(env: Environment, job_id: str) -> None:
    """Run job ID's command line in this process: what `run --detach` starts, detached."""
    from ..main import run

    code = jobs.execute(env.environ, job_id, lambda argv: run(argv, Environment.from_os(argv)))
    if code:
        raise click.exceptions.Exit(code)
