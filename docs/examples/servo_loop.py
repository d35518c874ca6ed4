"""Servo mode: stream joint targets at 100 Hz (a sine on J1) and print the pacing.

    python docs/examples/servo_loop.py [TARGET]
"""

import math
import sys

import lite6cli as lite6

target = sys.argv[1] if len(sys.argv) > 1 else "sim"
with lite6.connect(target) as arm:
    arm.enable()
    start = arm.move_joint([0, 10, 40, 0, 30, 0], speed=30).target
    with arm.servo_stream(rate=100) as servo:          # servo mode for the block, position mode after
        for i in range(200):
            j1 = 5 * math.sin(2 * math.pi * i / 200)  # degrees, a small step every 10 ms
            servo.send(start.offset(j1))
    print(f"{servo.sent} targets at {servo.jitter['rate_achieved']:.1f} Hz, "
          f"p99 jitter {servo.jitter['jitter_p99_ms']:.3f} ms; J1 now {arm.joints.j1:.2f} deg")
