"""A tiny client for controller tests: requests by register name, replies decoded."""

from __future__ import annotations

import math

from lite6cli.protocol import decode_response, encode_request
from lite6cli.sim.clock import ManualClock
from lite6cli.sim.model import Controller
from lite6cli.sim.wire import Session, handle_frame

DEG = math.pi / 180


class Wire:
    def __init__(self, ctl: Controller | None = None):
        self.clock = ManualClock()
        self.ctl = ctl or Controller(clock=self.clock)
        if ctl is not None:
            self.clock = ctl.clock
        self.tid = 0
        self.pushed: list[bytes] = []  # unsolicited (feedback) frames
        self.session = Session(send=self.pushed.append)

    def raw(self, register, params=None, protocol: int = 2, variant=None):
        self.tid = self.tid % 65535 + 1
        frame = encode_request(register, params, tid=self.tid, protocol=protocol, variant=variant)
        reply = handle_frame(self.ctl, frame, self.session)
        rsp = decode_response(reply)
        assert rsp.tid == self.tid and rsp.protocol == protocol
        return rsp

    def __call__(self, register, **params):
        return self.raw(register, params or None).params

    def state_byte(self, register, **params) -> int:
        return self.raw(register, params or None).state

    def ready(self) -> None:
        """The manual's start sequence: enable all, position mode, state 0."""
        self("motion_en", servo_id=8, enable=1)
        self("set_mode", mode=0, detection=0)
        self("set_state", state=0)

    def wait(self, seconds: float) -> None:
        self.clock.advance(seconds)
        self.ctl.advance()

    @classmethod
    def at_work_pose(cls, **kwargs) -> Wire:
        """A ready arm settled at joints [0, 10, 40, 0, 30, 0] (TCP in front, pointing down)."""
        w = cls(**kwargs)
        w.ready()
        w.move_joint([0, 10, 40, 0, 30, 0])
        w.settle()
        return w

    def line_into_the_fence(self) -> None:
        """The safety boundary on (z 100..400 mm), the arm at the work pose, and a line queued from
        there straight down to z = 50 mm, through the boundary's floor."""
        self("set_limit_xyz", limits=(300, -300, 300, -300, 400, 100))
        self("set_fence_on", on=1)
        self.ready()
        self.move_joint([0, 10, 40, 0, 30, 0])
        self.settle()
        x, y, z, *rpy = self.pose()
        self.move_line((x, y, 50, *(v / DEG for v in rpy)))

    def record_trajectory(self, directory, filename: str) -> None:
        """Record a joint move to [30, 10, 20, 0, 10, 0] and save it as `filename` in `directory`."""
        self.ctl.traj_dir = directory
        self.ready()
        self("set_traj_record", on=1)
        self.move_joint([30, 10, 20, 0, 10, 0], speed_deg=60)
        self.settle()
        self("set_traj_record", on=0)
        self("save_traj", filename=filename)

    def settle(self, limit: float = 120.0) -> float:
        """Advance until the queue is done; returns the simulated time it took."""
        t0 = self.ctl.now
        while (self.ctl.current or self.ctl.queue) and self.ctl.now - t0 < limit:
            self.wait(0.1)
        return self.ctl.now - t0

    def move_joint(self, joints_deg, speed_deg=30.0, acc_deg=500.0, **extra):
        q = [j * DEG for j in joints_deg] + [0.0] * (7 - len(joints_deg))
        return self.raw("move_joint", {"joints": q, "speed": speed_deg * DEG, "acc": acc_deg * DEG,
                                       "mvtime": 0.0, **extra})

    def move_line(self, pose, speed=100.0, acc=2000.0, radius=-1.0, coord=0, axis_angle=0, **extra):
        p = list(pose[:3]) + [v * DEG for v in pose[3:]] if not axis_angle else list(pose)
        return self.raw("move_line", {"pose": p, "speed": speed, "acc": acc, "mvtime": 0.0, "radius": radius,
                                      "coord": coord, "is_axis_angle": axis_angle, "only_check_type": 0,
                                      **extra})

    def joints_deg(self):
        return [q / DEG for q in self.ctl.s.joints]

    def pose(self):
        return self.ctl.tcp_pose()
