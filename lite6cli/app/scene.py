"""The keep-out scene in force, read from its YAML file, and the check every front end runs.

Where the scene comes from, first found wins: `--scene FILE` (global), `LITE6_SCENE`, the config
file's `scene:`; a recipe's own `scene:` adds to it for that run (docs/DESIGN.md §3, keep-out
volumes). The format and the geometry are kinematics/keepout.py's (docs/KINEMATICS.md §8); this
module reads the file with every value's line and column, so a mistake is named where it is, and
turns a contact into the refusal the user sees: exit 2, nothing sent.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

from ..errors import BadInput
from .servocheck import SERVO, ServoCheck

if TYPE_CHECKING:
    from ..kinematics.keepout import Contact, Scene

ENV_VAR = "LITE6_SCENE"
MAX_BYTES = 1_000_000  # a scene file larger than this is a mistake (a log, a mesh)


def _marks(node: Any, path: str, out: dict[str, tuple[int, int]]) -> None:
    """Every key path of a composed YAML node, with its line and column (1-based)."""
    import yaml

    out[path] = (node.start_mark.line + 1, node.start_mark.column + 1)
    if isinstance(node, yaml.MappingNode):
        for key, value in node.value:
            name = str(key.value)
            _marks(value, f"{path}.{name}" if path else name, out)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            _marks(item, f"{path}[{i}]", out)


def parse_text(text: str, source: str) -> Scene:
    """A scene from YAML text; BadInput naming `source`:line:column and the key on any mistake."""
    return _parse(_yaml_data(text, source), text, source)


def _yaml_data(text: str, source: str) -> Any:
    """The YAML document, read by libyaml when it is there (several times faster); a mistake is
    read again by the Python loader, whose message names it."""
    import yaml

    try:
        return yaml.load(text, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    except yaml.YAMLError:
        pass
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"{source}:{mark.line + 1}:{mark.column + 1}" if mark else source
        raise BadInput(f"{where}: not a YAML scene: {getattr(exc, 'problem', exc)}") from None


def _parse(data: Any, text: str, source: str) -> Scene:
    """keepout.parse, its mistake named at the line and column of the key in `text`."""
    from ..kinematics import keepout

    try:
        return keepout.parse(data, source)
    except keepout.SceneError as exc:
        import yaml

        node = yaml.compose(text, Loader=yaml.SafeLoader)
        marks: dict[str, tuple[int, int]] = {}
        if node is not None:
            _marks(node, "", marks)
        path = exc.path
        while path and path not in marks:  # the nearest key that was written
            path = path.rsplit(".", 1)[0] if "." in path else ""
        line, column = marks.get(path, (1, 1))
        raise BadInput(f"{source}:{line}:{column}: {exc}") from None


def load(path: str, cache: str | None = None) -> Scene:
    """The scene in the file at `path`. With `cache` (a folder), the YAML document is kept there
    beside the exact text it was read from, so the next command with the same file reads no
    YAML (importing and running a YAML reader costs a one-off move more than its whole keep-out
    check, docs/KINEMATICS.md §8); the scene is checked again from it every time."""
    from ..paths import read_short_text

    text = read_short_text(path, MAX_BYTES, "a scene", "the scene ")
    if cache is None:
        return parse_text(text, path)
    from . import scenecache

    found = scenecache.lookup(cache, path, text)
    if found is not scenecache.MISSING:
        return _parse(found, text, path)
    data = _yaml_data(text, path)
    scene = _parse(data, text, path)
    scenecache.store(cache, path, text, data)
    return scene


def scene_file(option: str | None, environ: Mapping[str, str], config: Mapping[str, Any],
               host_scene: str | None = None) -> str | None:
    """Which scene file is in force, if any: the option, the environment, the inventory's
    `lite6_scene` for the arm named (its own cell), the config (docs/AUTOMATION.md §1)."""
    for value in (option, environ.get(ENV_VAR), host_scene, config.get("scene")):
        if value:
            return str(value)
    return None


def merged(base: Scene | None, extra: Scene | None) -> Scene | None:
    """`extra`'s objects beside `base`'s (a recipe's own scene in the cell's); the larger margin."""
    if base is None or extra is None:
        return base or extra
    from ..kinematics.keepout import Scene

    names = set(base.names())
    clash = [o.name for o in extra.objects if o.name in names]
    if clash:
        raise BadInput(f"{extra.source or 'the recipe'}: object {clash[0]!r} is in the scene already "
                       f"({base.source or 'the cell'}); give it another name")
    tool = extra.tool_radius if extra.tool_radius is not None else base.tool_radius
    return Scene(base.objects + extra.objects, max(base.margin, extra.margin), tool, base.source)


def contacts_at(scene: Scene, joints: Sequence[float], tcp_offset: Sequence[float] | None) -> list[Contact]:
    """Every object the arm touches (closer than the margin) standing at `joints` (rad)."""
    import numpy as np

    from ..kinematics import keepout

    return keepout.contacts(scene, np.asarray([list(joints)], dtype=float), tcp_offset)


def contacts_dense(scene: Scene, joints: Sequence[Sequence[float]], tcp_offset: Sequence[float] | None,
                   groups: Sequence[int]) -> list[tuple[int, Contact]]:
    """Every object a dense path (a rehearsal's ticks, rad) comes too near, with the group (the
    recipe step) of the sample: the first contact with each object in each group, in path order,
    tested on the rows that keep the sampling bound (kinematics.keepout.thin)."""
    import numpy as np

    from ..kinematics import keepout

    q = np.asarray(joints, dtype=float)
    labels = np.asarray(groups)
    keep = keepout.thin(q, tcp_offset)
    if len(labels):  # a step's first and last rows stay, so every step is tested from its start
        edges = np.nonzero(labels[1:] != labels[:-1])[0]
        mask = np.zeros(len(q), dtype=bool)
        mask[keep] = True
        mask[edges] = True
        mask[edges + 1] = True
        keep = np.nonzero(mask)[0]
    found = keepout.contacts(scene, q[keep], tcp_offset, groups=labels[keep])
    return [(int(labels[keep][c.sample]), c) for c in found]


def refusal(contact: Contact, what: str) -> BadInput:
    """What the user reads when a move would hit something: nothing was sent."""
    return BadInput(f"{what}: {contact.describe()}; nothing was sent")


def check_joints(scene: Scene | None, start: Sequence[float], end: Sequence[float],
                 tcp_offset: Sequence[float] | None, what: str = "the move") -> None:
    """A joint move (rad) from `start` to `end`: BadInput at the first contact."""
    if scene is None or not scene.objects:
        return
    from ..kinematics import keepout

    hit = keepout.first_contact(scene, keepout.joint_path(start, end, tcp_offset), tcp_offset)
    if hit is not None:
        raise refusal(hit, what)


def check_line(scene: Scene | None, start_joints: Sequence[float], start_pose: Sequence[float],
               end_pose: Sequence[float], tcp_offset: Sequence[float] | None, what: str = "the move") -> None:
    """A straight line (poses in mm, rad, base frame) from where the arm is: BadInput at the
    first contact. A line the IK cannot follow is left to the reach checks, which say so."""
    if scene is None or not scene.objects:
        return
    from ..kinematics import keepout

    path = keepout.line_path(start_joints, start_pose, end_pose, tcp_offset)
    if path is None:
        return
    hit = keepout.first_contact(scene, path, tcp_offset)
    if hit is not None:
        raise refusal(hit, what)


def check_poses(scene: Scene | None, start_joints: Sequence[float], poses: Sequence[Sequence[float]],
                tcp_offset: Sequence[float] | None, what: str = "the move") -> None:
    """A path through Cartesian poses (an arc or circle, sampled): BadInput at the first contact."""
    if scene is None or not scene.objects:
        return
    from ..kinematics import keepout

    path = keepout.points_path(start_joints, poses, tcp_offset)
    if path is None:
        return
    hit = keepout.first_contact(scene, path, tcp_offset)
    if hit is not None:
        raise refusal(hit, what)


# --------------------------------------------------------------------------
# The guard every motion request passes (client/arm.py's Arm.motion_guard)


class SceneGuard:
    """Checks each motion request against the scene before it is sent (docs/DESIGN.md §3, keep-out
    volumes): the move's whole path from where the arm will be when it starts (where it is now,
    or where the moves queued before end). Installed on every arm app/connect.py opens, so the
    CLI, the shell, recipes, G-code and the Python API are checked by this one implementation.
    The scene is read on the first motion request (a read-only command never reads it)."""

    def __init__(self, load_scene: Any, trajectory: Any = None) -> None:
        self._load = load_scene
        self._scene: Any = False
        self._queued_end: list[float] | None = None  # joints (rad) where the queued moves end
        # the samples (rad) of the trajectory loaded on the target, or None where it cannot say
        # (app/trajectory.py loaded_samples): called with the arm, on a playback only
        self._trajectory = trajectory
        self._servo = ServoCheck()  # a servo stream under way (app/servocheck.py)

    def scene(self) -> Any:
        if self._scene is False:
            self._scene = self._load()
        return self._scene

    def __call__(self, arm: Any, register: str, params: dict[str, Any]) -> None:
        scene = self.scene()
        if scene is None or not scene.objects:
            return
        from ..kinematics import keepout
        from .calibration import current_offsets

        if register in SERVO or register == "servo_stream":
            self._queued_end = None  # a servo target does not queue: the arm is where it is
            self._servo(arm, scene, register, params)
            return
        self._servo.reset()  # any other motion request ends a stream
        tcp, world = current_offsets(arm)
        if register in _UNQUEUED:
            self._queued_end = None  # these do not queue: the arm is where it is
            self._unqueued(arm, scene, register, params, tcp)
            return
        start = self._start(arm)
        path = _path(register, params, start, tcp, world)
        if path is None:  # a request that moves nothing, or one the reach checks refuse on their own
            return
        hit = keepout.first_contact(scene, path, tcp)
        if hit is not None:
            raise refusal(hit, register.replace("_", " "))
        if not _check_only(params):
            self._queued_end = [float(v) for v in path[-1]]

    def _unqueued(self, arm: Any, scene: Any, register: str, params: dict[str, Any], tcp: Sequence[float]) -> None:
        """A velocity or a playback: the path it sweeps from where the arm is (docs/KINEMATICS.md §8)."""
        from ..kinematics import keepout, sweeps

        start = [float(v) for v in arm.joints()[:6]]
        what = register.replace("_", " ")
        duration = params.get("duration")
        if register == "vc_set_jointv":
            speeds = [float(v) for v in params["joint_speeds"][:6]]
            if not any(speeds):
                return  # a stop is never refused
            path = sweeps.joint_velocity(start, speeds, duration, tcp_offset=tcp)
            what = f"the joint velocity ({_for(duration, 'until a joint reaches its limit')})"
        elif register == "vc_set_cartv":
            speeds = [float(v) for v in params["speeds"][:6]]
            if not any(speeds):
                return
            path = sweeps.tcp_velocity(start, speeds, bool(params.get("coord")), duration, tcp_offset=tcp)
            what = f"the TCP velocity ({_for(duration, 'until it leaves the reach')})"
        else:  # play_traj
            samples = self._trajectory(arm) if self._trajectory is not None else None
            if samples is None:
                raise BadInput("traj play: the trajectory's samples are on the controller, which does not give "
                               "them out, so lite6 cannot check the playback against the scene; nothing was sent",
                               hint="play it with no scene in force, or on a simulator (`lite6 sim serve "
                               "--scene FILE` stops it at a contact)")
            if not samples:
                return  # nothing loaded: the controller refuses the playback itself
            rows = [*samples, samples[0]] if int(params.get("times", 1)) > 1 else list(samples)
            path = sweeps.playback(start, rows, tcp)
            what = f"the trajectory playback ({len(samples)} samples)"
        found = keepout.first_contact_dense(scene, path, tcp)
        if found is not None:
            raise refusal(found[1], what)

    def _start(self, arm: Any) -> list[float]:
        """The joints the move starts from: where the queued moves end while the arm is busy."""
        if self._queued_end is not None:
            state = arm.request("get_state").params["state"]
            if state == 1 or arm.request("get_cmdnum").params.get("cmdnum", 0) > 0:
                return self._queued_end
        return [float(v) for v in arm.joints()[:6]]


_UNQUEUED = ("vc_set_jointv", "vc_set_cartv", "play_traj")


def _for(duration: Any, otherwise: str) -> str:
    return f"for {float(duration):g} s" if duration is not None and duration > 0 else otherwise


def check_requests(scene: Scene | None, arm: Any, requests: Sequence[tuple[str, dict[str, Any]]],
                   what: str) -> None:
    """A sequence of motion requests, each from where the one before ends, checked before the
    first is sent (BadInput at the first contact). A joint move whose joints are None returns
    to where the first request ends (move lines' calibration, app/moves.py)."""
    if scene is None or not scene.objects:
        return
    from ..kinematics import keepout
    from .calibration import current_offsets

    tcp, world = current_offsets(arm)
    start = [float(v) for v in arm.joints()[:6]]
    first: list[float] | None = None
    for register, params in requests:
        if register == "move_joint" and params.get("joints") is None:
            params = {**params, "joints": first if first is not None else start}
        path = _path(register, params, start, tcp, world)
        if path is None:  # one the reach checks refuse on their own: the later ones cannot be known
            return
        hit = keepout.first_contact(scene, path, tcp)
        if hit is not None:
            raise refusal(hit, what)
        start = [float(v) for v in path[-1]]
        first = start if first is None else first


def _check_only(params: dict[str, Any]) -> bool:
    return bool(params.get("only_check_type"))


def _path(register: str, params: dict[str, Any], start: list[float], tcp: Sequence[float],
          world: Sequence[float]) -> Any:
    """The sampled joint path (N, 6) a motion request makes from `start`, or None."""
    from ..kinematics import keepout

    if register in ("move_joint", "move_jointb"):
        return keepout.joint_path(start, list(params["joints"][:6]), tcp)
    if register == "move_home":
        return keepout.joint_path(start, [0.0] * 6, tcp)
    start_pose = keepout.pose_of(start, tcp)
    if register == "move_relative":
        delta = list(params["delta"][:6])
        if params.get("is_joint_motion"):
            return keepout.joint_path(start, [s + d for s, d in zip(start, delta)], tcp)
        from .motion_checks import relative_end

        return keepout.line_path(start, start_pose, relative_end(start_pose, delta), tcp)
    if register == "move_line":
        pose = keepout.rpy_pose(params["pose"], bool(params.get("is_axis_angle")))
        end = keepout.tool_frame_end(start_pose, pose) if params.get("coord") == 1 else keepout.to_base(pose, world)
        return keepout.line_path(start, start_pose, end, tcp)
    if register == "move_circle":
        axis_angle = bool(params.get("is_axis_angle"))
        p1, p2 = (keepout.rpy_pose(params[k], axis_angle) for k in ("pose1", "pose2"))
        if params.get("coord") == 1:  # points in the tool frame of where the circle starts
            p1, p2 = keepout.tool_frame_end(start_pose, p1), keepout.tool_frame_end(start_pose, p2)
        else:
            p1, p2 = keepout.to_base(p1, world), keepout.to_base(p2, world)
        return keepout.arc_path(start, start_pose, p1, p2, float(params["percent"]), tcp)
    return None
