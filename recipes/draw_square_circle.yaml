# Draw a square with blended corners, then a full circle and an arc, with a pen in the tool.
#   lite6 recipe check recipes/draw_square_circle.yaml
version: 1
name: Draw a square and a circle
units: {angles: deg}
defaults: {speed: 120, acc: 1500, joint_speed: 40}
setup:
  tcp_offset: [0, 0, 100, 0, 0, 0]       # the pen tip
poses:
  home: {joints: [0, 10, 40, 0, 30, 0]}
  above: {pose: [250, 0, 200, 180, 0, 0]}
vars:
  cx: 250      # centre of the drawing, mm
  cy: 0
  z: 150       # paper height
  lift: 20     # pen up
  half: 40     # half the square's side
  r: 30        # circle radius
steps:
  - move_joint: home
  - move_line: above
  # the square: pen down at one corner, then three blended corners and back
  - move_line: ["{cx - half}", "{cy - half}", "{z + lift}", 180, 0, 0]
  - move_line: {to: ["{cx - half}", "{cy - half}", "{z}", 180, 0, 0], speed: 40}
  - move_line: {to: ["{cx + half}", "{cy - half}", "{z}", 180, 0, 0], radius: 8}
  - move_line: {to: ["{cx + half}", "{cy + half}", "{z}", 180, 0, 0], radius: 8}
  - move_line: {to: ["{cx - half}", "{cy + half}", "{z}", 180, 0, 0], radius: 8}
  - move_line: {to: ["{cx - half}", "{cy - half}", "{z}", 180, 0, 0]}
  - move_line: {to: [0, 0, "{lift}", 0, 0, 0], relative: true}
  # the circle: from its rightmost point, through the top and the leftmost point, all the way round
  - move_line: ["{cx + r}", "{cy}", "{z + lift}", 180, 0, 0]
  - move_line: {to: ["{cx + r}", "{cy}", "{z}", 180, 0, 0], speed: 40}
  - move_circle:
      pose1: ["{cx}", "{cy + r}", "{z}", 180, 0, 0]
      pose2: ["{cx - r}", "{cy}", "{z}", 180, 0, 0]
      percent: 100
      speed: 60
  # half the circle again as an arc: from here through the bottom to the leftmost point
  - move_arc:
      via: ["{cx}", "{cy - r}", "{z}", 180, 0, 0]
      to: ["{cx - r}", "{cy}", "{z}", 180, 0, 0]
      speed: 60
  - move_line: {to: [0, 0, "{lift}", 0, 0, 0], tool: false, relative: true}
  - move_line: {to: home, speed: 150}      # a joint target, reached in a straight line
