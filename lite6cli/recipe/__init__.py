"""YAML recipes: load with marks, validate completely, run step by step (DESIGN.md 1, issue 6).

Nothing here imports yaml at package import time: `loader` does, and only the
`run` and `recipe` commands import the loader.
"""
