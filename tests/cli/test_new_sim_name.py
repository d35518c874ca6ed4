"""`sim://NAME` for an arm that does not exist yet says it is a new one and names those that do;
a near miss of an existing name is refused (docs/DESIGN.md §3)."""

from __future__ import annotations

from ..helpers import private_env, run_lite6


def test_a_new_name_is_said_and_a_typo_of_an_existing_one_refused(tmp_path):
    env = private_env(tmp_path)
    sims = tmp_path / "state" / "lite6" / "sim"
    first = run_lite6(["-r", "sim://left", "status"], env)
    assert first.returncode == 0, first.stderr
    assert "sim://left is a new arm (freshly powered on); existing: none yet" in first.stderr
    again = run_lite6(["-r", "sim://left", "status"], env)
    assert again.returncode == 0 and "new arm" not in again.stderr  # it exists now

    typo = run_lite6(["-r", "sim://Left", "status"], env)
    assert typo.returncode == 2, typo.stdout + typo.stderr
    assert "did you mean sim://left? (existing: left)" in typo.stderr and typo.stdout == ""
    assert not (sims / "Left.json").exists()  # nothing made, nothing sent

    assert run_lite6(["sim", "reset", "Left"], env).returncode == 0  # made on purpose
    made = run_lite6(["-r", "sim://Left", "status"], env)
    assert made.returncode == 0 and "new arm" not in made.stderr, made.stderr
