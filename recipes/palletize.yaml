# Palletize: suction parts from one infeed spot onto a grid, layer by layer (nested repeats).
#   lite6 recipe check recipes/palletize.yaml
#   lite6 run recipes/palletize.yaml --speed-scale 0.5
version: 1
name: Palletize a 2 x 2 grid, 2 layers
units: {angles: deg}
defaults: {speed: 200, acc: 3000, joint_speed: 60, joint_acc: 600}
setup:
  tcp_offset: [0, 0, 40, 0, 0, 0]        # the vacuum cup
  tcp_load: {mass: 0.2, center: [0, 0, 20]}
poses:
  home: {joints: [0, 10, 40, 0, 30, 0]}
  infeed: {pose: [150, -250, 100, 180, 0, 0]}
vars:
  rows: 2
  cols: 2
  layers: 2
  pitch_x: 60        # mm between rows
  pitch_y: 70        # mm between columns
  layer_height: 30   # mm per layer
  x0: 220            # the first place, bottom layer
  y0: -35
  z0: 60
  clear: 60          # mm above a part while moving
steps:
  - move_joint: home
  - repeat:
      times: "{layers}"
      as: layer
      steps:
        - log: "layer {layer + 1} of {layers}"
        - repeat:
            times: "{rows}"
            as: row
            steps:
              - repeat:
                  times: "{cols}"
                  as: col
                  steps:
                    - move_line: {to: infeed, offset: [0, 0, "{clear}"], radius: 15}
                    - move_line: {to: infeed, speed: 80}
                    - vacuum: on
                    - move_line: {to: infeed, offset: [0, 0, "{clear}"], radius: 15}
                    - move_line:
                        to: ["{x0 + row * pitch_x}", "{y0 + col * pitch_y}",
                             "{z0 + layer * layer_height + clear}", 180, 0, 0]
                        radius: 15
                    - move_line:
                        to: ["{x0 + row * pitch_x}", "{y0 + col * pitch_y}", "{z0 + layer * layer_height}",
                             180, 0, 0]
                        speed: 80
                    - vacuum: off
  - move_line: {to: infeed, offset: [0, 0, "{clear}"]}
  - move_joint: home
