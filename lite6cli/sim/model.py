"""The controller model: time, the motion queue, the state machine, faults, the user's frames.

It knows nothing of frames or handlers: sim/wire.py decodes a request, runs the
register's handler on this model and encodes the reply.  Simulated time
advances lazily: before each request, and whenever the server asks, every
control tick up to "now" is processed, so results are the same whatever the
time scale, only sooner.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from typing import Any

import numpy as np

from .. import kinematics as kin
from ..kinematics import batch as kin_batch
from ..protocol import codes
from ..protocol.frame import Feedback, encode_feedback
from . import motion, tool_io
from .clock import ManualClock, SimClock
from .dispatch import ALL_JOINTS, Fault, Warn
from .faults import Faults
from .store import ARM_SN, BOX_SN, SimState

TICK = motion.TICK
# the SDK queues up to its max_cmdnum (at most 1024) without waiting (docs/PROTOCOL.md §15.14)
QUEUE_MAX = 1024


def _state_field(name: str) -> property:
    """A controller attribute that is really a field of the saved state."""
    return property(lambda self: getattr(self.s, name), lambda self, value: setattr(self.s, name, value))


class Controller:
    def __init__(self, state: SimState | None = None, clock: SimClock | ManualClock | None = None,
                 speed: float = 1.0, traj_dir: Any = None):
        self.s = state or SimState()
        self.clock = clock or SimClock(speed, start=self.s.sim_time)
        self.tick_time = self.s.sim_time
        self.queue: deque[motion.Task] = deque()
        self.current: motion.Task | None = None
        self.faults = Faults()
        self.traj_dir = traj_dir  # where SAVE_TRAJ files go (None: kept in the state only)
        self.listeners: list[Callable[[], None]] = []  # told after any visible change
        self.velocity = [0.0] * 6  # actual joint speeds, for reports
        self.tcp_speed = 0.0
        self.servo_target: list[float] | None = None
        self.serials = (ARM_SN, BOX_SN)  # GET_ROBOT_SN: set per arm by whoever names it (store.serials_for)
        self.velocity_command: tuple[str, list[float], float, int] | None = None  # kind, v, until, coord
        self.pending_io: list[Any] = []  # delayed / position-triggered IO (sim/tool_io.py)
        self.iden_progress = 0
        # inputs set from outside at a simulated time (sim/admin.py): (time, sequence, action)
        self.scheduled: list[tuple[float, int, Callable[[], None]]] = []
        self.schedule_errors: list[str] = []  # what a scheduled action could not do, and when
        self._schedule_seq = 0
        self._changed = False
        self._fk_memo: list[tuple[tuple, tuple[float, ...]]] = []
        self.scene: Any = None  # keep-out volumes (kinematics.keepout.Scene), given by sim serve --scene
        self.last_contact: Any = None  # where a move last stopped on them (kinematics.keepout.Contact)
        self.scene_checked_at: tuple[float, ...] | None = None  # the joints last tested against them

    def power_on_reset(self) -> None:
        """A freshly powered-on arm in place (`lite6 sim reset` of a running simulator): state,
        queue and faults as at power-on; the clock and who listens stay."""
        listeners, clock, traj_dir, scene = self.listeners, self.clock, self.traj_dir, self.scene
        self.advance()
        self.__init__(SimState(sim_time=self.tick_time), clock, traj_dir=traj_dir)
        self.listeners = listeners
        self.scene = scene  # the cell around the arm is not reset with it
        self.changed()

    # trajectory recording and playback live in the saved state (see store.SimState)
    recording = _state_field("recording")
    last_recording = _state_field("last_recording")
    loaded_trajectory = _state_field("loaded_trajectory")
    traj_status = _state_field("traj_status")

    # -- time ------------------------------------------------------------------
    @property
    def now(self) -> float:
        return self.tick_time

    def advance(self, to: float | None = None) -> None:
        """Process every control tick up to simulated time `to` (default: now)."""
        target = self.clock.now() if to is None else to
        while target - self.tick_time >= TICK:
            if self._idle():
                # nothing moves and nothing is pending: jump to the last tick before target,
                # or before the next scheduled input (which the tick after the jump fires)
                due = self.scheduled[0][0] if self.scheduled else math.inf
                if due <= self.tick_time + TICK + 1e-9:
                    self.tick_time += TICK
                    self._tick()
                    continue
                n = math.floor((min(target, due) - self.tick_time) / TICK)
                self.tick_time += n * TICK
                self.velocity = [0.0] * 6
                self.tcp_speed = 0.0
                continue
            self.tick_time += TICK
            self._tick()
        self.s.sim_time = self.tick_time

    def schedule(self, at: float, action: Callable[[], None]) -> None:
        """Run `action` at simulated time `at` (the first tick at or after it), in order."""
        self._schedule_seq += 1
        self.scheduled.append((at, self._schedule_seq, action))
        self.scheduled.sort(key=lambda item: item[:2])

    def _fire_scheduled(self) -> None:
        while self.scheduled and self.scheduled[0][0] <= self.tick_time + 1e-9:
            at, _, action = self.scheduled.pop(0)
            try:
                action()
            except ValueError as exc:  # e.g. hand-guiding when the arm is no longer in teach mode
                self.schedule_errors.append(f"at {at:.3f} s: {exc}")
                del self.schedule_errors[:-20]

    def set_speed(self, factor: float) -> None:
        """Change the time factor from now on, without a jump in simulated time."""
        self.advance()
        self.clock = SimClock(factor, start=self.clock.now())

    def run_until_idle(self, limit: float = 3600.0) -> None:
        """Finish queued motion at once (the embedded target does this at exit).

        A velocity command without duration cannot finish by itself and is stopped;
        recording stays on (it is saved with the state and goes on in the next command).
        """
        if self.velocity_command is not None and self.velocity_command[2] < 0:
            self.velocity_command = None
        end = self.tick_time + limit
        while self._motion_pending() and self.tick_time < end:
            self.advance(min(end, self.tick_time + 1.0))
        if self.s.state == 1:
            self.set_state(2)
        if isinstance(self.clock, SimClock):  # simulated time continues from here
            self.clock = SimClock(self.clock.speed, start=self.tick_time)

    def _motion_pending(self) -> bool:
        """Is there anything that simulated time would move forward?"""
        runnable = self.s.error_code == 0 and self.s.state not in (3, 4, 5)
        return ((runnable and (self.current is not None or bool(self.queue) or self.servo_target is not None
                               or self.velocity_command is not None))
                or any(p.fire_at >= 0 for p in self.pending_io))

    def _idle(self) -> bool:
        return not self._motion_pending() and self.recording is None and self.s.state != 1

    def _tick(self) -> None:
        before = list(self.s.joints)
        self._fire_scheduled()
        tool_io.tick(self)
        try:
            if self.s.error_code == 0 and self.s.state not in (3, 4, 5):
                if self.s.mode == 1:
                    motion.follow_servo_target(self)
                elif self.s.mode in (4, 5):
                    motion.follow_velocity(self)
                else:
                    self._run_queue()
            motion.check_safety(self)
            motion.check_scene(self)
        except Fault as f:
            self.fault(f.code, f.info)
        except (ValueError, ArithmeticError):
            self.fault(25)  # planning error: the motion could not be computed
        after = self.s.joints
        self._moved(before, after)
        if self.recording is not None:
            self.recording.append(list(after))
            if len(self.recording) * TICK > 300:  # the controller records at most 5 minutes
                self.recording = None
                self.fault(34)
        if any(self.velocity):
            tool_io.on_motion(self)

    # -- many ticks at once (a rehearsal on a manual clock, sim/embedded.py) ------------
    def steady_ticks(self, most: int) -> tuple[list[float], np.ndarray] | None:
        """The next ticks (at most `most`) in which nothing happens but the current move's joints
        changing, computed at once and not yet taken: (the task's elapsed time after each, the
        joints after each); None when a tick must be run by `_tick` (IO or an input pending,
        recording, streaming modes, the tick that ends the move or faults)."""
        s = self.s
        if (self.current is None or self.scheduled or self.pending_io or self.recording is not None
                or s.error_code or s.state != 1 or s.mode in (1, 4, 5)):
            return None
        plan = self.current.ahead(self, most)
        if plan is None or not len(plan[1]):
            return None
        times, rows = plan
        if s.settings.fence_on:  # up to the tick that reaches the boundary, or too near to tell
            xmax, xmin, ymax, ymin, zmax, zmin = s.settings.reduced_boundary
            x, y, z = self.tcp_poses(rows)[:, :3].T
            m = 1e-6
            out = ((x < xmin + m) | (x > xmax - m) | (y < ymin + m) | (y > ymax - m)
                   | (z < zmin + m) | (z > zmax - m))
            if out.any():
                k = int(np.argmax(out))
                times, rows = times[:k], rows[:k]
        if self.scene is not None and self.scene.objects and len(rows):
            # up to the tick before the first contact: that one is run by _tick, which faults
            from ..kinematics import keepout

            hit = keepout.first_contact_dense(self.scene, rows, s.settings.tcp_offset)
            if hit is not None:  # the ticks known clear; _tick runs the rest one by one
                times, rows = times[:hit[0] + 1], rows[:hit[0] + 1]
        return (times, rows) if len(rows) else None

    def take_ticks(self, times: list[float], rows: np.ndarray) -> None:
        """Run the ticks `steady_ticks` gave: the same end state as `_tick` once per row."""
        for _ in rows:
            self.tick_time += TICK
        self.s.sim_time = self.tick_time
        self.current.elapsed = times[-1]
        before = list(self.s.joints) if len(rows) == 1 else rows[-2].tolist()
        self.set_joints(rows[-1].tolist())
        self._moved(before, self.s.joints)

    def _moved(self, before, after) -> None:
        """The joint and TCP speeds (for reports) of a tick from `before` to `after`."""
        self.velocity = [(a - b) / TICK for a, b in zip(after, before)]
        if any(self.velocity):
            p0, p1 = self._fk(before), self._fk(after)
            self.tcp_speed = math.dist(p0[:3], p1[:3]) / TICK
        else:
            self.tcp_speed = 0.0

    def tcp_poses(self, rows: np.ndarray) -> np.ndarray:
        """tcp_pose() of every joint row (N, 6) at once: (N, 6) poses, user frame."""
        R, p = kin_batch.fk_many(rows, self.s.settings.tcp_offset)
        w = self.s.settings.world_offset
        if any(w):
            W = kin.pose_to_matrix(w)
            R = (W[:3, :3] @ R.reshape(-1, 3, 3)).reshape(-1, 9)
            p = p @ W[:3, :3].T + W[:3, 3]
        return kin_batch.poses(R, p)

    def _run_queue(self) -> None:
        while True:
            if self.current is None:
                if not self.queue:
                    if self.s.state in (0, 1):
                        self.set_state(2)
                    return
                self.current = self.queue.popleft()
                self.set_state(1)
                self.current.begin(self)
                self.feedback(self.current, self.current.start_kind, 0)
            done = self.current.step(self)
            if not done:
                return
            finished, self.current = self.current, None
            self.feedback(finished, finished.finish_kind, 0)
            if finished.consumes_tick:
                return

    # -- state changes -----------------------------------------------------------
    def changed(self) -> None:
        self._changed = True

    def set_state(self, state: int) -> None:
        if self.s.state != state:
            self.s.state = state
            self.changed()

    def clear_motion(self, discarded_code: int = 2) -> None:
        """Drop the queue and the current task (STOP, errors, configuration changes)."""
        for task in ([self.current] if self.current else []) + list(self.queue):
            kind = task.finish_kind if task.discard_kind is None else task.discard_kind
            if kind:
                self.feedback(task, kind, discarded_code)
        self.current = None
        self.queue.clear()
        self.servo_target = None
        self.velocity_command = None
        self.velocity = [0.0] * 6

    def stop(self, state: int = 4) -> None:
        self.clear_motion()
        self.set_state(state)
        tool_io.on_stop(self)

    def fault(self, code: int, info: tuple[int, bytes] | None = None) -> None:
        """An error: stop, clear, disable the motors; recovery is clean-error, enable, state 0.
        `info` is the error's details (info type, bytes), kept with it until clean-error."""
        if self.s.error_code == 0 or code in (1, 2, 3):
            self.s.error_code = code
            self.s.error_info = {str(info[0]): info[1].hex()} if info else {}
        self.stop(4)
        self.s.enabled = 0
        self.changed()

    def warn(self, code: int) -> None:
        self.s.warn_code = code
        self.changed()

    @property
    def ready(self) -> bool:
        """Would a motion command be accepted now?"""
        s = self.s
        return (s.error_code == 0 and s.state not in (4, 5)
                and s.enabled & ALL_JOINTS == ALL_JOINTS and s.mode != 2)

    def enqueue(self, task: motion.Task) -> None:
        if len(self.queue) >= QUEUE_MAX:
            raise Warn(11, "command buffer full")
        self.queue.append(task)
        if self.s.state == 2 or self.s.state == 0:
            self.set_state(1)
        self.changed()

    @property
    def cmdnum(self) -> int:
        return len(self.queue) + (1 if self.current is not None else 0)

    def feedback(self, task: motion.Task, kind: int, code: int) -> None:
        origin = task.origin
        if origin is None:
            return
        session, tid, protocol, mask = origin
        if not mask & kind:
            return
        session.push(encode_feedback(Feedback(tid, protocol, kind, task.register, tid, code,
                                              int(self.tick_time * 1e6))))

    # -- kinematics in the user's frames ----------------------------------------
    @property
    def joints(self) -> list[float]:
        return list(self.s.joints)

    def set_joints(self, q) -> None:
        self.s.joints = tuple(float(x) for x in q)

    def joint_limits(self) -> tuple[tuple[float, float], ...]:
        r = self.s.settings.reduced_joint_ranges
        if self.s.settings.reduced_mode and len(r) >= 12:
            return tuple((r[2 * i], r[2 * i + 1]) for i in range(6))
        return kin.JOINT_LIMITS

    def _fk(self, joints) -> tuple[float, ...]:
        """FK with the TCP offset, remembering the last two answers: a tick asks for the pose
        before and after it, and the next tick's "before" is this one's "after"."""
        key = (tuple(joints), self.s.settings.tcp_offset)
        memo = self._fk_memo
        for k, v in memo:
            if k == key:
                return v
        value = tuple(kin.fk(key[0], key[1]))
        memo.insert(0, (key, value))
        del memo[2:]
        return value

    def tcp_pose_base(self, joints=None) -> list[float]:
        return list(self._fk(self.s.joints if joints is None else joints))

    # The world offset is the robot base's pose in the user's frame (docs/PROTOCOL.md §15.15):
    # user = W . base, so an offset of +100 mm in x reports every pose 100 mm further in x.
    def to_user(self, pose_base) -> list[float]:
        w = self.s.settings.world_offset
        if not any(w):
            return list(pose_base)
        return list(kin.matrix_to_pose(kin.pose_to_matrix(w) @ kin.pose_to_matrix(pose_base)))

    def to_base(self, pose_user) -> list[float]:
        w = self.s.settings.world_offset
        if not any(w):
            return list(pose_user)
        import numpy as np

        return list(kin.matrix_to_pose(np.linalg.inv(kin.pose_to_matrix(w)) @ kin.pose_to_matrix(pose_user)))

    def tcp_pose(self) -> list[float]:
        """The TCP pose as the controller reports it (user frame, TCP offset applied)."""
        return self.to_user(self.tcp_pose_base())

    def ik_base(self, pose_base, reference=None):
        ref = self.s.joints if reference is None else reference
        return kin.ik(pose_base, reference=ref, tcp_offset=self.s.settings.tcp_offset,
                      limits=self.joint_limits())

    def max_tcp_speed(self) -> float:
        st = self.s.settings
        return min(kin.MAX_TCP_SPEED, st.reduced_tcp_speed) if st.reduced_mode else kin.MAX_TCP_SPEED

    def max_joint_speed(self) -> float:
        st = self.s.settings
        return min(kin.MAX_JOINT_SPEED, st.reduced_joint_speed) if st.reduced_mode else kin.MAX_JOINT_SPEED

    def notify(self) -> None:
        """Tell the listeners (the server's report pushes) about changes since the last call."""
        if self._changed:
            self._changed = False
            for listener in self.listeners:
                listener()

    # -- description ---------------------------------------------------------------
    def describe(self) -> dict[str, Any]:
        s = self.s
        return {
            "state": s.state, "state_name": codes.STATES.get(s.state, codes.STATES[4]).name,
            "mode": s.mode, "mode_name": codes.MODES.get(s.mode, codes.MODES[0]).name,
            "error_code": s.error_code, "warn_code": s.warn_code,
            "joints": list(s.joints), "pose": self.tcp_pose(), "cmdnum": self.cmdnum,
            "enabled": s.enabled, "sim_time": self.tick_time, "tcp_offset": list(s.settings.tcp_offset),
        }

