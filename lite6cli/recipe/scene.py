"""A recipe's own `scene:`: keep-out volumes written inline or named as a file, validated with
file:line:column like every other key (docs/KINEMATICS.md §8; the format is kinematics/keepout.py's).
The run and the check add them to the scene in force (app/scene.py merged)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..errors import BadInput
from .fields import Problems
from .loader import Map, Node, Scalar, Seq, kind_of, to_data


def _node_at(node: Node, path: str) -> Node:
    """The node a SceneError's key path names (`objects.post.cylinder.radius`, `...center[1]`),
    or the nearest one written above it."""
    import re

    here = node
    for part in re.findall(r"[^.\[\]]+|\[\d+\]", path):
        if part.startswith("[") and isinstance(here, Seq):
            i = int(part[1:-1])
            if i >= len(here.items):
                break
            here = here.items[i]
        elif isinstance(here, Map):
            entry = here.entries.get(part)
            if entry is None:
                break
            here = entry[1]
        else:
            break
    return here


def read(problems: Problems, node: Node | None, recipe: Path) -> Any:
    """The recipe's scene (kinematics.keepout.Scene), or None; a problem at the node on a mistake."""
    if node is None:
        return None
    if isinstance(node, Scalar) and isinstance(node.value, str):
        from ..app.scene import load

        path = Path(node.value)
        if not path.is_absolute():
            path = recipe.parent / path
        try:
            return load(str(path))
        except BadInput as exc:
            problems.add(node.mark, f"scene: {exc}")
            return None
    if not isinstance(node, Map):
        problems.add(node.mark, f"scene: a mapping of margin: and objects:, or a file name; got {kind_of(node)}")
        return None
    from ..kinematics import keepout

    try:
        return keepout.parse(to_data(node), f"{recipe}")
    except keepout.SceneError as exc:
        problems.add(_node_at(node, exc.path).mark, f"scene: {exc}")
        return None
