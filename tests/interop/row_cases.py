"""The shapes of docs/COVERAGE.md's row comparisons and the one way each is checked.

Every friendly row of docs/COVERAGE.md is compared with the SDK entry it claims, by one of:

- `Frames`: `lite6 --dry-run --trace ARGS` sends the frames the SDK's own command object writes
  for the same call (tests/interop/sdk_frames.py captures them), transaction ids aside. `equal`:
  the same frames; `contains`: the command shows more than this entry (`lite6 info`, `lite6
  errors`), and the SDK's frames appear among ours in the SDK's order.
- `Shown`: entries the SDK answers from its report socket or its own memory (properties, the
  report callbacks) send no request to compare; on one simulator, what `lite6 --json ARGS` shows
  equals what the SDK entry returns.
- a test of its own, named in a module's `OWN_TESTS` (entry -> test function name), for rows
  neither shape fits (client-side settings, live motion).

tests/cli/test_coverage_table.py checks that every friendly row is compared by one of them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Frames:
    entry: str
    args: tuple[str, ...]
    sdk: Callable[[Any], Any]  # called with the SDK's UxbusCmdTcp
    match: str = "equal"  # or "contains"

    def __post_init__(self) -> None:
        assert self.match in ("equal", "contains"), self.match


@dataclass(frozen=True)
class Shown:
    entry: str
    args: tuple[str, ...]  # lite6's arguments, `--json` is added
    ours: Callable[[Any], Any]  # lite6's JSON document -> the value
    theirs: Callable[[Any], Any]  # the SDK's XArmAPI -> the value
    tol: float = 1e-3  # for numbers, element-wise


def _hex(frames: list[bytes]) -> list[str]:
    return [f[2:].hex(" ") for f in frames]  # transaction ids aside


def check_frames(tmp_path: Any, case: Frames) -> None:
    """Run the case: lite6's dry-run frames against the SDK's for the same call."""
    from .sdk_frames import capture
    from .test_sdk_commands import ours

    mine, theirs = _hex(ours(tmp_path, *case.args)), _hex(capture(case.sdk))
    assert theirs, f"{case.entry}: the SDK call wrote no frame"
    if case.match == "equal":
        assert mine == theirs
    else:
        it = iter(mine)
        assert all(any(f == m for m in it) for f in theirs), (mine, theirs)


def close(a: Any, b: Any, tol: float) -> bool:
    """Equal, numbers within tol, element-wise through lists, tuples and dicts."""
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(close(a[k], b[k], tol) for k in a)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(close(x, y, tol) for x, y in zip(a, b))
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return abs(a - b) <= tol
    return bool(a == b)


def covered(module: Any) -> set[str]:
    """The entries a test module compares: its CASES' and SHOWN's entries and its OWN_TESTS."""
    cases = list(getattr(module, "CASES", [])) + list(getattr(module, "SHOWN", []))
    own = getattr(module, "OWN_TESTS", {})
    for entry, test in own.items():
        assert callable(getattr(module, test, None)), f"{module.__name__}: no test {test} for {entry}"
    return {c.entry for c in cases if isinstance(c, (Frames, Shown))} | set(own)


def check_shown(sdk: Any, port: int, tmp_path: Any, case: Shown) -> None:
    """Run the case on one simulator (control port `port`): lite6's value against the SDK's."""
    import json

    from tests.helpers import private_env
    from tests.inprocess import invoke

    result, env = invoke(["-r", f"tcp://127.0.0.1:{port}", "--json", *case.args], private_env(tmp_path))
    assert result.exit_code == 0, env.stderr.getvalue()
    mine, theirs = case.ours(json.loads(env.stdout.getvalue())), case.theirs(sdk)
    assert close(mine, theirs, case.tol), (case.entry, mine, theirs)


def sdk_value(entry: str, *args: Any, **kwargs: Any) -> Callable[[Any], Any]:
    """For `Shown.theirs`: the SDK entry's value (its code 0 asserted)."""
    def call(sdk: Any) -> Any:
        code, value = getattr(sdk, entry)(*args, **kwargs)
        assert code == 0, (entry, code)
        return value
    return call


class StudioForward:
    """The SDK's Studio HTTP session (XArmAPI._studio's), its POSTs to the controller's port 18333
    sent on to a simulator's shifted Studio port instead; the reply as the SDK reads it."""

    def __init__(self, studio_port: int, path: str) -> None:
        self.port, self.path = studio_port, path

    def post(self, url: str, data: str, timeout: Any = None) -> Any:
        import json
        import urllib.request

        assert url == f"http://127.0.0.1:18333{self.path}", url
        req = urllib.request.Request(f"http://127.0.0.1:{self.port}{self.path}", data=data.encode())
        with urllib.request.urlopen(req, timeout=5) as rsp:
            status, body = rsp.status, rsp.read()
        return type("Reply", (), {"status_code": status, "json": staticmethod(lambda: json.loads(body))})()

    def close(self) -> None:
        pass
