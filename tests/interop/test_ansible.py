"""ansible-playbook runs docs/AUTOMATION.md §5's playbook (verbatim) with its inventory against
three simulators served by one `lite6 sim serve --arms 3` and a fourth host whose lite6_serial is
wrong: --check changes nothing, the first run changes every arm, the second none, the wrong arm
is failed in the recap every time. Ansible's own state stays in the test's folder."""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from lite6cli.ansible import COLLECTIONS_PATH
from lite6cli.protocol.ports import shifted

from ..cli.test_automation_doc import named_block
from ..helpers import ROOT, private_env, run_lite6
from ..ports import _free, free_control_port

PLAYBOOK = shutil.which("ansible-playbook", path=os.path.dirname(sys.executable)) or shutil.which("ansible-playbook")
RECAP = re.compile(r"^(\w+)\s+: ok=(\d+)\s+changed=(\d+)\s+unreachable=(\d+)\s+failed=(\d+)", re.MULTILINE)


def _three_ports() -> int:
    """A control port P with P+10 and P+20 free too, every shifted port of each as well."""
    for _ in range(50):
        base = free_control_port()
        if all(_free(p) for k in (1, 2) for p in (base + 10 * k, *shifted(base + 10 * k).values())):
            return base
    raise AssertionError("no three free port sets")


def _ansible_env(env: dict[str, str], where: Path) -> dict[str, str]:
    home = where / "ansible"
    return {**env, "ANSIBLE_COLLECTIONS_PATH": COLLECTIONS_PATH, "ANSIBLE_HOME": str(home),
            "ANSIBLE_LOCAL_TEMP": str(home / "tmp"), "ANSIBLE_REMOTE_TEMP": str(home / "remote"),
            "ANSIBLE_NOCOLOR": "1", "ANSIBLE_FORCE_COLOR": "0", "ANSIBLE_RETRY_FILES_ENABLED": "0",
            "ANSIBLE_CONFIG": str(where / "none.cfg"), "ANSIBLE_PYTHON_INTERPRETER": sys.executable,
            "ANSIBLE_DEPRECATION_WARNINGS": "0", "PYTHONWARNINGS": "ignore",
            "LC_ALL": "C.UTF-8"}  # ansible-core refuses a locale that is not UTF-8


def _recap(out: str) -> dict[str, tuple[int, int, int, int]]:
    return {h: (int(ok), int(ch), int(un), int(fa)) for h, ok, ch, un, fa in RECAP.findall(out.split("PLAY RECAP")[-1])}


def test_the_documented_playbook_against_three_simulators(tmp_path: Path) -> None:
    assert PLAYBOOK is not None, "ansible-core is a test dependency: pip install -e '.[test]'"
    env = private_env(tmp_path, sim_speed=50)
    base = _three_ports()
    # the inventory as documented, its three arms on this test's ports, and a fourth arm: the
    # first simulator again under a serial number it does not have (another arm at that address)
    inventory = yaml.safe_load(named_block("cell.yaml"))
    hosts = inventory["all"]["children"]["cell"]["hosts"]
    for i, name in enumerate(hosts):
        hosts[name]["lite6_target"] = f"tcp://127.0.0.1:{base + 10 * i}"
    hosts["wrong"] = {"lite6_target": f"tcp://127.0.0.1:{base}", "lite6_serial": "LI1006XXXXXXXX"}
    (tmp_path / "cell.yaml").write_text(yaml.safe_dump(inventory, sort_keys=False))
    (tmp_path / "cell-playbook.yaml").write_text(named_block("cell-playbook.yaml"))
    (tmp_path / "recipes").symlink_to(ROOT / "recipes")
    (tmp_path / "none.cfg").write_text("[defaults]\n")
    served = subprocess.Popen([sys.executable, "-m", "lite6cli", "--json", "sim", "serve", "--port", str(base),
                               "--arms", "3"], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        for _ in range(3):
            assert "listening" in json.loads(served.stdout.readline())

        def play(*extra: str) -> dict[str, tuple[int, int, int, int]]:
            out = subprocess.run([PLAYBOOK, "-i", "cell.yaml", "cell-playbook.yaml", *extra], cwd=tmp_path,
                                 env=_ansible_env(env, tmp_path), capture_output=True, text=True, timeout=300)
            assert out.returncode == 2, out.stdout[-3000:] + out.stderr[-3000:]  # 2: a host failed
            recap = _recap(out.stdout)
            assert set(recap) == {"arm1", "arm2", "arm3", "wrong"}, out.stdout[-3000:]
            assert recap["wrong"][3] == 1 and "expects LI1006XXXXXXXX: refused, nothing was sent" in out.stdout
            play.last = out.stdout  # type: ignore[attr-defined]
            return recap

        def offsets() -> list[list[float]]:
            doc = json.loads(run_lite6(["-i", "cell.yaml", "-r", "@cell", "--json", "get", "tcp-offset"], env,
                                       cwd=tmp_path).stdout)
            return [a["result"]["tcp_offset"] for a in doc["arms"] if a["name"] != "wrong"]

        checked = play("--check", "--diff")
        assert all(checked[h][1] == 1 and checked[h][3] == 0 for h in ("arm1", "arm2", "arm3")), checked
        assert "+tcp-offset: 0 0 60 0 0 0" in play.last  # type: ignore[attr-defined]
        assert offsets() == [[0] * 6] * 3  # check mode wrote nothing

        first = play()
        assert all(first[h][1] == 1 and first[h][3] == 0 for h in ("arm1", "arm2", "arm3")), first
        assert offsets() == [[0, 0, 60, 0, 0, 0]] * 3

        second = play()
        assert all(second[h][1] == 0 and second[h][3] == 0 for h in ("arm1", "arm2", "arm3")), second
        # every task ran on each arm: facts, settings and the rehearsal ok, the error check skipped
        assert [second[h][0] for h in ("arm1", "arm2", "arm3")] == [3, 3, 3]
    finally:
        served.send_signal(signal.SIGINT)
        served.communicate(timeout=30)


def test_the_wheel_carries_every_file_of_the_collection() -> None:
    """pyproject's package-data globs match each file under lite6cli/ansible/ansible_collections/
    (setuptools installs only what they match; a wheel built from it was listed by hand once)."""
    import fnmatch

    import tomllib

    globs = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]["lite6cli"]
    base = ROOT / "lite6cli"
    files = [p.relative_to(base).as_posix() for p in (base / "ansible" / "ansible_collections").rglob("*")
             if p.is_file() and "__pycache__" not in p.parts]
    assert len(files) >= 8
    assert [f for f in files if not any(fnmatch.fnmatch(f, g) and f.count("/") == g.count("/") for g in globs)] == []


def _module(name: str, args: dict, env: dict[str, str], cwd: Path) -> dict:
    """One lite6.arm module run as Ansible runs it: its arguments in a file, its result on stdout."""
    (cwd / "args.json").write_text(json.dumps({"ANSIBLE_MODULE_ARGS": args}))
    out = subprocess.run([sys.executable, "-m", f"ansible_collections.lite6.arm.plugins.modules.{name}", "args.json"],
                         cwd=cwd, env={**env, "PYTHONPATH": COLLECTIONS_PATH}, capture_output=True, text=True,
                         timeout=300)
    return json.loads(out.stdout)


def test_the_modules_run_a_recipe_and_fail_with_lite6s_message(tmp_path: Path) -> None:
    from ..helpers import serving

    env = private_env(tmp_path)
    with serving(speed=50) as sim:
        run_lite6(["-r", sim.target, "enable"], env)
        recipe = str(ROOT / "recipes/pick_and_place.yaml")
        rehearsed = _module("lite6_recipe", {"target": sim.target, "path": recipe, "state": "checked"}, env, tmp_path)
        assert rehearsed["changed"] is False and rehearsed["rehearsal"]["steps"] > 0
        ran = _module("lite6_recipe", {"target": sim.target, "path": recipe}, env, tmp_path)
        assert ran["changed"] is True and ran["steps_run"] == rehearsed["rehearsal"]["steps"], ran
        pose = json.loads(run_lite6(["-r", sim.target, "--json", "get", "position"], env).stdout)["position"]
        assert pose == pytest.approx(rehearsed["rehearsal"]["end"]["pose"], abs=0.01)  # where the rehearsal ended
        bad = _module("lite6_settings", {"target": sim.target, "settings": {"tcp-ofset": [0, 0, 1, 0, 0, 0]}},
                      env, tmp_path)
        assert bad["failed"] is True and bad["exit_code"] == 2 and "did you mean 'tcp-offset'" in bad["msg"]
        wrong = _module("lite6_facts", {"target": sim.target, "serial": "LI1006XXXXXXXX"}, env, tmp_path)
        assert wrong["failed"] is True and wrong["exit_code"] == 3 and "refused, nothing was sent" in wrong["msg"]
        facts = _module("lite6_facts", {"target": sim.target}, env, tmp_path)
        assert facts["changed"] is False and facts["ansible_facts"]["lite6"]["state"] in (0, 1, 2)


# five turns of joint 1 at 5 deg/s in real time: about 10 s, still running when it is polled and stopped
SLOW = "version: 1\nunits: {angles: deg}\nsteps:\n" + "".join(
    f"  - move_joint: {{to: [{10 * k}, 0, 0, 0, 0, 0], speed: 5}}\n" for k in range(1, 6))
SHORT = "version: 1\nunits: {angles: deg}\nsteps:\n  - move_joint: {to: [2, 0, 0, 0, 0, 0], speed: 20}\n"


def test_the_recipe_module_detaches_a_job_polls_it_and_stops_it(tmp_path: Path) -> None:
    from ..helpers import eventually, serving

    env = private_env(tmp_path)
    (tmp_path / "slow.yaml").write_text(SLOW)
    (tmp_path / "short.yaml").write_text(SHORT)
    with serving(speed=1) as sim:
        assert run_lite6(["-r", sim.target, "enable"], env).returncode == 0
        args = {"target": sim.target, "path": str(tmp_path / "slow.yaml")}
        checked = _module("lite6_recipe", {**args, "state": "detached", "_ansible_check_mode": True}, env, tmp_path)
        assert checked["changed"] is False and "job" not in checked and checked["rehearsal"]["steps"] == 5, checked
        started = _module("lite6_recipe", {**args, "state": "detached"}, env, tmp_path)
        assert started["changed"] is True and started["job"], started
        job = started["job"]
        polled = _module("lite6_recipe", {**args, "state": "polled", "job": job}, env, tmp_path)
        assert polled["finished"] is False and polled["status"]["status"] == "running", polled
        stopped = _module("lite6_recipe", {**args, "state": "stopped", "job": job}, env, tmp_path)
        assert stopped["changed"] is True and stopped["status"]["status"] == "stopped", stopped
        assert sim.call(lambda ctl: ctl.current is None or ctl.s.state == 4)  # the arm stopped with the job
        after = _module("lite6_recipe", {**args, "state": "polled", "job": job}, env, tmp_path)
        assert after["failed"] is True and "stopped" in after["msg"] and after["finished"] is True, after
        again = _module("lite6_recipe", {**args, "state": "stopped", "job": job}, env, tmp_path)
        assert again["changed"] is False, again  # nothing left to stop
        short = _module("lite6_recipe", {**args, "path": str(tmp_path / "short.yaml"), "state": "detached"},
                        env, tmp_path)["job"]

        def done() -> bool:
            result = _module("lite6_recipe", {**args, "state": "polled", "job": short}, env, tmp_path)
            assert not result.get("failed"), result
            return bool(result["finished"])

        assert eventually(done, 120, every=0.5)
        missing = _module("lite6_recipe", {**args, "state": "polled"}, env, tmp_path)
        assert missing["failed"] is True and missing["exit_code"] == 2 and "job" in missing["msg"]


def test_the_documented_job_tasks_start_a_job_and_poll_it_to_its_end(tmp_path: Path) -> None:
    from ..helpers import serving

    assert PLAYBOOK is not None, "ansible-core is a test dependency: pip install -e '.[test]'"
    env = private_env(tmp_path)
    tasks = yaml.safe_load(named_block("job-tasks.yaml"))
    for task in tasks:  # poll every half second here (the document's 5 s suits a real pallet)
        if "until" in task:
            task["delay"] = 0.5
    (tmp_path / "recipes").symlink_to(ROOT / "recipes")
    (tmp_path / "none.cfg").write_text("[defaults]\n")
    with serving(speed=50) as sim:
        assert run_lite6(["-r", sim.target, "enable"], env).returncode == 0
        play = [{"hosts": "localhost", "connection": "local", "gather_facts": False,
                 "vars": {"lite6_target": sim.target}, "tasks": tasks}]
        (tmp_path / "jobs.yaml").write_text(yaml.safe_dump(play, sort_keys=False))
        out = subprocess.run([PLAYBOOK, "-i", "localhost,", "jobs.yaml"], cwd=tmp_path,
                             env=_ansible_env(env, tmp_path), capture_output=True, text=True, timeout=300)
        assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
        assert _recap(out.stdout)["localhost"][3] == 0  # nothing failed
        ids = run_lite6(["job", "list", "--ids"], env).stdout.split()
        assert len(ids) == 1
        status = json.loads(run_lite6(["--json", "job", "status", ids[0]], env).stdout)
        assert status["status"] == "finished" and status["exit"] == 0, status
