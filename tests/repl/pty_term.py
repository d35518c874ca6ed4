"""A pseudo-terminal driver for the one end-to-end test: answers the prompt's cursor-position
requests like a terminal does, and matches on the text with the escape sequences taken out."""

from __future__ import annotations

import re
import time

import pexpect

CPR_REQUEST = "\x1b[6n"
_ESCAPES = re.compile(r"\x1b\[[0-9;?]*[ -/]*[@-~]|\x1b[()][0-9A-Za-z]|\x1b[=>78]|[\x07\x08\r]")


def clean(text: str) -> str:
    return _ESCAPES.sub("", text)


class Term:
    def __init__(self, argv: list[str], env: dict[str, str], rows: int = 30, cols: int = 200,
                 answer_cpr: bool = True):
        self.answer_cpr = answer_cpr  # False: a terminal that never answers (a serial console)
        self.cpr_requests = 0
        self.child = pexpect.spawn(argv[0], argv[1:], env=env, dimensions=(rows, cols), encoding="utf-8",
                                   timeout=10)
        self.raw = ""
        self.text = ""
        self.mark = 0  # searches start here

    def __enter__(self) -> Term:
        return self

    def __exit__(self, *exc_info: object) -> None:
        """The child never outlives its test."""
        if self.child.isalive():
            self.child.terminate(force=True)

    def _pump(self, wait: float) -> None:
        try:
            data = self.child.read_nonblocking(65536, timeout=wait)
        except pexpect.TIMEOUT:
            return
        self.raw += data
        self.cpr_requests += data.count(CPR_REQUEST)
        if CPR_REQUEST in data and self.answer_cpr:
            for _ in range(data.count(CPR_REQUEST)):
                self.child.send("\x1b[1;1R")
        self.text = clean(self.raw)

    def expect(self, pattern: str, timeout: float = 10.0) -> re.Match:
        """Wait until `pattern` appears after the mark; move the mark past it."""
        regex = re.compile(pattern)
        deadline = time.monotonic() + timeout
        while True:
            m = regex.search(self.text, self.mark)
            if m:
                self.mark = m.end()
                return m
            left = deadline - time.monotonic()
            if left <= 0:
                raise AssertionError(f"{pattern!r} did not appear; screen text after mark:\n"
                                     f"{self.text[self.mark:][-3000:]}")
            try:
                self._pump(min(left, 0.1))
            except pexpect.EOF:
                raise AssertionError(f"the shell ended before {pattern!r}:\n{self.text[-3000:]}") from None

    def settle(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            try:
                self._pump(0.05)
            except pexpect.EOF:
                return

    def send(self, text: str) -> None:
        self.child.send(text)

    def sendline(self, text: str) -> None:
        self.child.send(text + "\r")

    def wait_exit(self, timeout: float = 10.0) -> int:
        deadline = time.monotonic() + timeout
        while self.child.isalive() and time.monotonic() < deadline:
            try:
                self._pump(0.1)
            except pexpect.EOF:
                break
        self.child.close()
        return self.child.exitstatus
