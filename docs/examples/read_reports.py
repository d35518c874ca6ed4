"""Read the report streams: live develop reports while a move runs, and a CSV log beside it.

    python docs/examples/read_reports.py [TARGET] [LOG.csv]
"""

import sys

import lite6cli as lite6

target = sys.argv[1] if len(sys.argv) > 1 else "sim"
log_path = sys.argv[2] if len(sys.argv) > 2 else "reports.csv"
with lite6.connect(target) as arm:
    arm.enable()
    arm.move_joint([0, 10, 40, 0, 30, 0], speed=30)
    with arm.log(log_path, fields=["state", "joints", "pose"]) as log:
        move = arm.move_line(lite6.Pose(250, 0, 150, 180, 0, 0), speed=100, wait=False)
        with arm.reports("develop") as reports:       # about 100 a second
            for n, rep in enumerate(reports):
                if n % 10 == 0:
                    print(f"state {rep.state}  z {rep.pose.z:7.2f} mm")
                if move.done:
                    break
    print(f"{log.rows} rows in {log_path}; ended at {arm.pose}")
