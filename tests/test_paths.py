"""lite6cli/paths.py: the XDG locations, and the one atomic write every saved file goes through."""

from __future__ import annotations

import os

import pytest

from lite6cli import paths


def test_state_and_config_follow_the_xdg_variables(tmp_path):
    environ = {"XDG_STATE_HOME": str(tmp_path / "s"), "XDG_CONFIG_HOME": str(tmp_path / "c")}
    assert paths.state_dir(environ) == os.path.join(tmp_path, "s", "lite6")
    assert paths.state_dir(environ, "sim", "a.json") == os.path.join(tmp_path, "s", "lite6", "sim", "a.json")
    assert paths.config_path(environ) == os.path.join(tmp_path, "c", "lite6", "config.yaml")


def test_unset_or_empty_variables_mean_the_home_defaults():
    home = os.path.expanduser("~")
    for environ in ({}, {"XDG_STATE_HOME": "", "XDG_CONFIG_HOME": ""}):
        assert paths.state_dir(environ) == os.path.join(home, ".local", "state", "lite6")
        assert paths.config_path(environ) == os.path.join(home, ".config", "lite6", "config.yaml")


def test_write_atomically_creates_the_folder_and_replaces_the_file(tmp_path):
    target = tmp_path / "new" / "deeper" / "file.json"
    paths.write_atomically(target, "first\n")
    assert target.read_text() == "first\n"
    paths.write_atomically(str(target), b"second\n")
    assert target.read_bytes() == b"second\n"
    assert os.listdir(target.parent) == ["file.json"]  # no temporary file left behind


def test_a_failed_write_leaves_the_old_file_and_no_temporary_file(tmp_path, monkeypatch):
    target = tmp_path / "poses.json"
    target.write_text("old")

    def broken_fsync(fd: int) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(paths.os, "fsync", broken_fsync)
    with pytest.raises(OSError, match="No space"):
        paths.write_atomically(target, "new")
    assert target.read_text() == "old"
    assert os.listdir(tmp_path) == ["poses.json"]


def test_a_write_that_cannot_rename_cleans_up_too(tmp_path):
    target = tmp_path / "a-folder"
    target.mkdir()
    (target / "inside").write_text("x")  # os.replace cannot put a file over a non-empty folder
    with pytest.raises(OSError):
        paths.write_atomically(target, "data")
    assert sorted(os.listdir(tmp_path)) == ["a-folder"]


def test_paths_is_cheap_to_import():
    import subprocess
    import sys

    probe = ("import sys\nbefore = set(sys.modules)\nimport lite6cli.paths\n"
             "print(' '.join(sorted(m for m in ('pathlib', 'typing', 'tempfile', 're', 'json')"
             " if m in sys.modules and m not in before)) or '-')\n")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True,
                         cwd=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    assert out.stdout.strip() == "-"
