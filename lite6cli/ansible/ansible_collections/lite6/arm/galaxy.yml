namespace: lite6
name: arm
version: 0.1.0
readme: README.md
authors:
  - lite6 developers
description: Drive UFACTORY Lite 6 arms with lite6 (facts, settings made true, recipes), over its Python API.
license:
  - MIT
tags: [robotics, lite6, xarm]
dependencies: {}
