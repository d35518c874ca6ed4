# Pick parts from the infeed and place them on the outfeed with the Lite 6 gripper.
#   lite6 recipe check recipes/pick_and_place.yaml
#   lite6 run recipes/pick_and_place.yaml
version: 1
name: Pick and place
description: Move `parts` parts from the infeed to the outfeed, approaching each from above.
units: {angles: deg}
defaults: {speed: 150, acc: 2000, joint_speed: 40, joint_acc: 500}
setup:
  tcp_offset: [0, 0, 60, 0, 0, 0]        # the gripper's fingertips, 60 mm below the flange
  tcp_load: {mass: 0.3, center: [0, 0, 30]}
poses:
  home: {joints: [0, 10, 40, 0, 30, 0]}
  pick: {pose: [250, -100, 120, 180, 0, 0]}
  place: {pose: [250, 120, 120, 180, 0, 0]}
vars:
  parts: 2          # callers may change these: call: {file: pick_and_place.yaml, vars: {parts: 1}}
  approach: 80      # mm above a pick or place pose
  slow: 60          # mm/s for the last few millimetres
steps:
  - move_joint: home
  - gripper: open
  - repeat:
      times: "{parts}"
      as: part
      steps:
        - log: "part {part + 1} of {parts}"
        - move_joint: {to: pick, offset: [0, 0, "{approach}"]}   # a pose target, reached by a joint move
        - move_line: {to: pick, speed: "{slow}"}
        - gripper: close
        - wait: 0.3
        - move_line: {to: pick, offset: [0, 0, "{approach}"], radius: 20}   # blends into the next move
        - move_line: {to: place, offset: [0, 0, "{approach}"], radius: 20}
        - move_line: {to: place, speed: "{slow}"}
        - gripper: open
        - wait: 0.3
        - move_line: {to: place, offset: [0, 0, "{approach}"]}
  - gripper: stop
  - move_joint: home
