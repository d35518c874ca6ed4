# Exercise the tool IO: gripper, vacuum, tool and controller outputs, and an input check.
#   lite6 run recipes/tool_io_check.yaml --step      # confirm each step
version: 1
name: Tool IO check
units: {angles: deg}
poses:
  check: {joints: [0, 20, 50, 0, 30, 0]}
vars: {cycles: 2, settle: 0.2}
steps:
  - set: {collision_sensitivity: 3}
  - move_joint: {to: check, speed: 30}
  - repeat:
      times: "{cycles}"
      as: n
      steps:
        - log: "gripper cycle {n + 1} of {cycles}"
        - gripper: open
        - wait: "{settle}"
        - gripper: close
        - wait: "{settle}"
  - gripper: stop
  - vacuum: on                  # YAML 1.1 "on" is read as the on/off word it is here
  - wait: "{settle}"
  - vacuum: {state: off}
  - gpio: {tool: 0, value: 1}
  - gpio: {tool: 0, value: 0}
  - gpio: {controller: 3, value: on}
  - wait_for: {input: {controller: 2}, value: 0, timeout: 2}
  - gpio: {controller: 3, value: off}
  - wait_for: {input: {tool: 1}, value: 0, timeout: 2}
  - move_joint: {to: check, offset: [0, 0, 30]}     # a joint target moved 30 mm up (FK, offset, IK)
  - move_joint: check
