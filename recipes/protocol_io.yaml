# Outputs that switch by themselves, analog outputs, velocity moves, a servo stream from a CSV
# file, and a trajectory recorded, saved and played back.
#   lite6 recipe check recipes/protocol_io.yaml
#   lite6 run recipes/protocol_io.yaml
version: 1
name: The rest of the protocol
defaults: {speed: 150, acc: 2000, joint_speed: 60, joint_acc: 600}
poses:
  home: {joints: [0, 10, 40, 0, 30, 0]}
setup:
  tcp_load: {mass: 0.2, center: [0, 0, 30]}
  collision_sensitivity: 3
steps:
  - move_joint: home
  - analog: {controller: 0, volts: 2.5}                           # AO0 now
  - gpio: {controller: 2, value: 1, delay: 1.5}                    # CO2 in 1.5 s
  - gpio: {controller: 3, value: 1, at: [250, 0, 200], radius: 5}  # CO3 as the TCP passes there
  - analog: {controller: 1, volts: 7, at: [250, 0, 200], radius: 5}
  - move_line: [250, 0, 200, 180, 0, 0]
  - log: "CO3 = {controller_output(3)}, z = {pose(3)} mm"
  - move_joint: home
  - velocity: {joints: [10, 0, 0, 0, 0, 0], duration: 1}          # J1 at 10 deg/s for 1 s
  - velocity: {line: [0, 0, 20, 0, 0, 0], duration: 0.5}          # the TCP up at 20 mm/s
  - move_joint: home
  - servo_stream: {file: data/wave.csv, rate: 100}                # 201 rows, 2 s
  - traj: {record: on}
  - move_joint: {to: [20, 10, 40, 0, 30, 0], speed: 40}
  - move_joint: home
  - traj: {record: off}
  - traj: {save: protocol_io.traj}
  - traj: {play: protocol_io.traj, times: 2, speed: 2}
  - set: {teach_sensitivity: 2, tcp_load: {mass: 0, center: [0, 0, 0]}}
  - move_joint: home
