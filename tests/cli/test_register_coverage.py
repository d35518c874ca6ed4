"""Every register of the table is sent by some command (checked by running it, dry)."""

from __future__ import annotations

from lite6cli.protocol import REGISTERS
from lite6cli.protocol.fields import Layout

from ..inprocess import invoke, sent_registers

# the friendly commands, with the registers they are expected to send
FRIENDLY = [
    ["info"], ["status"], ["enable"], ["disable"], ["state", "set", "pause"], ["state", "set", "stop"],
    ["mode", "set", "servo"], ["move", "joint", "10", "0", "0", "0", "0", "0"],
    ["move", "joint", "10", "0", "0", "0", "0", "0", "--radius", "5"],
    ["move", "joint", "1", "0", "0", "0", "0", "0", "--relative"],
    ["move", "line", "250", "0", "200", "180", "0", "0"], ["move", "home"],
    ["move", "circle", "250", "50", "200", "180", "0", "0", "250", "0", "250", "180", "0", "0"],
    ["pause-for", "1"], ["get", "position"], ["get", "position-aa"], ["get", "joints"], ["get", "joint-torques"],
    ["get", "reduced-mode"], ["get", "reduced-state"], ["get", "cmdnum"], ["get", "approx-motion"],
    ["get", "report-content"], ["get", "tcp-rotation-radius"], ["get", "dh"], ["get", "movement"],
    ["get", "power-version"], ["get", "hardware-types"],
    *[["set", k, *v] for k, v in {
        "tcp-offset": "0 0 60 0 0 0", "tcp-load": "0.3 0 0 30", "collision-sensitivity": "3",
        "teach-sensitivity": "3", "tcp-jerk": "1000", "tcp-max-acc": "5000", "joint-jerk": "1000",
        "joint-max-acc": "500", "reduced-tcp-speed": "200", "reduced-joint-speed": "90", "reduced-mode": "on",
        "tcp-boundary": "500 -500 500 -500 600 -100",
        "reduced-joint-ranges": "-90 90 -90 90 0 200 -90 90 -90 90 -90 90", "fence": "on",
        "collision-rebound": "on", "self-collision": "on", "approx-motion": "on", "report-currents": "on",
        "simulation": "off", "cartesian-velocity-continuous": "on", "gravity": "0 0 -1",
        "world-offset": "0 0 0 0 0 0", "tool-model": "lite-gripper"}.items() for v in [v.split()]],
    ["kin", "fk", "0", "10", "40", "0", "30", "0"], ["kin", "ik", "250", "0", "200", "180", "0", "0"],
    ["kin", "check-joints", "0", "0", "0", "0", "0", "0"], ["kin", "check-pose", "250", "0", "200", "180", "0", "0"],
    ["errors"], ["errors", "clear"], ["warnings", "clear"], ["recover"],
    ["gpio", "tool", "get"], ["gpio", "tool", "set", "0", "1"], ["gpio", "tool", "delayed", "0", "1", "2"],
    ["gpio", "tool", "at-position", "0", "1", "250", "0", "200"], ["gpio", "controller", "get"],
    ["gpio", "controller", "inputs"], ["gpio", "controller", "set", "3", "1"],
    ["gpio", "controller", "analog-out", "0", "5"], ["gpio", "controller", "analog-out", "1", "5"],
    ["gpio", "controller", "input-function", "2", "estop"], ["gpio", "controller", "output-function", "3", "has-error"],
    ["gpio", "controller", "delayed", "1", "1", "2"], ["gpio", "controller", "at-position", "1", "1", "250", "0", "200"],
    ["gpio", "controller", "analog-at-position", "0", "5", "250", "0", "200"],
    ["gpio", "reset-on-stop", "tool", "on"], ["gripper", "open"], ["vacuum", "on"],
    ["servo", "joint", "0", "0", "10", "0", "0", "0"], ["servo", "line", "250", "0", "200", "180", "0", "0"],
    ["servo", "line-aa", "0", "0", "1", "0", "0", "0", "--relative"],
    ["velocity", "joint", "10", "0", "0", "0", "0", "0"], ["velocity", "line", "10", "0", "0", "0", "0", "0"],
    ["traj", "record", "start"], ["traj", "save", "a.traj"], ["traj", "load", "a.traj"], ["traj", "play"],
    ["traj", "status"], ["system", "reboot", "--yes"], ["system", "save-config"], ["system", "clear-config", "--yes"],
    ["system", "reload-dynamics"], ["system", "counter-reset"], ["system", "counter-plus"],
    ["system", "identify-load", "--yes"], ["system", "identify-friction", "--yes"], ["system", "feedback-check"],
    ["raw", "13"],
]


def _proto_args(reg) -> list[str]:
    """Options for `lite6 proto NAME` from the main request layout (zeros and small values)."""
    layout: Layout = reg.request
    out = []
    for f in layout.fields:
        if f.optional:
            continue
        opt = "--" + f.name.replace("_", "-")
        if f.type == "str":
            out += [opt, "x" * (int(f.count) if f.count != "n" else 4)]
        elif f.type == "bytes":
            out += [opt, "00"]
        elif f.variable:
            out += [opt, "1"]
        else:
            out += [opt, *(["0"] * int(f.count))]
    return out


def test_every_register_is_sent_by_some_command(tmp_path):
    environ = {"XDG_STATE_HOME": str(tmp_path)}
    sent: dict[int, list[str]] = {}
    for argv in FRIENDLY:
        result, env = invoke(["--dry-run", *argv], environ)
        assert result.exit_code == 0, (argv, env.stderr.getvalue(), result.output, result.exception)
        for reg in sent_registers(env.stderr.getvalue()):
            sent.setdefault(reg, argv)
    friendly = set(sent)
    for reg in REGISTERS:
        if reg.number in sent:
            continue
        argv = ["proto", reg.name, *_proto_args(reg)]
        result, env = invoke(["--dry-run", *argv], environ)
        assert result.exit_code == 0, (argv, env.stderr.getvalue(), result.exception)
        assert reg.number in sent_registers(env.stderr.getvalue()), argv
        sent[reg.number] = argv
    assert {r.number for r in REGISTERS} <= set(sent)
    # the friendly tree alone covers the registers a Lite 6 user needs
    assert {11, 12, 13, 15, 16, 17, 19, 21, 23, 24, 25, 26, 27, 29, 30, 35, 36, 37, 38, 41, 42, 43, 44, 45, 46,
            52, 59, 61, 62, 63, 64, 65, 81, 82, 83, 93, 127, 128, 131, 134, 135, 136, 137, 138, 139, 142, 143,
            144, 145, 146, 147} <= friendly
