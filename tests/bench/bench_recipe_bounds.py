"""How fast and in how much memory a recipe with a huge repeat count is refused.

`repeat: {times: 1e15}` and `repeat 1e6 x repeat 1e6` are refused by counting before
expanding (recipe/validate.py, least_work): target under 0.1 s and under 50 MB each.
Baseline in the same run: validating a valid 10-step recipe (what any check costs).
The figure before the count was checked first was 10.5 s / 620 MB for times: 1e15.

Nothing here is a test: it prints figures. Run: python tests/bench/bench_recipe_bounds.py
"""

from __future__ import annotations

import sys
import tempfile
import textwrap
import time
import tracemalloc
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from lite6cli.recipe.model import RecipeInvalid  # noqa: E402
from lite6cli.recipe.validate import validate  # noqa: E402

CASES = {
    "baseline: 10 steps (valid)": "steps:\n" + "".join("  - wait: 0.1\n" for _ in range(10)),
    "times: 1e15": "steps:\n  - repeat: {times: 1e15, steps: [{wait: 0.1}]}\n",
    "1e6 x 1e6": textwrap.dedent("""\
        steps:
          - repeat:
              times: 1000000
              steps:
                - repeat: {times: 1000000, steps: [{wait: 0.1}]}
        """),
}


def measure(path: Path) -> tuple[float, float, bool]:
    """(seconds, peak MiB traced, refused) of one validation."""
    tracemalloc.start()
    t0 = time.perf_counter()
    try:
        validate(path)
        refused = False
    except RecipeInvalid:
        refused = True
    seconds = time.perf_counter() - t0
    peak = tracemalloc.get_traced_memory()[1] / (1 << 20)
    tracemalloc.stop()
    return seconds, peak, refused


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        print(f"{'recipe':32} {'seconds':>9} {'peak MiB':>9}  outcome   (target: < 0.1 s, < 50 MiB)")
        for name, body in CASES.items():
            path = Path(tmp) / "r.yaml"
            path.write_text("version: 1\n" + body)
            runs = [measure(path) for _ in range(3)]
            seconds = min(r[0] for r in runs)
            peak = max(r[1] for r in runs)
            print(f"{name:32} {seconds:9.4f} {peak:9.2f}  {'refused' if runs[0][2] else 'valid'}")


if __name__ == "__main__":
    main()
