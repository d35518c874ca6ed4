"""What `lite6 gcode` does, without Click: read, validate completely, then send (or only check).

Validation runs twice: first the language alone, before any connection (a typo
never reaches the arm), then from the arm's current pose, which fixes every
target, with the workspace checks. Only reads are sent until both pass.
`--check` then sends the program, as a run would, to the throwaway simulator
`recipe check` rehearses on (recipe/simcheck.py), started at the arm's joints and
settings: what the controller would refuse (a target without IK, a joint limit
along an arc) fails the check, and the rehearsal gives the duration.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from ..app.env import Environment
from ..app.progress import ProgressLine, bar
from ..errors import BadInput, ConnectionFailed, ControllerError, Lite6Error
from .program import Program, compile_program, refuse
from .runner import Sender


def validate(name: str, lines: Sequence[str], start: Sequence[float] | None) -> Program:
    program = compile_program(name, lines, start)
    refuse(program)
    return program


def start_pose(env: Environment) -> list[float]:
    """The arm's TCP pose in mm and degrees (all zero in a dry run, which reads nothing)."""
    arm = env.arm()
    if arm.dry_run:
        return [0.0] * 6
    pose = arm.pose()
    return [*pose[:3], *(math.degrees(v) for v in pose[3:6])]


class _Line(ProgressLine):
    """The line sent and how much is queued (a terminal only)."""

    def __init__(self, env: Environment, total: int):
        super().__init__(env)
        self.total = total

    def __call__(self, line: int, queued: int) -> None:
        if self.due():
            self.show(f"line {line:>6} of {self.total} {bar(line / self.total if self.total else 0.0)} "
                      f"{queued:3d} queued {self.elapsed():6.1f} s")


def rehearse(env: Environment, name: str, lines: Sequence[str]) -> float:
    """Run the program on a throwaway simulator started as the target is (nothing is written to
    the target); the simulated seconds it takes, or ControllerError (exit 4, as `recipe check`)
    naming the line the simulated controller refused."""
    from ..app.startpoint import from_target, say_not_copied
    from ..recipe.simcheck import Rehearsal

    start = from_target(env, None, "the G-code check")
    rehearsal = Rehearsal(start, env.scene())
    say_not_copied(env, start)
    pose = rehearsal.arm.pose()  # the target's, when it was read: the same joints and TCP offset
    program = validate(name, lines, [*pose[:3], *(math.degrees(v) for v in pose[3:6])])
    sender = Sender(rehearsal.arm, program, waiter=rehearsal.wait)
    try:
        sender.run()
    except Lite6Error as exc:
        cause = exc.__cause__ or exc
        text = program.lines[sender.line - 1].strip() if 0 < sender.line <= len(program.lines) else ""
        where = f"{name}:{sender.line} ({text})" if sender.line else name
        if isinstance(exc, BadInput):  # refused before it was sent (a keep-out contact): as on the arm
            raise BadInput(f"{where}: {exc}", hint=exc.hint) from None
        raise ControllerError(f"{where} fails on the simulator: {cause}", code=getattr(cause, "code", None),
                              hint="nothing was sent to the arm; change the line (or what comes before it): "
                                   "`lite6 gcode` would stop there") from None
    return rehearsal.elapsed


def run(env: Environment, name: str, lines: Sequence[str], *, check: bool = False, via_port: bool = False,
        wait_timeout: float | None = None) -> dict:
    """Validate `lines` and run them; the summary for `--json` and people."""
    if via_port and env.dry_run:
        raise BadInput("--via-port and --dry-run: the G-code port is on the controller, a dry run sends nothing")
    language = compile_program(name, lines, None)
    if language.problems:
        try:  # the workspace problems too, in the same report, if the arm can say where it is
            refuse(compile_program(name, lines, start_pose(env)))
        except ConnectionFailed:
            pass
        refuse(language)
    program = validate(name, lines, start_pose(env))
    data = {"file": name, "lines": len(program.lines), "moves": program.moves(), "actions": len(program.actions),
            "ok": True}
    if check:
        return {**data, "checked": True, "simulated": round(rehearse(env, name, lines), 3)}
    arm = env.arm()
    port = None
    if via_port:
        target = arm.target
        if target is None or target.kind != "tcp":
            raise BadInput("--via-port needs a tcp:// target (an arm, or `lite6 sim serve`): "
                           "the embedded simulator has no G-code port")
        from ..client.gcode_port import GcodePort

        port = GcodePort(target.host, target.port, env.timeout)
    show = _Line(env, len(program.lines)) if env.stderr_isatty and not env.json else None
    sender = Sender(arm, program, progress=show, reconnect=env.reconnect, wait_timeout=wait_timeout)
    try:
        elapsed = sender.run((lambda: sender.send_via_port(port)) if port is not None else None)
    finally:
        if show is not None:
            show.finish()
        if port is not None:
            port.close()
    data.update(sent=sender.sent, elapsed=round(elapsed, 3), via_port=via_port)
    if not arm.dry_run:
        final = sender.arm.pose()
        data["pose"] = [round(v, 4) for v in (*final[:3], *(math.degrees(a) for a in final[3:6]))]
    return data
