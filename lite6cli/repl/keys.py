"""Keys: Ctrl-C clears the line; the stop key (default F2) stops the arm at the prompt *and* while a
command runs (a small reader on the terminal, since prompt-toolkit is not reading keys then); F4,
while a recipe runs, asks it to stop at the end of the current cycle (as `kill -USR1` does)."""

from __future__ import annotations

import os
import select
import threading
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ..app.fdread import read_until
from ..errors import BadInput

if TYPE_CHECKING:
    from .session import ShellSession
    from .statusbar import StatusModel

# keys the terminal or the prompt already give a meaning to
RESERVED = {"c-c", "c-d", "c-h", "c-i", "c-j", "c-m", "c-q", "c-r", "c-s", "c-z", "c-\\", "f3", "f4"}
CYCLE_KEY = "f4"  # while `run` runs a recipe: stop at the end of the current cycle


def check_stop_key(key: str) -> str:
    """A prompt-toolkit key name (f1..f24, c-x...) that may serve as the stop key."""
    from prompt_toolkit.keys import Keys

    name = key.strip().lower()
    try:
        Keys(name)
    except ValueError:
        raise BadInput(f"--stop-key {key!r}: not a key name (use f1..f12, or c-LETTER such as c-x)") from None
    if name in RESERVED or not (name.startswith("f") or name.startswith("c-")):
        raise BadInput(f"--stop-key {key!r} is taken (Ctrl-C, Ctrl-D, Tab, Enter, Ctrl-R, F3, F4...); "
                       "try f2 or f12")
    return name


def key_label(key: str) -> str:
    return key.upper() if key.startswith("f") else "Ctrl-" + key[2:].upper()


def key_sequences(key: str) -> list[bytes]:
    """The bytes terminals send for the key (several terminals, several spellings)."""
    from prompt_toolkit.input.ansi_escape_sequences import ANSI_SEQUENCES
    from prompt_toolkit.keys import Keys

    target = Keys(key)
    return sorted({seq.encode() for seq, k in ANSI_SEQUENCES.items() if k == target}, key=len, reverse=True)


def key_bindings(session: ShellSession, model: StatusModel, stop_key: str) -> Any:
    from prompt_toolkit.key_binding import KeyBindings
    from prompt_toolkit.search import stop_search

    kb = KeyBindings()
    label = key_label(stop_key)

    @kb.add("c-c")
    def _clear(event) -> None:
        """Ctrl-C at the prompt: forget the line (and a search), never leave."""
        if event.app.layout.is_searching:
            stop_search()
        buffer = event.app.current_buffer
        buffer.cancel_completion()
        buffer.reset()

    @kb.add(stop_key, eager=True)
    def _stop(event) -> None:
        threading.Thread(target=session.link.emergency_stop, args=(label,), name="lite6-stop", daemon=True).start()

    @kb.add("f3")
    def _toggle(event) -> None:
        model.show_pose = not model.show_pose
        event.app.invalidate()

    @kb.add(CYCLE_KEY)
    def _cycle_end(event) -> None:
        session.notify(f"lite6: {key_label(CYCLE_KEY)} asks a running recipe (`run FILE`) to stop at the end "
                       "of its cycle; no recipe is running")

    return kb


class StopKeyListener:
    """While a command runs: watch the terminal for the stop key (Ctrl-C still raises SIGINT), and
    for the `others` (the bytes of a key, what it does): F4 asks a recipe for the end of its cycle.

    Whatever else is typed meanwhile is kept in `typed`, for the next prompt, unless the stop key
    was pressed (`pressed`): after a stop, typed-ahead commands are dropped, not run.
    """

    def __init__(self, fd: int, sequences: list[bytes], on_key: Callable[[], None],
                 others: tuple[tuple[list[bytes], Callable[[], None]], ...] = ()):
        self.fd, self.sequences, self.on_key, self.others = fd, sequences, on_key, others
        self.typed = bytearray()
        self.pressed = False
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._saved: Any = None

    def __enter__(self) -> StopKeyListener:
        import termios
        import tty

        try:
            self._saved = termios.tcgetattr(self.fd)
            tty.setcbreak(self.fd, termios.TCSANOW)  # keys one by one, no echo; ISIG stays: Ctrl-C works
        except (termios.error, OSError):
            self._saved = None
            return self
        self._stop.clear()
        self.typed.clear()
        self.pressed = False
        self._thread = threading.Thread(target=self._run, name="lite6-stop-key", daemon=True)
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        import termios

        if exc and exc[0] is not None:  # an interrupted command: like the terminal, forget what was typed
            self.pressed = True
        self._stop.set()
        if self._thread is not None:
            self._thread.join(1)
            self._thread = None
        if self._saved is not None:
            try:
                termios.tcsetattr(self.fd, termios.TCSANOW, self._saved)
            except (termios.error, OSError):
                pass

    def _run(self) -> None:
        tail = b""
        longest = max((len(s) for s in (*self.sequences, *(q for seqs, _ in self.others for q in seqs))),
                      default=1)
        while not self._stop.is_set():
            try:
                ready, _, _ = select.select([self.fd], [], [], 0.05)
                if not ready:
                    continue
                data = os.read(self.fd, 64)
            except (OSError, ValueError):
                return
            if not data:
                return
            tail += data
            self.typed += data
            for seqs, action in self.others:
                seq = next((q for q in seqs if q in tail), None)
                if seq is not None:  # acted on here, not typed ahead
                    tail = tail.replace(seq, b"")
                    self.typed = self.typed.replace(seq, b"")
                    action()
            if any(seq in tail for seq in self.sequences):
                tail = b""
                self.typed.clear()
                self.pressed = True
                self.on_key()
            tail = tail[-longest:]


CPR_REQUEST = b"\x1b[6n"
CPR_WAIT = 0.5  # s a terminal has to answer; a terminal answers in milliseconds, ssh in a round trip


def probe_cpr(fd_in: int, fd_out: int, wait: float = CPR_WAIT) -> tuple[bool, bytes]:
    """Whether the terminal answers a cursor-position request, and the keys typed meanwhile.

    prompt-toolkit asks at every prompt and, until it has waited 2 s for an answer, waits up
    to 1 s after each line for one: a terminal that never answers (a pexpect pty, a serial
    console) costs a second per prompt. Asked once here, such a terminal is never asked again.
    """
    import re
    import termios
    import tty

    try:
        saved = termios.tcgetattr(fd_in)
    except termios.error:
        return False, b""
    answer = re.compile(rb"\x1b\[\d+;\d+R")
    try:
        tty.setcbreak(fd_in, termios.TCSANOW)  # no echo of the answer, no waiting for Enter
        os.write(fd_out, CPR_REQUEST)
        data = read_until(fd_in, lambda d: answer.search(d) is not None, wait, 1024)
    finally:
        termios.tcsetattr(fd_in, termios.TCSANOW, saved)
    found = answer.search(data)
    if found is None:
        return False, data
    return True, data[:found.start()] + data[found.end():]
