"""Run the command tree in-process (fast), capturing what it prints and sends."""

from __future__ import annotations

import io
import re
from dataclasses import dataclass

from lite6cli.app.env import Environment
from lite6cli.cli.main import run

_SENT = re.compile(r"^-> ([0-9a-f ]+?)  ", re.M)


@dataclass
class Result:
    exit_code: int
    exception: BaseException | None = None


def invoke(args: list[str], environ: dict[str, str]):
    """Like the `lite6` process: same error handling and exit codes, in this process."""
    env = Environment(stdout=io.StringIO(), stderr=io.StringIO(), environ=environ)
    env.json = "--json" in args
    try:
        code = run(list(args), env)
    except BaseException as exc:  # anything escaping run() is a bug the test should show
        return Result(-1, exc), env
    return Result(code), env


def sent_registers(stderr: str) -> list[int]:
    return [bytes.fromhex(m.group(1))[6] for m in _SENT.finditer(stderr)]


def runner(environ: dict[str, str]):
    """`run(*args)`: `lite6 ARGS` in this process on `environ`'s private embedded simulator, as
    (exit code, stdout, stderr); anything escaping the command fails the test."""

    def run(*args: str) -> tuple[int, str, str]:
        result, env = invoke(list(args), environ)
        assert result.exception is None, result.exception
        return result.exit_code, env.stdout.getvalue(), env.stderr.getvalue()

    return run


def traced(environ: dict[str, str], *args: str, code: int = 0) -> tuple[str, str]:
    """`lite6 --trace ARGS` in this process, expected to exit `code`: (stdout, stderr), the frames
    sent on stderr (`sent_registers` reads them)."""
    result, env = invoke(["--trace", *args], environ)
    out, err = env.stdout.getvalue(), env.stderr.getvalue()
    assert result.exception is None, result.exception
    assert result.exit_code == code, (args, out, err)
    return out, err


def traced_json(environ: dict[str, str], *args: str, code: int = 0):
    """As `traced` with --json: (the document, stderr)."""
    import json

    out, err = traced(environ, "--json", *args, code=code)
    return json.loads(out), err
