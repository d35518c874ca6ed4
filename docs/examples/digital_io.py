"""Controller and tool digital IO: set outputs, read inputs.

    python docs/examples/digital_io.py [TARGET]
"""

import sys

import lite6cli as lite6

target = sys.argv[1] if len(sys.argv) > 1 else "sim"
with lite6.connect(target) as arm:
    arm.io.controller[3] = 1          # CO3 on (after queued motion, as the controller does by default)
    print("CO3 =", arm.io.controller[3])
    arm.io.controller.set(3, 0, now=True)   # off at once, even mid-move
    arm.io.tool[0] = 1
    print("TO0 =", arm.io.tool[0], " TI0 =", arm.io.tool_input(0), " CI0 =", arm.io.controller_input(0))
    arm.io.tool[0] = 0
    try:
        arm.io.controller[16] = 1     # there is no such output: refused, nothing sent
    except lite6.UsageError as exc:
        print("refused:", exc)
