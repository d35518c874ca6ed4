"""Detached recipe runs: `lite6 run RECIPE --detach` and `lite6 job ...` (docs/AUTOMATION.md §6).

A job is one `lite6 --json run ...` line run by a process of its own, started detached
(app/detach.py) so that it outlives the command that started it, in a folder of its own under
`$XDG_STATE_HOME/lite6/jobs/ID/` (0700; every file 0600):

- `job.json`: what it runs (the lite6 command line, its cwd), the recipe, the arm, its
  checkpoint, its pid and start time (the pid's own start time too, so a pid reused by another
  process is not taken for the job);
- `events.jsonl`: its stdout, one JSON event per step (`lite6 --json run`'s), then its result;
- `log`: its stderr (warnings, the stop's confirmation, --trace and -v);
- `result.json`: its exit code, written when the run returns, however it ended.

Its status is read from these: running (its process lives and no result yet), finished (exit 0),
stopped (ended by a signal: `job stop`, a kill, after the arm was stopped: 128+N), failed (any
other exit, or a process gone without a result: killed by SIGKILL). A job is stopped with
SIGTERM, which the run handles as any command does (docs/DESIGN.md §3): it stops the arm,
confirms it, writes the checkpoint, then exits 143.
"""

from __future__ import annotations

import json
import os
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from .. import paths
from ..errors import BadInput, Lite6Error

FOLDER = "jobs"
TAIL = 1 << 16  # bytes of events.jsonl read for the latest step (a long loop writes many)
POLL = 0.05  # s between looks while waiting for a job to end
EXIT_GRACE = 10.0  # s a job has, after writing its result, to close its connection and exit


class JobError(Lite6Error):
    """A job that does not end when told to (exit 1): it may still be moving its arm."""

    kind = "job"


def folder(environ: Mapping[str, str], job_id: str = "") -> str:
    return os.path.join(paths.state_dir(environ, FOLDER), job_id) if job_id else paths.state_dir(environ, FOLDER)


def _file(environ: Mapping[str, str], job_id: str, name: str) -> str:
    return os.path.join(folder(environ, job_id), name)


def _read_json(path: str) -> Any:
    try:
        with open(path, encoding="utf-8") as fh:
            return json.load(fh)
    except (OSError, ValueError):
        return None


def _process_start(pid: int) -> str | None:
    """The process's start time in clock ticks since boot (/proc), which a reused pid does not share."""
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rpartition(")")[2].split()[19]
    except (OSError, IndexError):
        return None


def start(environ: Mapping[str, str], argv: Sequence[str], *, cwd: str, recipe: str, robot: str | None,
          checkpoint: str) -> dict[str, Any]:
    """Start `lite6 ARGV` as a detached job (ARGV ends with `run RECIPE ...`); its record."""
    import secrets

    from .detach import spawn

    ids = set(all_ids(environ))
    job_id = next(i for i in iter(lambda: secrets.token_hex(4), None) if i not in ids)
    paths.private_dirs(folder(environ, job_id))
    record: dict[str, Any] = {"job": job_id, "argv": list(argv), "cwd": cwd, "recipe": recipe, "robot": robot,
                              "checkpoint": checkpoint, "started": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
                              "command": " ".join(["lite6", *argv])}
    _write_record(environ, record)
    # a process edge to `lite6 job exec` (cli/commands/job.py), listed in docs/ARCHITECTURE.md §1
    child = [sys.executable, "-m", "lite6cli", "job", "exec", job_id]
    with paths.open_private(_file(environ, job_id, "events.jsonl"), "ab") as out, \
            paths.open_private(_file(environ, job_id, "log"), "ab") as err:
        try:
            proc = spawn(child, out, err, environ, cwd=cwd)
        except OSError as exc:
            raise Lite6Error(f"cannot start the job ({exc.strerror or exc})") from None
    record.update(pid=proc.pid, pid_start=_process_start(proc.pid))
    _write_record(environ, record)
    return record


def _write_record(environ: Mapping[str, str], record: Mapping[str, Any]) -> None:
    paths.write_atomically(_file(environ, str(record["job"]), "job.json"), json.dumps(record, indent=1) + "\n")


def execute(environ: Mapping[str, str], job_id: str, run_line: Callable[[list[str]], int]) -> int:
    """In the job's own process: run its line, then write its exit code, however the line ended."""
    record = _read_json(_file(environ, job_id, "job.json"))
    if not isinstance(record, dict) or not isinstance(record.get("argv"), list):
        raise BadInput(f"no job {job_id!r} to run")
    code = 1
    try:
        code = run_line([str(a) for a in record["argv"]])
    finally:
        paths.write_atomically(_file(environ, job_id, "result.json"),
                               json.dumps({"exit": code, "ended": time.strftime("%Y-%m-%dT%H:%M:%S%z")}) + "\n")
    return code


def all_ids(environ: Mapping[str, str]) -> list[str]:
    """Every job kept, oldest first."""
    try:
        names = os.listdir(folder(environ))
    except OSError:
        return []
    kept = [n for n in names if os.path.isfile(_file(environ, n, "job.json"))]
    return sorted(kept, key=lambda n: os.path.getmtime(_file(environ, n, "job.json")))


def resolve(environ: Mapping[str, str], text: str) -> str:
    """A job's id from the id, its unique beginning, or `last` (the newest); BadInput (exit 2)
    naming the jobs kept."""
    ids = all_ids(environ)
    if text in ids:
        return text
    if text == "last" and ids:
        return ids[-1]
    found = [i for i in ids if text and i.startswith(text)]
    if len(found) == 1:
        return found[0]
    listing = ", ".join(ids[-10:]) or "none"
    if found:
        raise BadInput(f"job {text!r} is the beginning of {len(found)} jobs: {', '.join(found)}")
    raise BadInput(f"no job {text!r}", hint=f"jobs: {listing} (`lite6 job list`)")


def _alive(record: Mapping[str, Any]) -> bool:
    pid = record.get("pid")
    if not isinstance(pid, int) or not paths.process_alive(pid):
        return False
    return record.get("pid_start") in (None, _process_start(pid))


def _events(path: str) -> tuple[dict[str, Any] | None, list[dict[str, Any]]]:
    """The run's start event and its latest events (from the end of the file)."""
    try:
        with open(path, "rb") as fh:
            first = fh.readline()
            size = os.fstat(fh.fileno()).st_size
            fh.seek(max(0, size - TAIL))
            tail = fh.read()
    except OSError:
        return None, []
    events = []
    for line in tail.splitlines():
        try:
            doc = json.loads(line)
        except ValueError:
            continue  # the cut first line of the tail, or one being written
        if isinstance(doc, dict):
            events.append(doc)
    try:
        head = json.loads(first)
    except ValueError:
        head = None
    return (head if isinstance(head, dict) and head.get("event") == "start" else None), events


def status(environ: Mapping[str, str], job_id: str) -> dict[str, Any]:
    """What the job is doing or how it ended: status, step (of), exit code, its files."""
    record = _read_json(_file(environ, job_id, "job.json")) or {}
    result = _read_json(_file(environ, job_id, "result.json"))
    head, events = _events(_file(environ, job_id, "events.jsonl"))
    doc: dict[str, Any] = {"job": job_id, "status": "running", "exit": None, "step": None, "of": None,
                           "recipe": record.get("recipe"), "robot": record.get("robot"), "pid": record.get("pid"),
                           "started": record.get("started"), "ended": None, "message": None,
                           "command": record.get("command"), "checkpoint": record.get("checkpoint"),
                           "log": _file(environ, job_id, "log"), "events": _file(environ, job_id, "events.jsonl")}
    steps = [e for e in events if e.get("event") == "step"]
    if head is not None:
        doc["of"] = head.get("steps")
        doc["step"] = head.get("start_at")
    if steps:
        doc["of"] = steps[-1].get("of", doc["of"])
        doc["step"] = steps[-1].get("step")
        doc["label"] = steps[-1].get("label")
    if isinstance(result, dict) and isinstance(result.get("exit"), int):
        code = result["exit"]
        doc.update(exit=code, ended=result.get("ended"),
                   status="finished" if code == 0 else "stopped" if code > 128 else "failed")
    elif not _alive(record):
        doc.update(status="failed", message="its process ended without a result (killed?): the arm's state is "
                                            "unknown, check it (`lite6 status`)")
        return doc
    else:
        if steps and steps[-1].get("step") is not None and doc["of"] and steps[-1]["step"] < doc["of"]:
            doc["step"] = steps[-1]["step"] + 1  # the one after the last finished is under way
        doc.pop("label", None)
        return doc
    stopped = next((e for e in reversed(events) if e.get("event") == "stopped"), None)
    end = next((e for e in reversed(events) if e.get("event") == "end"), None)
    error = next((e["error"] for e in reversed(events) if isinstance(e.get("error"), dict)), None)
    if stopped is not None:
        doc.update(step=stopped.get("step"), of=stopped.get("of", doc["of"]), label=stopped.get("label"),
                   arm_stopped=stopped.get("arm_stopped"), message=stopped.get("reason"))
    if error is not None:
        doc["message"] = error.get("message", doc["message"])
        if error.get("hint"):
            doc["hint"] = error["hint"]
    if end is not None:
        doc["result"] = end
        if end.get("stopped"):
            doc["message"] = f"stopped: {end['stopped']}"
    return doc


def wait(environ: Mapping[str, str], ids: Sequence[str], timeout: float | None) -> list[dict[str, Any]]:
    """Block until every job has ended (or `timeout` s have passed); their statuses."""
    deadline = None if timeout is None else time.monotonic() + timeout
    while True:
        docs = [status(environ, i) for i in ids]
        if all(d["status"] != "running" for d in docs) or (deadline is not None and time.monotonic() >= deadline):
            break
        time.sleep(POLL)
    # its result is written just before its process exits: a waiter returns once that has too
    records = [_read_json(_file(environ, d["job"], "job.json")) or {} for d in docs if d["status"] != "running"]
    gone = time.monotonic() + EXIT_GRACE
    while any(_alive(r) for r in records) and time.monotonic() < gone:
        time.sleep(POLL)
    return docs


def stop(environ: Mapping[str, str], job_id: str, timeout: float) -> dict[str, Any]:
    """SIGTERM the job (its run stops the arm, confirms and checkpoints) and wait for it to end.
    A job already ended is left as it is (`"signalled": false`); JobError if it does not end."""
    import signal

    record = _read_json(_file(environ, job_id, "job.json")) or {}
    if not _alive(record) or status(environ, job_id)["status"] != "running":
        return {**status(environ, job_id), "signalled": False}
    try:
        os.kill(int(record["pid"]), signal.SIGTERM)
    except ProcessLookupError:  # it ended meanwhile
        return {**status(environ, job_id), "signalled": False}
    doc = wait(environ, [job_id], timeout)[0]
    if doc["status"] == "running":
        raise JobError(f"job {job_id} (pid {record['pid']}) did not end within {timeout:g} s of SIGTERM: its arm may "
                       "still be moving: check it now!", hint=f"see {doc['log']}")
    return {**doc, "signalled": True}
