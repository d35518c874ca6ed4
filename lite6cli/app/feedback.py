"""The controller's feedback frames for this command's own requests (`--feedback TYPES`): the
mask register 254 sets for the connection (the SDK's set_feedback_type) and each frame, as it is
read, as a line on stderr (the SDK's feedback callback). docs/PROTOCOL.md §5.4 has the frame; the
mask holds for the connection that set it, so only a command's own motion is reported.
"""

from __future__ import annotations

import json

from ..errors import BadInput
from ..protocol.errors import UnknownRegister
from ..protocol.frame import Feedback
from ..protocol.registers import lookup

# the mask's bits, as the SDK documents set_feedback_type
TYPES = {"start": 1, "finish": 2, "trigger": 4}
NAMES = {v: k for k, v in TYPES.items()}
DISCARDED = 2  # a finish frame's code for a task the controller dropped (too short to plan)


def parse_types(text: str) -> int:
    """`start,finish` -> the mask (3); `off` -> 0. BadInput naming the word otherwise."""
    words = [w.strip() for w in text.split(",")]
    if words == ["off"]:
        return 0
    mask = 0
    for word in words:
        if word not in TYPES:
            raise BadInput(f"--feedback {text!r}: {word!r} is not a feedback type; use "
                           f"{', '.join(TYPES)} (comma-separated) or off")
        mask |= TYPES[word]
    return mask


def as_dict(fb: Feedback) -> dict[str, object]:
    try:
        name = lookup(fb.register).name
    except UnknownRegister:
        name = f"register {fb.register}"
    return {"feedback": NAMES.get(fb.feedback_type, str(fb.feedback_type)), "register": fb.register,
            "name": name, "tid": fb.tid, "task_id": fb.task_id, "code": fb.code,
            "discarded": fb.feedback_type == TYPES["finish"] and fb.code == DISCARDED,
            "controller_us": fb.timestamp_us}


def line(fb: Feedback, as_json: bool) -> str:
    """What the user reads for one frame: a JSON object per line with --json, else words."""
    d = as_dict(fb)
    if as_json:
        return json.dumps(d) + "\n"
    code = "discarded (code 2)" if d["discarded"] else f"code {fb.code}"
    return (f"feedback: {d['feedback']} of {d['name']} ({fb.register}), request {fb.tid}, task {fb.task_id}, "
            f"{code}, controller time {fb.timestamp_us / 1e6:.6f} s\n")
