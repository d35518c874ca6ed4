"""Shell-only meta-commands. They start with a colon, so they never clash with the command tree."""

from __future__ import annotations

import math
import shlex
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from ..errors import EXIT_INTERRUPTED, EXIT_USAGE, BadInput, Lite6Error

if TYPE_CHECKING:
    from .lineenv import LineEnvironment
    from .session import ShellSession

Items = list[tuple[str, str]]  # (completion, help beside it)


@dataclass(frozen=True)
class Meta:
    usage: str
    help: str
    run: Callable[[ShellSession, list[str]], int]
    complete: Callable[[ShellSession, list[str], str], Items] | None = None


def run_meta(session: ShellSession, text: str) -> int:
    try:
        words = shlex.split(text, comments=True)
    except ValueError as exc:
        session.error(f"bad quoting: {exc}", kind="usage")
        return EXIT_USAGE
    meta = META.get(words[0])
    if meta is None:
        names = ", ".join(META)
        session.error(f"unknown meta-command {words[0]}", f"one of {names}; :help explains them", "usage")
        return EXIT_USAGE
    try:
        return meta.run(session, words[1:])
    except Lite6Error as exc:
        session.error(str(exc), exc.hint, exc.kind)
        return exc.exit_code


def _usage(name: str) -> BadInput:
    return BadInput(f"usage: {META[name].usage}")


def _choice(value: str, choices: tuple[str, ...], name: str) -> str:
    if value not in choices:
        raise BadInput(f"{name}: expected {' or '.join(choices)}, got {value!r}", hint=f"usage: {META[name].usage}")
    return value


def _words(*pairs: tuple[str, str]) -> Callable[[ShellSession, list[str], str], Items]:
    def complete(session: ShellSession, words: list[str], incomplete: str) -> Items:
        return [p for p in pairs if p[0].startswith(incomplete)] if not words else []

    return complete


# -- :help ------------------------------------------------------------------------------------------
KEYS = (("Tab", "complete commands, options, values, pose and trajectory names"),
        ("Ctrl-R", "search the history (Right arrow accepts a grey suggestion)"),
        ("Ctrl-C", "clear the line; while a command waits for motion: stop the arm"),
        ("{stop}", "stop the arm now, at any time"),
        ("F3", "status bar: joints / pose"),
        ("F4", "while `run FILE` runs: stop at the end of the current cycle (checkpoint, exit 0)"),
        ("Ctrl-D", "leave (also exit, quit)"))


def _help(session: ShellSession, args: list[str]) -> int:
    from ..cli.main import COMMANDS

    out = session.stdout
    out.write("Commands are lite6's, without `lite6`:  move line 250 0 200 180 0 0 --speed 50\n"
              "  COMMAND --help shows a command's help; help COMMAND too (a group's name alone as well).\n"
              "  Every line runs on this shell's target: -r/--robot for another arm is refused.\n"
              "  --json, --radians, --timeout, --trace and --dry-run last one line.\n\n")
    width = max(len(n) for n in COMMANDS)
    for name, (_mod, text) in sorted(COMMANDS.items()):
        if name != "shell":
            out.write(f"  {name:<{width}}  {text}\n")
    out.write("\nMeta-commands:\n")
    uwidth = max(len(m.usage) for m in META.values())
    for meta in META.values():
        out.write(f"  {meta.usage:<{uwidth}}  {meta.help}\n")
    out.write("\nKeys:\n")
    stop = getattr(session, "stop_key_name", "F2")
    for key, text in KEYS:
        out.write(f"  {key.format(stop=stop):<8}  {text}\n")
    return 0


# -- :json, :units ---------------------------------------------------------------------------------
def _json(session: ShellSession, args: list[str]) -> int:
    if len(args) > 1:
        raise _usage(":json")
    if args:
        session.json = _choice(args[0], ("on", "off"), ":json") == "on"
    session.say(f"json output {'on' if session.json else 'off'}")
    return 0


def _units(session: ShellSession, args: list[str]) -> int:
    if len(args) > 1:
        raise _usage(":units")
    if args:
        session.radians = _choice(args[0], ("deg", "rad"), ":units") == "rad"
    session.say(f"angles in {'radians' if session.radians else 'degrees'}; lengths in mm")
    return 0


# -- :watch ------------------------------------------------------------------------------------------
def _watch_args(args: list[str]) -> tuple[int | None, float, list[str]]:
    count = None
    if args[:1] in (["-n"], ["--count"]):
        if len(args) < 2 or not args[1].isdigit() or int(args[1]) < 1:
            raise _usage(":watch")
        count, args = int(args[1]), args[2:]
    if len(args) < 2:
        raise _usage(":watch")
    try:
        seconds = float(args[0])
    except ValueError:
        raise BadInput(f":watch: SECONDS = {args[0]!r} is not a number", hint=f"usage: {META[':watch'].usage}") from None
    if not 0.05 <= seconds <= 3600 or not math.isfinite(seconds):
        raise BadInput(f":watch: SECONDS = {seconds:g} is outside 0.05 .. 3600")
    if args[1] == ":watch":
        raise BadInput(":watch cannot watch itself")
    return count, seconds, args[1:]


def _watch(session: ShellSession, args: list[str]) -> int:
    count, seconds, command = _watch_args(args)
    line = shlex.join(command)
    clear = session.interactive and session.base.stdout_isatty and not session.json
    n, code = 0, 0
    try:
        with session.running(), session.recording_paused():
            while count is None or n < count:
                if clear:
                    session.stdout.write("\x1b[H\x1b[2J")
                    session.stdout.flush()
                left = f"{n + 1}/{count}" if count else f"{n + 1}"
                session.say(f"every {seconds:g} s: {line}   [{left}, {time.strftime('%H:%M:%S')}; Ctrl-C stops]")
                code = session.execute(line)
                n += 1
                if code == EXIT_INTERRUPTED:
                    break
                if count is None or n < count:
                    time.sleep(seconds)
    except KeyboardInterrupt:
        session.say("watch stopped")
        return 0
    return code


def _complete_watch(session: ShellSession, words: list[str], incomplete: str) -> Items:
    if words[:1] in (["-n"], ["--count"]):
        words = words[2:]
    if not words:
        return [("-n", "repeat COUNT times, then stop")] if "-n".startswith(incomplete) and incomplete else []
    from .words import complete_words

    return complete_words(session, words[1:], incomplete)


# -- :pose -------------------------------------------------------------------------------------------
def _pose(session: ShellSession, args: list[str]) -> int:
    if not args:
        raise _usage(":pose")
    action, rest = args[0], args[1:]
    if action == "list" and not rest:
        return _pose_list(session)
    if action in ("save", "go", "delete") and rest:
        if action == "save" and len(rest) == 1:
            return _pose_save(session, rest[0])
        if action == "delete" and len(rest) == 1:
            session.poses.delete(rest[0])
            session.say(f"pose {rest[0]} deleted")
            return 0
        if action == "go":
            return _pose_go(session, rest[0], rest[1:])
    raise _usage(":pose")


def _pose_save(session: ShellSession, name: str) -> int:
    from .poses import check_name

    check_name(name)
    joints, pose = session.where()
    session.poses.save(name, joints, pose)
    if session.recorder is not None:
        session.recorder.saved_names.add(name)
    session.say(f"pose {name} saved: joints {_fmt(joints)} (deg); pose {_fmt(pose)} (mm, deg)")
    return 0


def _pose_list(session: ShellSession) -> int:
    from ..app.output import emit, print_table

    env = session.line_env()
    data = {"poses": {n: p.as_dict() for n, p in sorted(session.poses.poses.items())},
            "units": {"angles": "deg", "lengths": "mm"}, "file": str(session.poses.path)}

    def human(e: LineEnvironment, d: dict) -> None:
        if not d["poses"]:
            e.stdout.write("no saved poses yet (`:pose save NAME` stores where the arm is)\n")
            return
        rows = [(n, _fmt(p["joints"]), _fmt(p["pose"]), p["saved"]) for n, p in d["poses"].items()]
        print_table(e, ("pose", "joints (deg)", "pose (mm, deg)", "saved"), rows)

    emit(env, data, human)
    return 0


def _pose_go(session: ShellSession, name: str, extra: list[str]) -> int:
    saved = session.poses.get(name)
    line = "--line" in extra
    extra = [a for a in extra if a != "--line"]
    kind, values = ("pose", saved.pose) if line else ("joints", saved.joints)
    if session.radians:
        values_typed = ([math.radians(v) for v in values] if kind == "joints"
                        else [*values[:3], *(math.radians(v) for v in values[3:])])
    else:
        values_typed = list(values)
    args = ["move", "line" if line else "joint", *(repr(float(v)) for v in values_typed), *extra]

    def recorded(env: LineEnvironment) -> None:
        if session.recorder is not None and env.invoked is not None:
            from .recorder import _options

            session.recorder.go(name, kind, values, _options(env.invoked[1], env.radians, not line))

    return session.run_tree(args, record=recorded)


def _complete_pose(session: ShellSession, words: list[str], incomplete: str) -> Items:
    actions = (("save", "store where the arm is under NAME"), ("list", "the saved poses"),
               ("go", "move there (joint move; --line for a straight line)"), ("delete", "forget NAME"))
    if not words:
        return [a for a in actions if a[0].startswith(incomplete)]
    if len(words) == 1 and words[0] in ("go", "delete", "save"):
        return [(n, _fmt(p.joints)) for n, p in sorted(session.poses.poses.items()) if n.startswith(incomplete)]
    if words[0] == "go" and len(words) >= 2:
        opts = (("--line", "straight line to the saved TCP pose"), ("--speed", "move speed"),
                ("--acc", "move acceleration"), ("--no-wait", "do not wait for the end"))
        return [o for o in opts if o[0].startswith(incomplete) and o[0] not in words]
    return []


def _fmt(values: list[float]) -> str:
    return " ".join(f"{v:.1f}".replace("-0.0", "0.0") if abs(v) < 0.05 else f"{v:.1f}" for v in values)


# -- :record -----------------------------------------------------------------------------------------
def _record(session: ShellSession, args: list[str]) -> int:
    from .recorder import Recorder, finish_recording, tool_in_force

    if not args:
        rec = session.recorder
        session.say(f"recording to {rec.path}: {len(rec.steps)} steps so far" if rec else "not recording")
        return 0
    if args == ["stop"]:
        finish_recording(session)
        return 0
    if len(args) != 1:
        raise _usage(":record")
    if session.recorder is not None:
        raise BadInput(f"already recording to {session.recorder.path}", hint="`:record stop` writes it first")
    path = Path(args[0]).expanduser()
    if not path.parent.is_dir():
        raise BadInput(f"cannot record to {path}: no directory {path.parent}")
    if path.is_dir():
        raise BadInput(f"cannot record to {path}: it is a directory")
    session.recorder = Recorder(path)
    session.recorder.setup = tool_in_force(session)
    note = " (it will be overwritten)" if path.exists() else ""
    session.say(f"recording motion to {path}{note}; `:record stop` writes the recipe")
    return 0


def _complete_record(session: ShellSession, words: list[str], incomplete: str) -> Items:
    if words:
        return []
    from .words import path_items

    items = [("stop", "write the recipe and stop recording")] if "stop".startswith(incomplete) else []
    return items + path_items(incomplete)


# -- :teach ------------------------------------------------------------------------------------------
def _teach(session: ShellSession, args: list[str]) -> int:
    if len(args) != 1:
        raise _usage(":teach")
    on = _choice(args[0], ("on", "off"), ":teach") == "on"
    code = session.run_tree(["mode", "set", "teach" if on else "position"], record=False)
    if code == 0:
        session.say("teach mode: guide the arm by hand; `:pose save NAME` stores where it is; `:teach off` ends"
                    if on else "teach mode off: position control")
    return code


META: dict[str, Meta] = {
    ":help": Meta(":help", "this help", _help),
    ":json": Meta(":json on|off", "print one JSON document per command (like --json)", _json,
                  _words(("on", "JSON output"), ("off", "human output"))),
    ":units": Meta(":units deg|rad", "angles in degrees or radians (like --radians)", _units,
                   _words(("deg", "degrees"), ("rad", "radians"))),
    ":watch": Meta(":watch [-n COUNT] SECONDS COMMAND", "repeat COMMAND every SECONDS (Ctrl-C stops)",
                   _watch, _complete_watch),
    ":pose": Meta(":pose save|go|delete NAME, :pose list", "saved poses (session and poses file)",
                  _pose, _complete_pose),
    ":record": Meta(":record FILE, :record stop", "write the motion typed meanwhile as a recipe",
                    _record, _complete_record),
    ":teach": Meta(":teach on|off", "teach mode for hand-guiding", _teach,
                   _words(("on", "joint teaching: guide the arm by hand"), ("off", "back to position control"))),
}
