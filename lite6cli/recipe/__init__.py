"""YAML recipes: load with marks, validate completely, run step by step (docs/DESIGN.md §1; the format is in recipes/README.md).

Nothing here imports yaml at package import time: `loader` does, and only the
`run` and `recipe` commands import the loader.
"""
