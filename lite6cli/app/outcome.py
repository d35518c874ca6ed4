"""How a command's outcome becomes its exit code (docs/DESIGN.md §3): one place for both entry paths."""

from __future__ import annotations

from collections.abc import Callable

from ..errors import ConnectionFailed, Lite6Error, ReplyLost
from . import signals
from .env import Environment


def stop_if_moved(env: Environment, exc: KeyboardInterrupt) -> tuple[str, str]:
    """A signal between sending a move and waiting for it (or after a --no-wait move) still
    stops the arm (docs/DESIGN.md §3): the message and hint to end with.

    Once per interruption: the Click tree calls it before its context closes the connection,
    and guarded() after; the second call returns what the first one found.
    """
    done = getattr(exc, "arm_stop", None)
    if done is not None:
        return done
    how, hint = signals.describe(exc), ""
    arm = env.held_arm()
    if arm is not None and arm.motion_sent:
        from .stop import stop_arm

        stopped, _ = stop_arm(arm, env.reconnect)
        if stopped:
            how, hint = f"{how}; the arm is stopped (state 4)", "`lite6 enable` makes it ready again"
        else:
            how = f"{how}, but the arm did not confirm the stop: check it now!"
    exc.arm_stop = (how, hint)  # type: ignore[attr-defined]
    return how, hint


def stop_after_lost_reply(env: Environment, exc: ReplyLost) -> ConnectionFailed:
    """A motion request got no readable reply (docs/DESIGN.md §3): the arm may be moving, so it
    is stopped over a fresh connection, as after a link lost during a wait; the error to end with."""
    from .stop import after_lost_link

    error, _ = after_lost_link(env.held_arm(), env.reconnect, exc)
    env.info(f"{exc}: stopping the arm...")
    return error


def guarded(env: Environment, body: Callable[[], int]) -> int:
    """Run `body`; a Lite6Error or Ctrl-C is reported and becomes its exit code; the arm is closed."""
    from .output import print_error

    try:
        try:
            code = body()
        except ReplyLost as lost:  # a path that did not stop the arm itself
            raise stop_after_lost_reply(env, lost) from lost
    except Lite6Error as exc:
        print_error(env, exc.kind, str(exc), exc.hint, exc.details)
        code = exc.exit_code
    except KeyboardInterrupt as exc:  # Ctrl-C or a signal outside a wait that stops the arm itself
        code = signals.exit_code_of(exc)
        message, hint = stop_if_moved(env, exc)
        if signals.signum_of(exc) == signals.SIGINT:
            env.stderr.write("\n")  # past the ^C the terminal echoed, as Click does
        if signals.signum_of(exc) != 13:  # a closed stdout ends quietly, as coreutils do
            print_error(env, "interrupted", message, hint)
    finally:
        try:
            env.close()
        except Lite6Error as exc:  # e.g. the state file could not be written
            print_error(env, exc.kind, str(exc), exc.hint)
    try:
        env.stdout.flush()  # a reader that left early (`| head -1`) is seen here, not at exit
    except KeyboardInterrupt as exc:
        code = code or signals.exit_code_of(exc)
    return code
