# A palletizer that skips empty feeder slots and counts the parts it placed.
# Controller inputs 0-3 are the feeder's part sensors, one per slot.
#   lite6 recipe check recipes/control/palletize_feeder.yaml --input controller.0=1 --input controller.2=1
version: 1
name: Palletize from a 4-slot feeder
defaults: {speed: 200, acc: 3000, joint_speed: 60, joint_acc: 600}
setup:
  tcp_offset: [0, 0, 40, 0, 0, 0]
poses:
  home: {joints: [0, 10, 40, 0, 30, 0]}
  feeder: {pose: [150, -250, 100, 180, 0, 0]}
vars: {slots: 4, pitch: 40, parts: 0, x0: 220, y0: -35, cols: 2}
procedures:
  pick:
    params: [slot]
    steps:
      - move_line: {to: feeder, offset: ["{slot * pitch}", 0, 60], radius: 10}
      - move_line: {to: feeder, offset: ["{slot * pitch}", 0, 0], speed: 80}
      - vacuum: on
      - move_line: {to: feeder, offset: ["{slot * pitch}", 0, 60], radius: 10}
  place:
    params: [n]
    steps:
      - move_line: {to: ["{x0 + n // cols * 60}", "{y0 + n % cols * 70}", 120, 180, 0, 0], radius: 10}
      - move_line: {to: ["{x0 + n // cols * 60}", "{y0 + n % cols * 70}", 60, 180, 0, 0], speed: 80}
      - vacuum: off
      - move_line: {to: [0, 0, 60, 0, 0, 0], relative: true}
steps:
  - move_joint: home
  - repeat:
      times: "{slots}"
      as: slot
      steps:
        - read: {input: {controller: "{slot}"}, as: present}
        - if: {cond: present == 0, then: [{log: "slot {slot} is empty"}, continue]}
        - call: {procedure: pick, vars: {slot: "{slot}"}}
        - call: {procedure: place, vars: {n: "{parts}"}}
        - count: parts
  - log: "{parts} parts placed"
  - move_joint: home
