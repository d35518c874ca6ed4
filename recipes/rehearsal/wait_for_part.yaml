# Wait for a part sensor, pick the part with the vacuum gripper, put it down.
# Rehearse it unattended on a simulator, its sensors played by a schedule:
#   lite6 sim serve --port 10502 --speed 10 &
#   lite6 sim script recipes/rehearsal/wait_for_part.inputs.yaml --target tcp://127.0.0.1:10502
#   lite6 -r tcp://127.0.0.1:10502 run recipes/rehearsal/wait_for_part.yaml
version: 1
name: Wait for a part, pick it by vacuum
units: {angles: deg}
poses:
  above: {joints: [0, 20, 50, 0, 30, 0]}
steps:
  - move_joint: {to: above, speed: 60}
  - log: "waiting for the part sensor (controller input 2)"
  - wait_for: {input: {controller: 2}, value: 1, timeout: 60}
  - vacuum: {state: on, wait: true, timeout: 10}
  - move_joint: {to: above, offset: [0, 0, 30]}
  - vacuum: off
  - move_joint: above
