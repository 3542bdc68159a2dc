"""Map load benchmark: a SIDE x SIDE grid of 1 m squares read by `load_map` (YAML, checks, adjacency).

Out: the CPU seconds of each run, sorted, and their median. `bench/results/maps.md` has the figures.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from hindsight.compiler.diagnostics import Diagnostics  # noqa: E402 - after making the repository importable
from hindsight.compiler.map_reader import load_map  # noqa: E402
from hindsight.compiler.source import Source  # noqa: E402


def grid_map(side: int) -> str:
    """Return the YAML of a side x side grid of 1 m squares named c{i}_{j}."""
    squares = (
        f"  - name: c{i}_{j}\n    points: [[{i}, {j}], [{i + 1}, {j}], [{i + 1}, {j + 1}], [{i}, {j + 1}]]\n"
        for i in range(side)
        for j in range(side)
    )
    return "regions:\n" + "".join(squares)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--side", type=int, default=32)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    text = grid_map(args.side)
    times = []
    for _ in range(args.repeats):
        start = time.process_time()
        world = load_map(Source("grid.map.yaml", text), Diagnostics())
        times.append(time.process_time() - start)
        if world is None or len(world.regions) != args.side**2:
            print("the grid did not load", file=sys.stderr)
            return 1
    times.sort()
    median = times[len(times) // 2]
    shown = " ".join(f"{seconds:.2f}" for seconds in times)
    print(f"{args.side}x{args.side} grid, {args.side**2} regions: CPU s {shown}; median {median:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
