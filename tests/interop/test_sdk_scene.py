"""A simulator given a keep-out scene stops the vendor SDK's move at the object (error 31), so
what bypasses lite6's own checks (the SDK, a PLC) is still caught in rehearsal."""

from __future__ import annotations

from . import test_sdk_against_sim as base
from .test_sdk_against_sim import Guarded, Sim, guarded, make_ready, wait_until

sim = base.sim  # the module's simulator and SDK fixtures, one of each for this module
arm = base.arm

SCENE = {
    "margin": 10,
    "objects": {
        "table": {"box": {"center": [0, 0, -20], "size": [1200, 1200, 40]}},
        "post": {"cylinder": {"center": [250, 250, 0], "radius": 40, "height": 600}},
    },
}
START = [-30.0, 20.0, 60.0, 0.0, 40.0, 0.0]
SWEEP = [90.0, 20.0, 60.0, 0.0, 40.0, 0.0]  # J1 round through the post


def _go(arm: Guarded, joints: list[float]) -> int:
    return guarded(arm.set_servo_angle, angle=joints, speed=60, wait=True, guard=20.0, what="set_servo_angle")


def test_the_sdk_move_through_the_post_stops_with_a_collision_error(arm: Guarded, sim: Sim) -> None:
    reply = sim.admin({"scene": SCENE})
    assert reply["scene"] == ["table", "post"]
    make_ready(arm)
    assert _go(arm, START) == 0
    _go(arm, SWEEP)
    assert wait_until(lambda: arm.error_code == 31, 5.0), arm.error_code
    code, angles = arm.get_servo_angle()  # asked now: the SDK's cached angles trail the reports
    assert code in (0, 31) and -30.0 + 1.0 < angles[0] < 90.0 - 5.0, angles  # stopped on the way
    assert arm.state == 4
    # without the post the same move is made
    sim.admin({"scene": {**SCENE, "objects": {"table": SCENE["objects"]["table"]}}})
    make_ready(arm)
    assert _go(arm, SWEEP) == 0
    assert wait_until(lambda: abs(arm.angles[0] - 90.0) < 0.01, 5.0), arm.angles
    assert arm.error_code == 0
    sim.admin({"scene": None})


def test_a_bad_scene_is_refused_naming_the_key(sim: Sim) -> None:
    from lite6cli.sim.admin_client import admin_request

    reply = admin_request("127.0.0.1", sim.port, {"scene": {"objects": {"p": {"sphere": {"center": [0, 0]}}}}})
    assert reply["ok"] is False
    assert "objects.p.sphere" in reply["error"]
