"""The application layer: what every front end (cli/, repl/, recipe/) shares, with no Click.

Environment, output rendering, outcomes and exit codes, the config file, opening an arm from a
target (the composition root: the one module that names both client/ and sim/), value checks and
unit conversion, the typed settings table. See docs/ARCHITECTURE.md §1.
"""
