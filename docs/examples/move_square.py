"""Move the TCP around a 100 mm square, then back to where it started.

    python docs/examples/move_square.py [TARGET]     # TARGET: sim (default), sim://NAME, tcp://HOST
"""

import sys

import lite6cli as lite6

target = sys.argv[1] if len(sys.argv) > 1 else "sim"
with lite6.connect(target) as arm:
    arm.enable()
    arm.move_joint([0, 10, 40, 0, 30, 0], speed=30)
    corner = lite6.Pose(250, -50, 200, 180, 0, 0)
    for dx, dy in ((0, 0), (100, 0), (100, 100), (0, 100), (0, 0)):
        arm.move_line(corner.offset(dx, dy), speed=100)  # blocks until there; raises on failure
        print("at", arm.pose)
