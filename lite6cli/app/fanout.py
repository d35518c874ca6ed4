"""Fan-out: one command line run on many arms at once, in this process (docs/AUTOMATION.md §2).

`lite6 -r @GROUP COMMAND...` (or several `-r`) runs COMMAND once per arm, each in a thread of its
own with an Environment of its own (its own connection, output and exit code), at most
`--forks N` at a time (default 10), in batches of `--serial N` arms if given. While they run,
every line an arm prints comes out prefixed with its name; then a recap, one line per arm, and
one exit code: 0 when every arm is ok, else the largest of the arms' exit codes. `--json`: one
document, a result per arm.

Ctrl-C or SIGTERM reaches the main thread, which raises the same interruption in every arm's
thread: each stops its arm exactly as a single command does (app/waiting.py, app/stop.py),
and the fan-out exits 130 (128+N) after all have. `--stop-on-fault`: the first arm that fails
stops the others the same way, and arms not yet started are not started.
"""

from __future__ import annotations

import io
import json
import threading
from collections.abc import Callable, Sequence
from typing import Any, TextIO, cast

from ..errors import EXIT_CONNECTION, EXIT_USAGE, BadInput
from .env import Environment

VALUED = ("-r", "--robot", "-i", "--inventory", "--forks", "--serial", "--timeout", "--scene", "--wait-lease",
          "--feedback")
FLAGS = ("--json", "--radians", "--trace", "--dry-run", "-v", "--verbose", "--stop-on-fault")
DEFAULT_FORKS = 10


class Plan:
    """The fan-out a command line asks for: the arms (name, -r value) and the per-arm argv."""

    def __init__(self, robots: list[str], inventory: str | None, forks: int, serial: int | None,
                 stop_on_fault: bool, rest: list[str]):
        self.robots = robots
        self.inventory = inventory
        self.forks = forks
        self.serial = serial
        self.stop_on_fault = stop_on_fault
        self.rest = rest  # the line without -r, --forks, --serial, --stop-on-fault
        self.arms: list[tuple[str, str]] = []


def plan(argv: Sequence[str]) -> Plan | None:
    """The fan-out of this line, or None when it names one arm (or none): the global options come
    before the verb; several -r, or one -r @GROUP, fan out."""
    robots: list[str] = []
    inventory = None
    forks, serial, stop_on_fault = DEFAULT_FORKS, None, False
    rest: list[str] = []
    i = 0
    args = list(argv)
    while i < len(args):
        token = args[i]
        name, eq, inline = token.partition("=")
        opt = name if eq and name.startswith("--") else token
        if opt in VALUED:
            if eq:
                value = inline
            elif i + 1 < len(args):
                value = args[i + 1]
                i += 1
            else:
                return None  # Click says what is missing
            if opt in ("-r", "--robot"):
                robots.append(value)
            elif opt in ("--forks", "--serial"):
                number = _count(opt, value)
                if opt == "--forks":
                    forks = number
                else:
                    serial = number
            else:
                if opt in ("-i", "--inventory"):
                    inventory = value
                rest += [opt, value]
        elif token == "--stop-on-fault":
            stop_on_fault = True
        elif token in FLAGS:
            rest.append(token)
        else:
            break
        i += 1
    rest += args[i:]
    if len(robots) < 2 and not any(r.startswith("@") for r in robots):
        return None
    return Plan(robots, inventory, forks, serial, stop_on_fault, rest)


def _count(option: str, value: str) -> int:
    try:
        number = int(value)
    except ValueError:
        raise BadInput(f"{option} {value!r}: expected a whole number of arms") from None
    if not 1 <= number <= 1000:
        raise BadInput(f"{option} {number}: expected 1 to 1000")
    return number


def resolve(p: Plan, environ) -> None:
    """Fill p.arms: each -r as given, a @GROUP as its hosts (by name, so each arm's own run
    resolves and checks it through the inventory like a single command)."""
    from .inventory import inventory_path, load, spelled_target

    inv = None
    seen = set()
    for robot in p.robots:
        if robot.startswith("@"):
            if inv is None:
                path = inventory_path(p.inventory, environ)
                if path is None:
                    raise BadInput(f"-r {robot}: a group needs an inventory (-i FILE, LITE6_INVENTORY, or "
                                   "$XDG_CONFIG_HOME/lite6/inventory.yaml)")
                inv = load(path)
            names = [(h.name, h.name) for h in inv.select(robot)]
        else:
            names = [(robot if not spelled_target(robot) else robot, robot)]
        for name, value in names:
            if name not in seen:
                seen.add(name)
                p.arms.append((name, value))
    if not p.arms:
        raise BadInput("the group has no arms")


class _Prefixed(io.TextIOBase):
    """An arm's stream: whole lines, each prefixed with the arm's name, written under one lock."""

    def __init__(self, name: str, out, lock: threading.Lock, width: int, keep: bool):
        self.name, self.out, self.lock = name, out, lock
        self.prefix = f"{name:<{width}} | "
        self.partial = ""
        self.kept = io.StringIO() if keep else None  # --json: the arm's document, not printed

    def writable(self) -> bool:
        return True

    def isatty(self) -> bool:
        return False

    def write(self, text: str) -> int:
        if self.kept is not None:
            return self.kept.write(text)
        self.partial += text.replace("\r", "\n")
        *lines, self.partial = self.partial.split("\n")
        if lines:
            with self.lock:
                self.out.write("".join(f"{self.prefix}{line}\n" for line in lines if line.strip()))
                self.out.flush()
        return len(text)

    def flush(self) -> None:
        pass

    def finish(self) -> None:
        if self.partial.strip():
            self.write("\n")


class Result:
    def __init__(self, name: str, robot: str):
        self.name, self.robot = name, robot
        self.code: int | None = None  # None: not run (stopped before its turn)
        self.document: Any = None
        self.events: list[Any] = []  # --json: the documents it printed before its last (run's steps)
        self.thread: threading.Thread | None = None
        self.stopped_for_fault = False
        self.finished = threading.Event()  # never Thread.join from the main thread: a Ctrl-C there
        # can leave a live thread looking finished (is_alive() False), and its arm never told

    @property
    def status(self) -> str:
        if self.code is None:
            return "skipped"
        if self.code == 0:
            changed = isinstance(self.document, dict) and self.document.get("changed") is True
            return "changed" if changed else "ok"
        if self.stopped_for_fault:
            return "stopped"  # --stop-on-fault: another arm failed, this one was stopped for it
        if self.code > 128:
            return "interrupted"  # Ctrl-C, a signal, or --stop-on-fault: stopped like a single command
        return "unreachable" if self.code == EXIT_CONNECTION else "failed"


def run(p: Plan, env: Environment, run_line: Callable[[list[str], Environment], int]) -> int:
    """Run the plan; `run_line` runs one command line in an Environment (the CLI's entry)."""
    from . import signals

    resolve(p, env.environ)
    width = max(len(name) for name, _ in p.arms)
    lock = threading.Lock()
    results = [Result(name, robot) for name, robot in p.arms]
    fault = threading.Event()
    changed = threading.Event()  # an arm finished
    batch = p.serial or len(results)
    interruption: BaseException | None = None

    def one(result: Result, out: _Prefixed, err: _Prefixed) -> None:
        arm_env = Environment(stdout=cast("TextIO", out), stderr=cast("TextIO", err), environ=env.environ,
                              json=env.json)
        try:
            result.code = run_line(["-r", result.robot, *p.rest], arm_env)
        except KeyboardInterrupt as exc:  # raised between the guard and here: still an interruption
            result.code = signals.exit_code_of(exc)
        except BaseException:
            result.code = 1
        finally:
            try:
                out.finish()
                err.finish()
            finally:
                if result.code not in (0, None) and p.stop_on_fault:
                    fault.set()
                result.finished.set()
                changed.set()

    signals.install()
    try:
        for start in range(0, len(results), batch):
            pending = list(results[start:start + batch])
            running: list[Result] = []
            while pending or running:
                if fault.is_set() or interruption is not None:
                    pending = []
                    if interruption is None:
                        for r in running:
                            r.stopped_for_fault = r.stopped_for_fault or not r.finished.is_set()
                    _interrupt(running)
                while pending and len(running) < p.forks:
                    r = pending.pop(0)
                    out = _Prefixed(r.name, env.stdout, lock, width, keep=env.json)
                    err = _Prefixed(r.name, env.stderr, lock, width, keep=False)
                    r.thread = threading.Thread(target=one, args=(r, out, err), name=f"lite6-{r.name}",
                                                daemon=True)
                    r.thread.start()
                    r.out = out  # type: ignore[attr-defined]
                    running.append(r)
                try:
                    changed.wait(0.05)
                    changed.clear()
                except KeyboardInterrupt as exc:
                    interruption = exc
                    continue
                running = [r for r in running if not r.finished.is_set()]
            if fault.is_set() or interruption is not None:
                break
    finally:
        if interruption is not None:  # every arm's thread is stopping its arm: wait for all
            with signals.stopping():
                _interrupt([r for r in results if r.thread is not None and not r.finished.is_set()])
                for r in results:
                    if r.thread is not None:
                        r.finished.wait()
    for r in results:
        if env.json and r.code is not None:
            text = r.out.kept.getvalue().strip()  # type: ignore[attr-defined]
            r.document, r.events = _documents(text)
    codes = [r.code for r in results if r.code is not None and not r.stopped_for_fault]
    code = max(codes) if codes else EXIT_USAGE
    if interruption is not None:
        code = signals.exit_code_of(interruption)
    _recap(env, results, code)
    return code


def _documents(text: str) -> tuple[Any, list[Any]]:
    """An arm's --json output: its document, and the events before it when it printed one JSON
    document per line (`run`'s step events, then its end); text that is not JSON stays text."""
    if not text:
        return None, []
    try:
        return json.loads(text), []
    except ValueError:
        pass
    try:
        lines = [json.loads(line) for line in text.splitlines() if line.strip()]
    except ValueError:
        return text, []
    return lines[-1], lines[:-1]


def _interrupt(running: list[Result]) -> None:
    """Raise KeyboardInterrupt in each running arm's thread: each stops its own arm on its way out."""
    import ctypes

    for r in running:
        thread = r.thread
        if thread is not None and not r.finished.is_set() and thread.ident is not None and not getattr(r, "told", False):
            ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(thread.ident), ctypes.py_object(KeyboardInterrupt))
            r.told = True  # type: ignore[attr-defined]


def _recap(env: Environment, results: list[Result], code: int) -> None:
    counts = {k: sum(r.status == k for r in results) for k in ("ok", "changed", "failed", "unreachable", "interrupted", "stopped", "skipped")}
    if env.json:
        doc = {"arms": [{"name": r.name, "robot": r.robot, "status": r.status, "exit": r.code,
                         "result": r.document, **({"events": r.events} if r.events else {})}
                        for r in results],
               "recap": counts, "exit": code}
        env.stdout.write(json.dumps(doc) + "\n")
        return
    width = max(len(r.name) for r in results)
    lines = ["", "RECAP"]
    for r in results:
        tally = " ".join(f"{k}={int(r.status == k)}" for k in ("ok", "changed", "unreachable", "failed", "interrupted", "stopped"))
        lines.append(f"{r.name:<{width}} : {tally}" + (f"  (exit {r.code})" if r.code else
                                                         "  (not run)" if r.code is None else ""))
    lines.append(f"{len(results)} arms: " + ", ".join(f"{n} {k}" for k, n in counts.items() if n))
    env.stdout.write("\n".join(lines) + "\n")
    env.stdout.flush()


def survey(env: Environment, patterns: Sequence[str]) -> list[dict[str, Any]]:
    """`lite6 arms`: each inventory host (of `patterns`, default @all) with what it answers, all
    asked at once: reachable, serial (and whether it is the inventory's), state, mode, error."""
    from concurrent.futures import ThreadPoolExecutor

    from .inventory import inventory_path, load

    path = inventory_path(env.inventory_option, env.environ)
    if path is None:
        raise BadInput("no inventory: give -i FILE, set LITE6_INVENTORY, or write "
                       "$XDG_CONFIG_HOME/lite6/inventory.yaml (docs/AUTOMATION.md §1)")
    inv = load(path)
    hosts = []
    for pattern in patterns or ["@all"]:
        hosts += [h for h in inv.select(pattern) if h not in hosts]

    def ask(host) -> dict[str, Any]:
        row: dict[str, Any] = {"name": host.name, "target": host.target, "groups": host.groups,
                               "expected_serial": host.serial, "reachable": False, "serial": None,
                               "state": None, "mode": None, "error": None, "warning": None, "problem": None}
        one = Environment(stdout=io.StringIO(), stderr=io.StringIO(), environ=env.environ)
        one.inventory_option = path
        try:
            one.apply_options(robot=host.target, timeout=env.timeout)  # the serial is checked below, to show it
            arm = one.arm()
            row["reachable"] = True
            row["serial"] = arm.call("get_robot_sn")["sn"].split("\x00")[0].strip()
            row["state"], row["mode"] = arm.state(), arm.mode()
            row["error"], row["warning"] = arm.codes()
            if host.serial is not None and row["serial"] != host.serial:
                row["problem"] = f"serial {row['serial']}, the inventory expects {host.serial}"
        except Exception as exc:  # one arm's trouble is its row, never the survey's end
            row["problem"] = str(exc)
        finally:
            one.close()
        return row

    if not hosts:
        return []
    with ThreadPoolExecutor(max_workers=min(DEFAULT_FORKS * 3, len(hosts))) as pool:
        return list(pool.map(ask, hosts))
