"""Suite-wide: no test leaves a background simulator running (docs/DESIGN.md §3)."""

from __future__ import annotations

import pytest

from .helpers import stop_simulators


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
