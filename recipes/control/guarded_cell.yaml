# A cell with an error handler: on a fault the arm is stopped, then on_error clears the error
# (lite6 run --allow-recover), lifts the tool, opens the gripper and lights the lamp (output 0).
# Input 5 ends the run at the end of a cycle.
#   lite6 run recipes/control/guarded_cell.yaml --allow-recover
version: 1
name: Guarded cell
defaults: {speed: 200, acc: 3000, joint_speed: 60, joint_acc: 600}
poses:
  home: {joints: [0, 10, 40, 0, 30, 0]}
  work: {pose: [250, 0, 120, 180, 0, 0]}
stop_when: {input: {controller: 5}, value: 1}
on_error:
  - recover
  - move_line: {to: [0, 0, 40, 0, 0, 0], relative: true}
  - gripper: open
  - gpio: {controller: 0, value: 1}
finally:
  - gpio: {controller: 1, value: 0}     # the "running" lamp off, however the run ends
steps:
  - gpio: {controller: 1, value: 1}
  - move_joint: home
  - forever:
      max: 100000
      steps:
        - move_line: {to: work, offset: [0, 0, 40], radius: 10}
        - move_line: work
        - gripper: close
        - move_line: {to: work, offset: [0, 0, 40]}
        - move_joint: home
