"""Small recipes the view's tests draw and run: three poses in a row in front of the arm
(a, b, c: 200 mm apart along y at x = 300, z = 100, the tool down), and a wall between a and c."""

from __future__ import annotations

HEAD = """version: 1
name: {name}
units: {{angles: deg}}
poses:
  a: {{pose: [300, -200, 100, 180, 0, 0]}}
  b: {{pose: [300, 0, 100, 180, 0, 0]}}
  c: {{pose: [300, 200, 100, 180, 0, 0]}}
steps:
"""
WALL = "margin: 5\nobjects:\n  wall: {box: {center: [300, 0, 40], size: [40, 40, 80]}}\n"


def recipe(name: str, *steps: str) -> str:
    """A recipe over the poses a, b, c: each of `steps` one step's YAML (`move_line: b`)."""
    return HEAD.format(name=name) + "".join(f"  - {s}\n" for s in steps)
