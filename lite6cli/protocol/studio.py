"""The controller's Studio HTTP service, where the SDK lists and deletes trajectories (docs/PROTOCOL.md §17).

Not the private protocol: UFACTORY Studio on the controller answers JSON over HTTP on port
18333 (protocol/ports.py shifts it like the others for a simulator). The SDK lists with
POST /cmd {"cmd": "xarm_list_trajs"} and deletes with POST /v2/api {"cmd":
"Core.command.xarm_delete_traj", "args": [{"filename": NAME}], "kwargs": {}}; it reads the mounting
angles Studio keeps with POST /v2/api {"cmd": "XArm.xarm_mount_degrees", "args": [], "kwargs": {}}
(data: [tilt, rotation] in degrees). Pure: bodies and
replies as bytes, no sockets (client/studio.py sends them, sim/studio.py answers them).
"""

from __future__ import annotations

from ..errors import ConnectionFailed

TYPE_CHECKING = False
if TYPE_CHECKING:
    from typing import Any

LIST_PATH, LIST_CMD = "/cmd", "xarm_list_trajs"
API_PATH, DELETE_CMD = "/v2/api", "Core.command.xarm_delete_traj"
MOUNT_CMD = "XArm.xarm_mount_degrees"
SAMPLES_PER_SECOND = 100  # a listed trajectory's "count" is of 100 Hz samples (the SDK divides by 100)


def list_body() -> bytes:
    import json

    return json.dumps({"cmd": LIST_CMD}).encode()


def delete_body(name: str) -> bytes:
    """The name goes as the one positional argument, a mapping, as the SDK sends it."""
    import json

    return json.dumps({"cmd": DELETE_CMD, "args": [{"filename": name}], "kwargs": {}}).encode()


def mount_body() -> bytes:
    import json

    return json.dumps({"cmd": MOUNT_CMD, "args": [], "kwargs": {}}).encode()


def parse_mount(raw: bytes) -> tuple[int, tuple[float, float]]:
    """(code, (tilt, rotation) in degrees) from the mount reply {"code": N, "data": [tilt, rotation]}."""
    import math

    code, data = parse_api(raw)
    if code != 0:
        return code, (0.0, 0.0)
    try:
        tilt, rotation = (float(v) for v in data)
    except (TypeError, ValueError):
        raise ConnectionFailed("the Studio service's mounting angles are not two numbers") from None
    if not (math.isfinite(tilt) and math.isfinite(rotation)):
        raise ConnectionFailed("the Studio service's mounting angles are not finite")
    return code, (tilt, rotation)


def _json(raw: bytes) -> Any:
    import json

    try:
        return json.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, ValueError):
        raise ConnectionFailed("the Studio service answered something that is not JSON") from None


def parse_list(raw: bytes) -> tuple[int, list[dict[str, Any]]]:
    """(code, [{"name", "samples", "seconds"}]) from the list reply {"res": [code, [{"name", "count"}]]}."""
    reply = _json(raw)
    try:
        code, items = reply["res"][0], reply["res"][1]
        out = [{"name": str(i["name"]), "samples": int(i["count"]),
                "seconds": round(int(i["count"]) / SAMPLES_PER_SECOND, 2)} for i in items]
    except (KeyError, IndexError, TypeError, ValueError):
        raise ConnectionFailed("the Studio service's trajectory list is not in the expected shape") from None
    return int(code), out


def parse_api(raw: bytes) -> tuple[int, Any]:
    """(code, data) of a /v2/api reply {"code": N, "data": ...}."""
    reply = _json(raw)
    if not isinstance(reply, dict) or not isinstance(reply.get("code"), int):
        raise ConnectionFailed("the Studio service's reply has no code")
    return reply["code"], reply.get("data")
