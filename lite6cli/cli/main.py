"""The `lite6` command: a Click group whose subcommands load only when used.

`lite6 --help` imports nothing but Click: the command table below carries
each verb's one-line help, so listing the tree does not import the verbs
(nor numpy, rich or prompt-toolkit behind them).
"""

from __future__ import annotations

import importlib
import sys

import click

from .. import __version__
from ..app.env import Environment
from ..app.outcome import guarded, stop_after_lost_reply, stop_if_moved
from ..errors import EXIT_INTERRUPTED, ReplyLost
from .options import GLOBALS_KEY, TIMEOUT, SuggestingGroup, _set_json, accept_global_options

# name -> (module under lite6cli.cli.commands, one-line help)
COMMANDS: dict[str, tuple[str, str]] = {
    "apply": ("apply", "Make an arm configuration file true: read first, write only what differs (--check)."),
    "calibrate": ("calibrate", "TCP and user-frame calibration: capture poses, compute on the controller, apply."),
    "completion": ("completion", "Print the shell completion script (bash, zsh or fish)."),
    "arms": ("arms", "The inventory's arms (-i FILE): what each answers, asked in parallel."),
    "brake": ("brake", "Release or engage a joint's brake (release asks first: the joint falls)."),
    "decode": ("decode", "Decode captured frames: requests, responses or reports."),
    "disable": ("enable", "Disable the motors (all joints, or one)."),
    "enable": ("enable", "Enable the motors and make the arm ready to move."),
    "errors": ("errors", "Show (or clear) the controller's error and warning with their meaning."),
    "facts": ("facts", "Everything a playbook branches on, in one document: versions, state, settings, IO."),
    "gcode": ("gcode", "Run a UFACTORY G-code program, validated completely first."),
    "get": ("get", "Read a value: position, joints, tcp-offset, tcp-load, reduced-state..."),
    "gpio": ("gpio", "Tool and controller IO: digital, analog, functions, delayed and positional."),
    "gripper": ("gripper", "The Lite 6 gripper: open, close, stop, status."),
    "info": ("info", "Controller version, serial numbers and arm type."),
    "job": ("job", "Detached recipe runs (`run --detach`): list, status, wait, stop."),
    "kin": ("kin", "Kinematics on the controller: fk, ik, limit checks."),
    "log": ("log", "Record the report stream to a CSV or JSON-lines file."),
    "mode": ("mode", "Show or set the control mode."),
    "modbus": ("modbus", "The controller's standard Modbus-TCP server: the PLC's view, by name or address."),
    "monitor": ("monitor", "A live dashboard of state, joints, pose and IO."),
    "move": ("move", "Motion: joint, line, home, circle, arc (waits by default)."),
    "pause-for": ("pause_for", "Queue a pause of SECONDS in the motion buffer."),
    "ping": ("ping", "Check the connection: round-trip times of a few requests (exit 3 if none)."),
    "plot": ("plot", "Draw a `lite6 log` file: joints, pose, speed, IO over time, and the TCP path."),
    "proto": ("proto", "Every protocol register as a subcommand, with typed fields."),
    "raw": ("raw", "Send any register by number or name with raw parameter bytes."),
    "recipe": ("recipe", "Recipe tools: check or plot a recipe without moving the arm."),
    "recover": ("recover", "Clear errors and warnings, enable, set ready: the documented recovery."),
    "registers": ("registers", "List the protocol's registers, or show one in detail."),
    "report": ("report", "Read decoded reports from a report stream."),
    "run": ("run", "Run a YAML recipe (a motion sequence) on the arm."),
    "scene": ("scene", "Keep-out volumes: show them, check the arm against them."),
    "servo": ("servo", "Servo (streaming) mode: joint or line targets, or a CSV stream."),
    "set": ("set", "Change a setting: tcp-offset, tcp-load, sensitivities, limits, frames..."),
    "shell": ("shell", "Interactive shell: the same commands, with completion, history and a live status bar."),
    "sim": ("sim", "The controller simulator: serve it on TCP, reset it, inspect it, inject faults."),
    "state": ("state", "Show or set the motion state (ready, pause, stop)."),
    "status": ("status", "State, mode, error and warning, joints, pose, command count."),
    "system": ("system", "Controller system: reboot, shutdown, save or clear configuration..."),
    "traj": ("traj", "Trajectory recording, saving, loading and playback."),
    "tool": ("tool", "The tool's RS-485: baud rate, timeout, raw frames and Modbus-RTU requests."),
    "vacuum": ("gripper", "The Lite 6 vacuum gripper: on, off, status."),
    "velocity": ("velocity", "Joint or Cartesian velocity control."),
    "view": ("view", "The arm live in 3D in a browser (read-only), with a recipe's rehearsed path."),
    "warnings": ("errors", "Clear the controller's warning."),
}


class _Interruption(BaseException):
    """Carries a KeyboardInterrupt (Ctrl-C or app/signals.py's Terminated) past Click's main(),
    which would turn it into a bare Abort after a blank line on stderr."""

    def __init__(self, interruption: KeyboardInterrupt):
        super().__init__()
        self.interruption = interruption


class LazyGroup(SuggestingGroup):
    def invoke(self, ctx: click.Context):
        try:
            return super().invoke(ctx)
        except KeyboardInterrupt as exc:
            if isinstance(ctx.obj, Environment):  # now: closing the context closes the arm's connection
                stop_if_moved(ctx.obj, exc)
            raise _Interruption(exc) from None
        except ReplyLost as exc:  # a motion request unanswered: stop before the context closes
            if isinstance(ctx.obj, Environment):
                raise stop_after_lost_reply(ctx.obj, exc) from exc
            raise

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(set(COMMANDS) | set(self.commands))

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        if name in self.commands:
            return self.commands[name]
        entry = COMMANDS.get(name)
        if entry is None:
            return None
        module = importlib.import_module(f"lite6cli.cli.commands.{entry[0]}")
        attr = name.replace("-", "_") if hasattr(module, name.replace("-", "_")) else "command"
        return accept_global_options(getattr(module, attr))

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        rows = [(name, COMMANDS[name][1]) for name in sorted(COMMANDS)]
        with formatter.section("Commands"):
            formatter.write_dl(rows)


@click.group(
    cls=LazyGroup,
    context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100},
    epilog="\b\nExamples:\n  lite6 enable\n  lite6 move joint 30 0 60 0 60 0 --speed 30\n"
           "  lite6 move line 250 0 200 180 0 0 --speed 100\n  lite6 --json status\n"
           "  lite6 -r tcp://192.168.1.50 info",
)
@click.version_option(__version__, "-V", "--version", prog_name="lite6", message="%(prog)s %(version)s")
@click.option("-r", "--robot", metavar="TARGET", envvar="LITE6_ROBOT",
              help="sim (default), sim://NAME, tcp://HOST[:PORT] or HOST (also LITE6_ROBOT).")
@click.option(
    "--json", "json_", is_flag=True, expose_value=False, is_eager=True, callback=_set_json,
    help="Print exactly one JSON document on stdout (also LITE6_JSON=1).",
)
@click.option("--radians", is_flag=True, default=None, help="Angles in radians instead of degrees.")
@click.option("--timeout", type=TIMEOUT, default=None, metavar="SECONDS",
              help="Reply timeout (default 3 s, LITE6_TIMEOUT, or the config file).")
@click.option("--trace", is_flag=True, help="Show every frame sent and received on stderr.")
@click.option("--dry-run", is_flag=True, help="Encode and show the frames; connect to nothing.")
@click.option("-v", "--verbose", count=True, help="More detail on stderr.")
@click.option("--scene", metavar="FILE", envvar="LITE6_SCENE", default=None,
              help="Keep-out volumes no move may hit (YAML; see `lite6 scene --help`).")
@click.option("-i", "--inventory", metavar="FILE", envvar="LITE6_INVENTORY", default=None,
              help="Ansible-format inventory of arms for -r NAME / -r @GROUP (also LITE6_INVENTORY).")
@click.option("--forks", type=click.IntRange(1, 1000), default=10, show_default=True, metavar="N",
              help="With -r @GROUP or several -r: at most N arms at a time.")
@click.option("--serial", "serial_batch", type=click.IntRange(1, 1000), default=None, metavar="N",
              help="With -r @GROUP: in batches of N arms, one batch after another.")
@click.option("--stop-on-fault", is_flag=True, help="With -r @GROUP: the first arm that fails stops all.")
@click.option("--wait-lease", type=TIMEOUT, default=None, metavar="SECONDS",
              help="Wait this long for another lite6 moving the same arm (default: refuse at once).")
@click.option("--feedback", metavar="TYPES", default=None,
              help="Ask the controller for feedback frames on this command's own tasks and show each on "
                   "stderr as it comes: start, finish, trigger (comma-separated; the SDK's set_feedback_type).")
@click.pass_context
def cli(ctx: click.Context, robot: str | None, radians: bool | None, timeout: float | None,
        trace: bool, dry_run: bool, verbose: int, scene: str | None, inventory: str | None,
        forks: int, serial_batch: int | None, stop_on_fault: bool, wait_lease: float | None,
        feedback: str | None) -> None:
    """Command line, shell and simulator for the UFACTORY Lite 6 arm.

    The default target is the embedded simulator (`sim`), whose state persists
    between commands, so `lite6 enable` then `lite6 move joint ...` then
    `lite6 status` work on a fresh machine. Angles are degrees unless --radians.
    """
    from ..app import signals

    signals.install()  # SIGTERM and SIGHUP stop the arm as Ctrl-C does (not needed for --help)
    env: Environment = ctx.obj
    ctx.meta[GLOBALS_KEY] = {"robot": robot, "radians": radians, "timeout": timeout, "trace": trace,
                             "dry_run": dry_run, "verbose": verbose, "scene": scene}  # options after the verb add to these
    env.apply_options(robot, radians, timeout, trace, dry_run, verbose, scene)
    env.inventory_option = inventory
    env.wait_lease = wait_lease or 0.0
    if feedback is not None:
        from ..app.feedback import parse_types

        env.feedback_mask = parse_types(feedback)
    ctx.call_on_close(env.close)


def main(argv: list[str] | None = None) -> None:
    sys.exit(run(argv, Environment.from_os(argv)))


def run(argv: list[str] | None, env: Environment) -> int:
    """Run one command line; every outcome becomes its documented exit code."""
    env.typed = _typed_command
    env.checking = _checking
    return guarded(env, lambda: _run_click(argv, env))


def _checking() -> bool:
    """Does the command being run only check (`--check`): write nothing, the inventory's vars too."""
    ctx = click.get_current_context(silent=True)
    return bool(ctx is not None and ctx.params.get("check"))


def _typed_command() -> str | None:
    """The command being run, as typed without the program name: "gripper open"."""
    ctx = click.get_current_context(silent=True)
    return ctx.command_path.partition(" ")[2] or None if ctx is not None else None


def _run_click(argv: list[str] | None, env: Environment) -> int:
    from ..app.output import print_error

    try:
        code = cli.main(args=argv, prog_name="lite6", standalone_mode=False, obj=env)
    except _Interruption as carried:
        raise carried.interruption from None  # guarded() tells which signal it was
    except click.exceptions.NoArgsIsHelpError as exc:
        # a group without its subcommand (bare `lite6` too): that group's help, on a terminal or not;
        # bare `lite6` on a terminal never gets here (the entry point makes it `shell`)
        env.stdout.write(exc.ctx.get_help() + "\n")
        return 0
    except click.ClickException as exc:
        hint = None
        if isinstance(exc, click.UsageError) and exc.ctx is not None:
            hint = f"see '{exc.ctx.command_path} --help'"
        print_error(env, "usage", exc.format_message(), hint)
        return exc.exit_code
    except click.Abort:  # a prompt (click.confirm) answered with Ctrl-C or Ctrl-D
        env.stderr.write("\n")
        print_error(env, "interrupted", "interrupted")
        return EXIT_INTERRUPTED
    return code if isinstance(code, int) else 0
