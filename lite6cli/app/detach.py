"""A process fully detached from the command that starts it (docs/DESIGN.md §3).

The background simulator (app/simhost.py) and a detached recipe run (app/jobs.py) are started
the one way: a session of their own (no controlling terminal, so a closed window or Ctrl-C in
it never reaches them), stdin from /dev/null, stdout and stderr to the caller's files, no
other descriptor inherited but those passed, and this package first on PYTHONPATH wherever
the child starts (its cwd may be /).
"""

from __future__ import annotations

import os

TYPE_CHECKING = False
if TYPE_CHECKING:
    import subprocess
    from collections.abc import Mapping, Sequence
    from typing import IO


def spawn(argv: Sequence[str], stdout: IO[bytes], stderr: IO[bytes], environ: Mapping[str, str], *,
          cwd: str = "/", pass_fds: Sequence[int] = (), drop: Sequence[str] = ()) -> subprocess.Popen[bytes]:
    """Start `argv` detached; `drop`: variables the child must not inherit. OSError if it cannot."""
    import subprocess

    child_env = {k: v for k, v in environ.items() if k not in drop}
    here = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    child_env["PYTHONPATH"] = os.pathsep.join(p for p in (here, environ.get("PYTHONPATH")) if p)
    return subprocess.Popen(list(argv), stdin=subprocess.DEVNULL, stdout=stdout, stderr=stderr,
                            pass_fds=tuple(pass_fds), cwd=cwd, env=child_env, start_new_session=True)
