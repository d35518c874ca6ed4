# The cell's main job: check the tool, then pick and place one part (each a recipe of its own).
#   lite6 recipe check recipes/main_cell.yaml
#   lite6 run recipes/main_cell.yaml
version: 1
name: Main cell
units: {angles: deg}
defaults: {joint_speed: 40}
poses:
  home: {joints: [0, 10, 40, 0, 30, 0]}
vars: {parts: 1}
steps:
  - move_joint: home
  - call: tool_io_check.yaml                      # paths are relative to this file
  - call: {file: pick_and_place.yaml, vars: {parts: "{parts}", approach: 60}}
  - move_joint: home
