"""Benchmark symbolic strategies (`synth --symbolic`): extraction, file, checker, per realizable bench file.

Each file runs in its own subprocess (`--child FILE`), which prints one JSON line: CPU seconds (user +
sys of the process, `time.process_time`) of the solve (encoding and fixpoint), of the extraction (the
roots as BDDs, the canonical order, the DAG as data), of writing the JSON text, of reading it back and
of the independent checker; the roots' BDD sizes (CUDD's nodes, with complemented edges), the file's
nodes (without) and bytes, and the peak resident set. Prints a table; bench/results/symbolic-strategies.md
has the numbers.

    .venv/bin/python bench/symbolic.py [FILE.slugsin ...] [--timeout 600]

Without files: cinderella_stepmother_n6c2_14_by_6 (whose explicit automaton is too large to list),
firefighting, two_customer_waiter, cinderella_stepmother_n5c2_7_by_4, factory_assembly_7x3_1_0errors,
moving_obstacle_24x24_7glitches, all from ../shared/bench/slugs/.
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared" / "bench" / "slugs"
FILES = (
    "cinderella_stepmother_n6c2_14_by_6.slugsin",
    "firefighting.slugsin",
    "two_customer_waiter.slugsin",
    "cinderella_stepmother_n5c2_7_by_4.slugsin",
    "factory_assembly_7x3_1_0errors.slugsin",
    "moving_obstacle_24x24_7glitches.slugsin",
)


def child(path: Path) -> dict[str, Any]:
    """Measure one file in this process."""
    sys.path.insert(0, str(ROOT))
    from hindsight.backends.slugsin import read_slugsin
    from hindsight.backends.solver import describe_goals
    from hindsight.backends.solver.encoding import encode_spec
    from hindsight.backends.solver.fixpoint import Fixpoint, initially_winning, solve_game
    from hindsight.backends.solver.symbolic_strategy import _goal_names, export, symbolic_roots
    from hindsight.backends.symbolic_json import emit_symbolic_json, read_symbolic_json
    from hindsight.backends.verifier.symbolic import verify_symbolic

    spec = read_slugsin(path.read_text(encoding="utf-8"), str(path))
    clock = time.process_time
    started = clock()
    encoding = encode_spec(spec)
    outcome = solve_game(encoding)
    solved = clock()
    if not isinstance(outcome, Fixpoint) or not initially_winning(encoding, outcome.z, spec.initial):
        return {"file": path.name, "verdict": "unrealizable", "solve": solved - started}
    roots = symbolic_roots(encoding, outcome, spec.initial)
    sizes = {name: u.dag_size for name, u in roots.items()}
    bits = _goal_names(encoding)
    strategy = export(
        encoding.bdd, encoding.inputs, encoding.outputs, bits, describe_goals(spec), spec.initial, roots
    )
    extracted = clock()
    text = emit_symbolic_json(strategy)
    written = clock()
    again = read_symbolic_json(text)
    read = clock()
    verdict = verify_symbolic(again, spec)
    checked = clock()
    return {
        "file": path.name,
        "verdict": "realizable",
        "solve": solved - started,
        "extract": extracted - solved,
        "write": written - extracted,
        "read": read - written,
        "check": checked - read,
        "ok": verdict.ok,
        "strategy_nodes": sizes["strategy"],
        "invariant_nodes": sizes["invariant"],
        "init_nodes": sizes["init"],
        "file_nodes": len(strategy.nodes),
        "bytes": len(text.encode()),
        "max_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss // 1024,
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("files", nargs="*", type=Path)
    parser.add_argument("--timeout", type=float, default=600)
    parser.add_argument("--child", type=Path, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child is not None:
        print(json.dumps(child(args.child)))
        return 0
    files = args.files or [SHARED / name for name in FILES]
    columns = ("file", "solve", "extract", "write", "check", "strategy_nodes", "file_nodes", "bytes", "ok")
    print("| " + " | ".join(columns) + " |")
    print("|" + "---|" * len(columns))
    for path in files:
        try:
            done = subprocess.run(
                [sys.executable, __file__, "--child", str(path)],
                capture_output=True,
                text=True,
                timeout=args.timeout,
                check=True,
            )
        except subprocess.TimeoutExpired:
            print(f"| {path.name} | timeout after {args.timeout:g} s |")
            continue
        except subprocess.CalledProcessError as error:
            print(f"| {path.name} | failed: {error.stderr.strip().splitlines()[-1:]} |")
            continue
        row = json.loads(done.stdout)
        if row["verdict"] != "realizable":
            print(f"| {path.name} | unrealizable ({row['solve']:.2f} s) |")
            continue
        cells = [f"{row[c]:.2f}" if isinstance(row[c], float) else f"{row[c]:,}" for c in columns[1:-1]]
        print(f"| {path.name} | " + " | ".join(cells) + f" | {row['ok']} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
