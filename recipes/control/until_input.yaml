# A cycle that runs until controller input 3 goes high (the operator's "end of shift" button).
#   lite6 recipe check recipes/control/until_input.yaml --input controller.3=1
#   lite6 run recipes/control/until_input.yaml        # kill -USR1 PID also ends it after the cycle
version: 1
name: Pick and place until input 3
unattended: true                 # every loop on a condition must have max:
defaults: {speed: 200, acc: 3000, joint_speed: 60, joint_acc: 600}
poses:
  home: {joints: [0, 10, 40, 0, 30, 0]}
  pick: {pose: [250, -100, 120, 180, 0, 0]}
  place: {pose: [250, 100, 120, 180, 0, 0]}
vars: {cycles: 0}
steps:
  - move_joint: home
  - repeat:
      until: controller_input(3) == 1
      max: 10000
      steps:
        - move_line: {to: pick, offset: [0, 0, 50], radius: 10}
        - move_line: pick
        - gripper: close
        - move_line: {to: pick, offset: [0, 0, 50], radius: 10}
        - move_line: {to: place, offset: [0, 0, 50], radius: 10}
        - move_line: place
        - gripper: open
        - move_line: {to: place, offset: [0, 0, 50]}
        - count: cycles
  - log: "{cycles} cycles"
  - move_joint: home
