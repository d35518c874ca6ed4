"""Suite-wide: no test leaves a background simulator running (docs/DESIGN.md §3), and every test
starts its children with default signal dispositions however the suite was launched."""

from __future__ import annotations

import signal

import pytest
from hypothesis import settings

from .helpers import stop_simulators

# no example database in the checkout (.hypothesis/): the suite writes nothing into the source tree;
# no per-example deadline: it measures the machine (a loaded one fails it), not the code
settings.register_profile("lite6", database=None, deadline=None)
settings.load_profile("lite6")


@pytest.fixture(scope="session", autouse=True)
def no_simulator_left(tmp_path_factory):
    """A test that builds its environment from this process's gets a private state and config
    home too (never the user's). After the whole run: every simulator a test started under the
    temporary homes has been stopped by that test; any still running is stopped here and fails
    the run."""
    home = tmp_path_factory.mktemp("session-home")
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("XDG_STATE_HOME", str(home / "state"))
        mp.setenv("XDG_CONFIG_HOME", str(home / "config"))
        yield
    left = stop_simulators(tmp_path_factory.getbasetemp())
    assert not left, f"tests left simulators running: {', '.join(left)}"


@pytest.fixture(autouse=True)
def this_test_leaves_no_simulator(request):
    """Per test: a background simulator it started under its own tmp_path is stopped by the end
    (so a leak is blamed on the test that made it, not on the run)."""
    # asked for before the test runs, so that tmp_path is still there when this one ends
    home = request.getfixturevalue("tmp_path") if "tmp_path" in request.fixturenames else None
    yield
    if home is None:
        return
    left = stop_simulators(home)
    assert not left, f"{request.node.nodeid} left simulators running: {', '.join(left)}"


# Signals a launcher may leave ignored: `nohup` ignores SIGHUP, a shell's `&` ignores SIGINT and
# SIGQUIT. An ignored disposition survives exec, and lite6 rightly keeps an inherited "ignore"
# (docs/DESIGN.md §3), so without this every child a test starts would be deaf to the signal the
# test sends it.
_LAUNCH_SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGHUP", "SIGTERM", "SIGQUIT",
                                                          "SIGUSR1", "SIGUSR2") if hasattr(signal, name))


def _still_ignored(signum: int, frame: object) -> None:
    """Stands in for an inherited SIG_IGN in the test process: the signal is still ignored here,
    but a caught signal (unlike an ignored one) is reset to the default in an exec'd child."""


@pytest.fixture(autouse=True)
def children_start_with_default_signals():
    """Before each test: no signal of _LAUNCH_SIGNALS is SIG_IGN in this process (so none is in
    the test's children; SIGINT raises KeyboardInterrupt as in a plain launch). After it: the dispositions it found, whatever the test changed."""
    found = {signum: signal.getsignal(signum) for signum in _LAUNCH_SIGNALS}
    for signum, handler in found.items():
        if handler == signal.SIG_IGN:  # SIGINT: what Python installs when it starts with the default
            signal.signal(signum, signal.default_int_handler if signum == signal.SIGINT else _still_ignored)
    yield
    for signum, handler in found.items():
        if signal.getsignal(signum) is not handler and handler is not None:
            signal.signal(signum, handler)
