"""A one-off move with a scene stays a one-off command: its keep-out check imports neither numpy
nor a YAML reader (docs/KINEMATICS.md §8), and the scene file's document is kept beside its exact
text (app/scenecache.py) so only the first command with a file reads YAML."""

from __future__ import annotations

import os
import stat
import subprocess
import sys

import pytest

from lite6cli.app import scene as scenes
from tests.helpers import private_env, run_lite6, serving

SCENE = """\
margin: 10
objects:
  table:   {box: {center: [0, 0, -20], size: [1200, 1200, 40]}}
  post:    {cylinder: {center: [250, 250, 0], radius: 40, height: 600}}
"""
START = ["move", "joint", "0", "20", "60", "0", "40", "0", "--speed", "100"]
GRAZE = ["move", "line", "300", "0", "45", "180", "0", "0"]  # the wrist 7 mm from the table: inside the margin
CLEAR = ["move", "line", "300", "0", "100", "180", "0", "0"]
HEAVY = ("numpy", "yaml")

# the command in this interpreter, then which heavy modules it loaded (not there before it ran)
PROBE = ("import sys\nbefore = set(sys.modules)\nfrom lite6cli.cli import main\ntry:\n"
         "    main(sys.argv[1:])\nexcept SystemExit as e:\n    code = e.code\n"
         f"print(code, ' '.join(m for m in {HEAVY!r} if m in sys.modules and m not in before) or '-')\n")


@pytest.fixture(scope="module")
def sim():
    with serving(50) as thread:
        yield thread


def _one_off(sim, env, scene, *args: str) -> tuple[int, str, str]:
    r = subprocess.run([sys.executable, "-c", PROBE, "-r", sim.target, "--scene", str(scene), *args],
                       capture_output=True, text=True, env=env, timeout=60)
    code, heavy = r.stdout.strip().splitlines()[-1].split(" ", 1)
    return int(code), heavy, r.stderr


def test_a_one_off_move_is_checked_without_numpy_or_yaml(sim, tmp_path):
    env = private_env(tmp_path)
    scene = tmp_path / "cell.yaml"
    scene.write_text(SCENE)
    assert run_lite6(["-r", sim.target, "recover"], env).returncode == 0
    assert run_lite6(["-r", sim.target, *START], env).returncode == 0
    # the first command with the file reads its YAML (and keeps the document)
    code, _, err = _one_off(sim, env, scene, *GRAZE)
    assert code == 2 and "would hit 'table'" in err and "nothing was sent" in err, err
    # from then on: the same verdict, and neither numpy nor yaml loaded for it
    code, heavy, err = _one_off(sim, env, scene, *GRAZE)
    assert code == 2 and "would hit 'table'" in err, err
    assert heavy == "-", f"the one-off check imported {heavy}"
    code, heavy, err = _one_off(sim, env, scene, *CLEAR, "--check-only")
    assert code == 0, err
    code, heavy, err = _one_off(sim, env, scene, "move", "joint", "90", "20", "60", "0", "40", "0")
    assert code == 2 and "would hit 'post'" in err and heavy == "-", (heavy, err)


def test_the_kept_document_is_used_only_for_the_same_text(tmp_path):
    from lite6cli.app import scenecache

    cache = str(tmp_path / "state" / "cache")
    path = tmp_path / "cell.yaml"
    path.write_text(SCENE)
    first = scenes.load(str(path), cache=cache)
    assert first.names() == ["table", "post"]
    (entry,) = os.listdir(cache)
    assert stat.S_IMODE(os.stat(os.path.join(cache, entry)).st_mode) == 0o600
    assert stat.S_IMODE(os.stat(cache).st_mode) == 0o700
    assert scenecache.lookup(cache, str(path), SCENE) is not scenecache.MISSING
    # the file changes (same size even): the new text is read, not the kept document
    path.write_text(SCENE.replace("post:   ", "pole:   "))
    assert scenes.load(str(path), cache=cache).names() == ["table", "pole"]
    # a mistake is still named at its line and column, cached or not
    path.write_text(SCENE + "  lamp: {sphere: {center: [0, -300, 400], radius: -60}}\n")
    for _ in range(2):
        with pytest.raises(Exception, match=r"cell.yaml:5:\d+: objects.lamp.sphere.radius"):
            scenes.load(str(path), cache=cache)


def test_a_damaged_or_foreign_entry_is_not_used(tmp_path):
    from lite6cli.app import scenecache

    cache = str(tmp_path / "cache")
    path = tmp_path / "cell.yaml"
    path.write_text(SCENE)
    scenes.load(str(path), cache=cache)
    (entry,) = os.listdir(cache)
    with open(os.path.join(cache, entry), "wb") as f:
        f.write(b"{not marshal")
    assert scenecache.lookup(cache, str(path), SCENE) is scenecache.MISSING
    assert scenes.load(str(path), cache=cache).names() == ["table", "post"]
    # an entry for another file of the same text is not this file's
    assert scenecache.lookup(cache, str(tmp_path / "other.yaml"), SCENE) is scenecache.MISSING


def test_a_document_marshal_cannot_hold_is_not_kept(tmp_path):
    from lite6cli.app import scenecache

    cache = str(tmp_path / "cache")
    import datetime

    scenecache.store(cache, str(tmp_path / "s.yaml"), "when: 2026-12-22", {"when": datetime.date(2026, 12, 22)})
    scenecache.store(cache, str(tmp_path / "t.yaml"), "x: .nan", {"x": float("nan")})
    assert not os.path.exists(cache) or os.listdir(cache) == []
