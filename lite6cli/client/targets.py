"""Target strings: `sim`, `sim://NAME`, `tcp://HOST[:PORT]` or a bare `HOST[:PORT]`."""

from __future__ import annotations

from collections.abc import Mapping

from ..errors import BadInput
from ..protocol.names import name_problem
from ..protocol.ports import CONTROL_PORT
from ..records import Record

DEFAULT_PORT = CONTROL_PORT


class Target(Record):
    """Where commands go: the embedded simulator (kind "sim", by name) or a controller on TCP."""

    __slots__ = ("kind", "name", "host", "port")

    def __init__(self, kind: str, name: str = "default", host: str = "", port: int = DEFAULT_PORT):
        self.kind = kind
        self.name = name
        self.host = host
        self.port = port

    def __str__(self) -> str:
        return f"sim://{self.name}" if self.kind == "sim" else f"tcp://{self.host}:{self.port}"


def parse_target(text: str) -> Target:
    text = text.strip()
    if text in ("", "sim"):
        return Target("sim")
    if text.startswith("sim://"):
        name = text[len("sim://"):] or "default"
        problem = name_problem(name)
        if problem is not None:
            raise BadInput(f"bad simulator name in target {text!r}: it {problem}")
        return Target("sim", name=name)
    rest = text[len("tcp://"):] if text.startswith("tcp://") else text
    guess = _mistyped_scheme(text)
    if guess is not None:
        raise BadInput(f"target {text!r}: did you mean {guess!r}? (use sim, sim://NAME or tcp://HOST[:PORT])")
    if "://" in rest:
        raise BadInput(f"unknown target scheme in {text!r} (use sim, sim://NAME or tcp://HOST[:PORT])")
    host, sep, port_text = rest.rpartition(":")
    if not sep:
        host, port_text = rest, str(DEFAULT_PORT)
    if not host:
        raise BadInput(f"target {text!r} has no host")
    try:
        port = int(port_text)
    except ValueError:
        raise BadInput(f"target {text!r}: port {port_text!r} is not a number") from None
    if not 1 <= port <= 65535:
        raise BadInput(f"target {text!r}: port out of range")
    return Target("tcp", host=host, port=port)


def _mistyped_scheme(text: str) -> str | None:
    """`sim:/default`, `sim:left`, `smi://left`, `tcp:/host`: the target meant, or None. A host
    and its port (`arm:502`, `localhost:1502`) is not a scheme."""
    head, sep, tail = text.partition(":")
    if not sep or text.startswith(("sim://", "tcp://")):
        return None
    body = tail.lstrip("/")
    if not head.isalpha() or not body or (body.isdigit() and "/" not in tail):
        return None
    word = head.lower()
    for scheme in ("sim", "tcp"):  # one letter wrong, missing, extra, or two swapped (not ftp)
        if sorted(word) == sorted(scheme) or _one_edit(word, scheme):
            return f"{scheme}://{body}"
    return None


def _one_edit(a: str, b: str) -> bool:
    if abs(len(a) - len(b)) > 1:
        return False
    if len(a) == len(b):
        return sum(x != y for x, y in zip(a, b)) == 1
    short, long_ = sorted((a, b), key=len)
    return any(long_[:i] + long_[i + 1:] == short for i in range(len(long_)))


def resolve_target(option: str | None, environ: Mapping[str, str], config: Mapping[str, object]) -> Target:
    """-r/--robot, else LITE6_ROBOT, else the config file's `robot`, else the simulator."""
    for value in (option, environ.get("LITE6_ROBOT"), config.get("robot")):
        if value:
            return parse_target(str(value))
    return Target("sim")
