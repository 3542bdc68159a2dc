"""Clustering of the safety parts: the spec's conjunct order against the quantification order, paired.

For each file of the shared bench directory and each configuration (`file`: greedy clustering in the
spec's order; `ordered`: the same clustering after `encoding.quantification_order`; `auto`: the
choice `partition` makes), run `solve(spec, strategy=False)` in a fresh interpreter, the three taking
turns at going first so that a drifting machine load falls on all alike. Reports the medians of
`--runs` runs of the fixpoint's CPU seconds and their paired ratios to `file`; the clusters of the
environment's and the system's relation, the summed lifetime of the quantified variables (for each
variable, the clusters it stays in the product), the work the choice goes by (`encoding.work`); and,
from one extra instrumented run per configuration, the largest intermediate BDD of any and-exists
chain (the instrumentation calls dag_size on every intermediate, so that run is not timed).

    .venv/bin/python bench/clustering.py [--runs 5] [--timeout 300] FILE ...
    .venv/bin/python bench/clustering.py --solve CONFIGURATION FILE   # one solve, for farm-bench

`--solve` reads one file and decides it with one configuration, nothing else (the whole process is
what `hindsight synth FILE --only-realizability` does but the command line and the output).
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared" / "bench" / "slugs"
CONFIGURATIONS = ("file", "ordered", "auto")
ORDERED = {"file": False, "ordered": True, "auto": None}  # solve(ordered_conjuncts=...)


def child(configuration: str, path: Path, peak: bool) -> dict[str, Any]:
    sys.path.insert(0, str(ROOT))
    from hindsight.backends.slugsin import read_slugsin
    from hindsight.backends.solver import Realizable, encoding, fixpoint, solve

    spec = read_slugsin(path.read_text(), str(path))
    ordered = ORDERED[configuration]
    shape = encoding.encode_spec(spec, reorder=False, ordered_conjuncts=ordered)
    result: dict[str, Any] = {
        "clusters": [len(shape.env_safety.parts), len(shape.sys_safety.parts)],
        "lifetime": [encoding.lifetime(shape.env_safety), encoding.lifetime(shape.sys_safety)],
        "work": [encoding.work(shape.env_safety), encoding.work(shape.sys_safety)],
    }
    del shape
    largest = [0]
    if peak:
        plain = fixpoint.and_exists

        def measured(u: Any, part: Any, names: Any) -> Any:
            w = plain(u, part, names)
            largest[0] = max(largest[0], u.dag_size, w.dag_size)
            return w

        fixpoint.and_exists = measured
    started = time.process_time()
    outcome = solve(spec, strategy=False, ordered_conjuncts=ordered)
    result["seconds"] = time.process_time() - started
    result["fixpoint"] = outcome.statistics.fixpoint_seconds
    result["verdict"] = "realizable" if isinstance(outcome, Realizable) else "unrealizable"
    if peak:
        result["peak"] = largest[0]
    return result


def run(configuration: str, path: Path, timeout: float, peak: bool = False) -> dict[str, Any]:
    command = [sys.executable, __file__, "--child", configuration, str(path)] + (["--peak"] if peak else [])
    try:
        done = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"timeout": True}
    if done.returncode != 0:
        return {"error": done.stderr[-300:]}
    answer: dict[str, Any] = json.loads(done.stdout.strip().splitlines()[-1])
    return answer


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--child", nargs=2, metavar=("CONFIGURATION", "FILE"), help=argparse.SUPPRESS)
    parser.add_argument("--peak", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--solve", nargs=2, metavar=("CONFIGURATION", "FILE"), help="decide one file")
    parser.add_argument("--runs", type=int, default=5, help="paired runs per file (default 5)")
    parser.add_argument("--timeout", type=float, default=300, help="seconds per run (default 300)")
    parser.add_argument("--no-peak", action="store_true", help="skip the instrumented runs")
    parser.add_argument("files", nargs="*", help="files of the shared bench directory")
    args = parser.parse_args()
    if args.solve:
        from hindsight.backends.slugsin import read_slugsin
        from hindsight.backends.solver import Realizable, solve

        path = Path(args.solve[1])
        spec = read_slugsin(path.read_text(), str(path))
        outcome = solve(spec, strategy=False, ordered_conjuncts=ORDERED[args.solve[0]])
        print("realizable" if isinstance(outcome, Realizable) else "unrealizable")
        return
    if args.child:
        print(json.dumps(child(args.child[0], Path(args.child[1]), args.peak)))
        return
    print(
        "| file | verdict | clusters env/sys file -> ordered | lifetime env/sys file -> ordered "
        "| work env/sys file -> ordered | peak file -> ordered | fixpoint s file | ordered | auto "
        "| ordered / file | auto / file |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name in args.files:
        path = Path(name) if Path(name).exists() else SHARED / name
        runs: dict[str, list[dict[str, Any]]] = {c: [] for c in CONFIGURATIONS}
        for r in range(args.runs):
            turn = r % len(CONFIGURATIONS)  # each configuration goes first in turn
            for configuration in CONFIGURATIONS[turn:] + CONFIGURATIONS[:turn]:
                runs[configuration].append(run(configuration, path, args.timeout))
        peaks = {c: {} if args.no_peak else run(c, path, args.timeout, peak=True) for c in CONFIGURATIONS}
        good = {c: [x for x in runs[c] if "fixpoint" in x] for c in CONFIGURATIONS}
        if not all(good.values()):
            print(
                f"| {path.stem} | {[x for c in CONFIGURATIONS for x in runs[c] if 'fixpoint' not in x][:1]} |"
            )
            continue
        verdicts = {x["verdict"] for c in CONFIGURATIONS for x in good[c]}
        median = {c: statistics.median(x["fixpoint"] for x in good[c]) for c in CONFIGURATIONS}

        print(row(path.stem, verdicts, good, peaks, median), flush=True)


def row(
    name: str,
    verdicts: set[str],
    good: dict[str, list[dict[str, Any]]],
    peaks: dict[str, dict[str, Any]],
    median: dict[str, float],
) -> str:
    """Return one table row: shapes from each configuration's first run, medians, paired ratios."""

    def paired(c: str) -> float:
        return statistics.median(
            o["fixpoint"] / f["fixpoint"] for f, o in zip(good["file"], good[c], strict=False)
        )

    def shape(c: str, key: str) -> str:
        return "/".join(map(str, good[c][0][key]))

    verdict = "/".join(sorted(verdicts)) if len(verdicts) == 1 else f"DISAGREE {sorted(verdicts)}"
    return (
        f"| {name} | {verdict} | {shape('file', 'clusters')} -> {shape('ordered', 'clusters')} "
        f"| {shape('file', 'lifetime')} -> {shape('ordered', 'lifetime')} (auto {shape('auto', 'lifetime')}) "
        f"| {shape('file', 'work')} -> {shape('ordered', 'work')} "
        f"| {peaks['file'].get('peak', '-')} -> {peaks['ordered'].get('peak', '-')} "
        f"| {median['file']:.3f} | {median['ordered']:.3f} | {median['auto']:.3f} "
        f"| {paired('ordered'):.2f} | {paired('auto'):.2f} |"
    )


if __name__ == "__main__":
    main()
