"""Record a motion with the controller's recorder, save it, load it and play it back twice.

    python docs/examples/trajectory_record_play.py [TARGET]
"""

import sys

import lite6cli as lite6

target = sys.argv[1] if len(sys.argv) > 1 else "sim"
with lite6.connect(target) as arm:
    arm.enable()
    arm.move_joint([0, 10, 40, 0, 30, 0], speed=30)
    arm.trajectory.start_recording()
    arm.move_joint([30, 10, 40, 0, 30, 0], speed=30)
    arm.move_joint([0, 10, 40, 0, 30, 0], speed=30)
    arm.trajectory.stop_recording()
    arm.trajectory.save("api-example.traj")
    arm.trajectory.load("api-example.traj")
    arm.trajectory.play(times=2, speed=2)             # waits; position mode again after it
    print("played back; joints", arm.joints)
