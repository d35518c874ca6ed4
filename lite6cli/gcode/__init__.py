"""`lite6 gcode`: a UFACTORY G-code program validated completely, then run as protocol commands.

program.py validates (the language itself is protocol/gcode.py, shared with the
simulator's G-code port); runner.py sends it, with progress and a safe stop.
"""
