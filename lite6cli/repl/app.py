"""The two ways the shell runs: an interactive prompt on a terminal, or a script read from stdin."""

from __future__ import annotations

import contextlib
import sys
import threading
from collections.abc import Iterable, Iterator
from typing import Any, TextIO

from ..app.env import Environment
from ..app.signals import Terminated
from ..errors import EXIT_INTERRUPTED
from .session import ExitShell, ShellSession

PREWARM_AFTER = 0.3  # s after start-up: import every command module, so the first Tab is fast


def start(env: Environment, *, keep_going: bool = False, stop_key: str = "f2", status: bool = True,
          stdin: TextIO | None = None) -> int:
    """`lite6 shell`: interactive when stdin is a terminal, else a script of lines from stdin."""
    stream = stdin if stdin is not None else sys.stdin
    if _isatty(stream):
        from .keys import check_stop_key

        key = check_stop_key(stop_key)
        return run_interactive(ShellSession(env, interactive=True), stop_key=key, status=status)
    return run_script(ShellSession(env), stream, keep_going=keep_going)


def run_script(session: ShellSession, lines: Iterable[str], *, keep_going: bool = False) -> int:
    """Each line as a command, no prompt and no colour; the first failure ends it (unless keep_going)."""
    first_failure = 0
    try:
        for n, line in enumerate(lines, 1):
            try:
                code = session.execute(line)
            except ExitShell as exc:
                return exc.code or first_failure
            except KeyboardInterrupt as exc:
                if isinstance(exc, Terminated):  # between lines: nothing is waiting to be stopped
                    session.link.stop_if_moving()
                    return 128 + exc.signum
                session.say("lite6: interrupted")
                code = EXIT_INTERRUPTED
            if code:
                if not keep_going or code == EXIT_INTERRUPTED:
                    session.say(f"lite6 shell: stopped at line {n} (exit {code}): {line.strip()}")
                    return code
                first_failure = first_failure or code
        return first_failure
    finally:
        session.close()


def run_interactive(session: ShellSession, *, stop_key: str = "f2", status: bool = True,
                    pt_input: Any = None, pt_output: Any = None) -> int:
    """The prompt loop; only exit, quit, `exit N` or Ctrl-D end it."""
    from prompt_toolkit import PromptSession
    from prompt_toolkit.auto_suggest import AutoSuggestFromHistory
    from prompt_toolkit.shortcuts import CompleteStyle
    from prompt_toolkit.styles import Style

    from . import statusbar as sb
    from .completer import ShellCompleter, prewarm
    from .history import SafeFileHistory
    from .keys import key_bindings, key_label
    from .paths import history_path

    env = session.base
    label = key_label(stop_key)
    session.stop_key_name = label
    model = sb.StatusModel(target=session.link.describe_target())
    arm = session.connect()
    if arm is not None:
        _greet(session, arm, label)
    poller = sb.StatusPoller(session, model) if status and not session.dry_run else None

    def toolbar() -> Any:
        rec = session.recorder.path.name if session.recorder is not None else None
        if poller is None:
            return [("class:toolbar.target", f" {model.target} "),
                    ("class:toolbar.key", f" | {label} stop" if not session.dry_run else "")]
        try:
            from prompt_toolkit.application import get_app

            width = get_app().output.get_size().columns
        except Exception:  # no running application (a test): the whole bar
            width = None
        return sb.toolbar(model, radians=session.radians, recording=rec, stop_key=label, json=session.json,
                          width=width)

    def message() -> Any:
        if poller is None:
            return [("class:prompt.target", model.target), ("class:prompt", "> ")]
        return sb.prompt(model)

    typed = b""
    if pt_output is None and pt_input is None:
        pt_output, typed = _terminal_output()
    ps: PromptSession = PromptSession(
        message=message, bottom_toolbar=toolbar, refresh_interval=0.3 if poller else 0,
        completer=ShellCompleter(session), complete_while_typing=False, complete_style=CompleteStyle.COLUMN,
        history=SafeFileHistory(history_path(env.environ), env.warn), auto_suggest=AutoSuggestFromHistory(),
        enable_history_search=False, key_bindings=key_bindings(session, model, stop_key),
        style=Style.from_dict(sb.STYLE), input=pt_input, output=pt_output, mouse_support=False)
    if typed:
        _type_ahead(ps, typed)
    notes = _Notes(session, ps)
    session.notify = notes.notify
    listener = _listener(session, stop_key, label) if pt_input is None else None
    session.running = _Running(poller, listener, ps)
    warm = threading.Timer(PREWARM_AFTER, prewarm)  # once the first prompt is up, not competing with it
    warm.daemon = True
    warm.start()
    if poller is not None:
        poller.start()
    code = 0
    try:
        while True:
            if poller is not None:
                poller.refresh_now()
                poller.resume()
            try:
                text = ps.prompt()
            except EOFError:
                break
            except KeyboardInterrupt as exc:  # only if a binding let one through: never leave for it
                if isinstance(exc, Terminated):  # SIGTERM, SIGHUP (the terminal closed): leave
                    session.link.stop_if_moving()
                    code = 128 + exc.signum
                    break
                continue
            finally:
                if poller is not None:
                    poller.pause()
                notes.flush()
            try:
                session.execute(text)
            except ExitShell as exc:
                code = exc.code
                break
            except KeyboardInterrupt as exc:
                if isinstance(exc, Terminated):
                    session.link.stop_if_moving()
                    code = 128 + exc.signum
                    break
                session.say("lite6: interrupted")
            notes.flush()
    finally:
        if poller is not None:
            poller.stop()
        session.notify = session.say
        session.close()
    return code


def _greet(session: ShellSession, arm: Any, label: str) -> None:
    fw = arm.version.get("firmware") if arm.version else None
    about = f" (firmware {'.'.join(map(str, fw))})" if fw else ""
    session.say(f"lite6 shell on {session.link.describe_target()}{about}. Tab completes, :help explains, "
                f"{label} stops the arm, Ctrl-D leaves.")


def _terminal_output() -> tuple[Any, bytes]:
    """prompt-toolkit's output for this terminal, told not to ask for the cursor position when
    the terminal does not answer (asked once: repl/keys.py probe_cpr); and keys typed meanwhile."""
    from prompt_toolkit.output.defaults import create_output

    from .keys import probe_cpr

    output = create_output()
    if not getattr(output, "responds_to_cpr", False):
        return output, b""
    try:
        fd_in, fd_out = sys.stdin.fileno(), output.fileno()
    except (AttributeError, ValueError, OSError):
        return output, b""
    answers, typed = probe_cpr(fd_in, fd_out)
    if not answers:
        output.enable_cpr = False
    return output, typed


def _listener(session: ShellSession, stop_key: str, label: str) -> Any:
    from .keys import CYCLE_KEY, StopKeyListener, key_label, key_sequences

    try:
        fd = sys.stdin.fileno()
    except (AttributeError, ValueError, OSError):
        return None
    session.cycle_key_name = key_label(CYCLE_KEY)
    return StopKeyListener(fd, key_sequences(stop_key), lambda: session.link.emergency_stop(label),
                           others=((key_sequences(CYCLE_KEY), lambda: _cycle_end(session)),))


def _cycle_end(session: ShellSession) -> None:
    """The cycle key while a command runs: a recipe's graceful stop (the run says it heard it)."""
    from ..app.signals import request_cycle_end

    if not request_cycle_end():
        session.notify(f"lite6: {session.cycle_key_name}: no recipe is running (it asks `run FILE` to stop "
                       "at the end of its cycle)")


class _Running:
    """Around each command: no status polling, the stop key watched, typed-ahead keys kept.
    Re-entrant: `:watch` holds it across its repeats, and each repeat's command enters it again."""

    def __init__(self, poller: Any, listener: Any, ps: Any):
        self.poller, self.listener, self.ps = poller, listener, ps
        self.depth = 0

    @contextlib.contextmanager
    def __call__(self) -> Iterator[None]:
        self.depth += 1
        try:
            if self.depth > 1:
                yield
                return
            if self.poller is not None:
                self.poller.pause()
            if self.listener is None:
                yield
                return
            with self.listener:
                yield
            if self.listener.typed and not self.listener.pressed:
                _type_ahead(self.ps, bytes(self.listener.typed))
        finally:
            self.depth -= 1


def _type_ahead(ps: Any, data: bytes) -> None:
    """Hand keys typed while a command ran to the next prompt (as a terminal would)."""
    from prompt_toolkit.input.typeahead import store_typeahead
    from prompt_toolkit.input.vt100_parser import Vt100Parser

    keys: list[Any] = []
    parser = Vt100Parser(keys.append)
    # the terminal's ICRNL turned Enter into "\n" while the command ran; the prompt wants "\r"
    parser.feed(data.replace(b"\n", b"\r").decode("utf-8", errors="replace"))
    parser.flush()
    store_typeahead(ps.input, keys)


class _Notes:
    """Messages from other threads (stop key, reconnection): printed above the prompt when it is up."""

    def __init__(self, session: ShellSession, ps: Any):
        self.session, self.ps = session, ps
        self._pending: list[str] = []
        self._lock = threading.Lock()

    def notify(self, text: str) -> None:
        with self._lock:
            self._pending.append(text)
        app = self.ps.app
        loop = getattr(app, "loop", None)
        if app.is_running and loop is not None:
            from prompt_toolkit.application import run_in_terminal

            try:
                loop.call_soon_threadsafe(lambda: run_in_terminal(self.flush))
                return
            except RuntimeError:  # the loop just closed: printed after the prompt returns
                return
        self.flush(over_progress=True)  # no prompt on screen (a command is running): print now

    def flush(self, over_progress: bool = False) -> None:
        with self._lock:
            pending, self._pending = self._pending, []
        if pending and over_progress and self.session.base.stderr_isatty:
            self.session.stderr.write("\r\x1b[K")  # a command's progress line is being rewritten there
        for text in pending:
            self.session.say(text)


def _isatty(stream: Any) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False
