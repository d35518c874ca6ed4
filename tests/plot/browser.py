"""A real headless Chromium for page tests, driven over the DevTools protocol (a websocket).

Debian's `chromium` (CI installs it: .ci/run). No browser download: playwright's does not work
on a closed network. The flags keep Chromium from reaching out (background networking, updates,
sync) and give WebGL on the CPU (SwiftShader), as a machine with no GPU needs.
"""

from __future__ import annotations

import base64
import io
import json
import os
import shutil
import signal
import subprocess
import tempfile
import time
import urllib.request
from collections.abc import Callable
from typing import Any

CANDIDATES = ("chromium", "chromium-browser", "google-chrome", "chrome")
FLAGS = ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-default-apps", "--disable-extensions", "--mute-audio", "--hide-scrollbars",
         "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist")


def find() -> str | None:
    """The path of a Chromium, or None."""
    for name in (os.environ.get("LITE6_CHROMIUM", ""), *CANDIDATES):
        path = shutil.which(name) if name else None
        if path:
            return path
    return None


def wait_for(condition: Callable[[], Any], timeout: float, what: str, poll: float = 0.1) -> Any:
    """`condition()` once it is neither None nor False (its value), polling; AssertionError naming
    `what` after `timeout`."""
    deadline = time.monotonic() + timeout
    while True:
        value = condition()
        if value is not None and value is not False:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout:g} s waiting for {what}")
        time.sleep(poll)


class Page:
    """One tab of its own browser process, at `url`; close() ends the process and every process it
    started (the renderer, the GPU process: its own process group), on every path."""

    def __init__(self, url: str, width: int = 1100, height: int = 700, timeout: float = 120) -> None:
        from websockets.sync.client import connect

        exe = find()
        if exe is None:
            raise RuntimeError("no Chromium found")
        self.profile = tempfile.mkdtemp(prefix="lite6-chromium-")
        self.proc = subprocess.Popen(
            [exe, *FLAGS, f"--user-data-dir={self.profile}", "--remote-debugging-port=0",
             "--remote-debugging-address=127.0.0.1", f"--window-size={width},{height}", "about:blank"],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
            start_new_session=True)  # a group of its own: close() ends its children too
        self.timeout = timeout
        try:
            port_file = os.path.join(self.profile, "DevToolsActivePort")

            def devtools_port() -> int | None:  # the file's two lines, once Chromium has written both
                try:
                    lines = open(port_file).read().split("\n")
                except FileNotFoundError:
                    return None
                return int(lines[0]) if len(lines) >= 2 and lines[0].isdigit() and lines[1] else None

            port = wait_for(devtools_port, timeout, "Chromium's DevTools port")

            def page_target():
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=5) as r:
                    return next((t for t in json.load(r) if t.get("type") == "page"), None)

            target = wait_for(page_target, timeout, "the page's DevTools target")
            self.ws = connect(target["webSocketDebuggerUrl"], max_size=None, open_timeout=timeout)
        except BaseException:
            self.close()
            raise
        self._id = 0
        self.requests: list[str] = []  # every URL the page asked for (Network.requestWillBeSent)
        self.call("Network.enable")
        self.call("Page.enable")
        self.call("Page.navigate", url=url)  # after Network.enable: every request the page makes is seen

    def call(self, method: str, timeout: float | None = None, **params: Any) -> dict:
        """A DevTools call's result; a software-rendered page on a loaded machine may take its
        time to answer (a screenshot waits for a frame), so the deadline is the page's."""
        timeout = self.timeout if timeout is None else timeout
        self._id += 1
        ident = self._id
        self.ws.send(json.dumps({"id": ident, "method": method, "params": params}))
        deadline = time.monotonic() + timeout
        while True:
            msg = json.loads(self.ws.recv(timeout=max(0.1, deadline - time.monotonic())))
            if msg.get("method") == "Network.requestWillBeSent":
                self.requests.append(msg["params"]["request"]["url"])
            if msg.get("id") == ident:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})

    def evaluate(self, expression: str) -> Any:
        result = self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        return result.get("result", {}).get("value")

    def text(self) -> str:
        return self.evaluate("document.body ? document.body.innerText : ''") or ""

    def screenshot(self):
        """The page as a PIL image (RGB)."""
        from PIL import Image

        data = self.call("Page.captureScreenshot", format="png")["data"]
        return Image.open(io.BytesIO(base64.b64decode(data))).convert("RGB")

    def close(self) -> None:
        ws = getattr(self, "ws", None)
        if ws is not None:
            try:
                ws.close()
            except Exception:
                pass
        self.ended = end_group(self.proc)
        shutil.rmtree(self.profile, ignore_errors=True)


def end_group(proc: subprocess.Popen, grace: float = 10) -> bool:
    """End `proc` (started with start_new_session=True) and every process of its group: SIGTERM,
    then SIGKILL to whatever is left after `grace` seconds; reaped. True once none is left."""
    for sig in (signal.SIGTERM, signal.SIGKILL):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            break
        deadline = time.monotonic() + grace
        while time.monotonic() < deadline:
            proc.poll()  # the leader, once it exits, is a zombie until reaped here
            if not _group_alive(proc.pid):
                break
            time.sleep(0.05)
        else:
            continue
        break
    try:
        proc.wait(grace)
    except subprocess.TimeoutExpired:
        pass
    return not _group_alive(proc.pid)


def _group_alive(pgid: int) -> bool:
    """Does any process of group `pgid` live (a zombie does not count)?"""
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as fh:
                fields = fh.read().rpartition(")")[2].split()
        except OSError:
            continue
        if len(fields) > 2 and fields[0] != "Z" and int(fields[2]) == pgid:
            return True
    return False
