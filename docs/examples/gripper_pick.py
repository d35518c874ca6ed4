"""Pick a part with the Lite 6 gripper and place it 100 mm further on.

    python docs/examples/gripper_pick.py [TARGET]
"""

import sys

import lite6cli as lite6

target = sys.argv[1] if len(sys.argv) > 1 else "sim"
pick = lite6.Pose(250, -100, 150, 180, 0, 0)
place = pick.offset(dy=200)
with lite6.connect(target) as arm:
    arm.enable()
    arm.gripper.open()
    for where, grip in ((pick, arm.gripper.close), (place, arm.gripper.open)):
        arm.move_line(where.offset(dz=50), speed=150)   # above it
        arm.move_line(where, speed=50)                   # down
        grip()
        print(f"gripper {arm.gripper.state} at {arm.pose}")
        arm.move_line([0, 0, 50, 0, 0, 0], relative=True, speed=150)   # up again (checked before sending)
