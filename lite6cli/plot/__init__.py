"""Pictures: a Scene (scene.py) from a rehearsal or a log, drawn with matplotlib (draw.py)."""
