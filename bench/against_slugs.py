"""Whole-process `hindsight synth FILE --only-realizability` against slugs on slugs' own slugsin files.

In: the shared bench directory (`../shared/bench/slugs/`: the files and a README whose table records
slugs' verdicts and times). Out: a Markdown table on stdout, one row per file: our verdict, our
whole-process CPU and wall seconds (medians of `--runs` runs), slugs' seconds, the ratio, and the
speed target for that row. When `slugs` is on PATH it runs too, alternating with ours (slugs, ours,
slugs, ...), and its measured median replaces the recorded time; otherwise the recorded time is used
(measured on another day: compare ratios, not absolute times). The ratio uses our CPU time, which
a shared machine's load disturbs least (a single-threaded process on an idle machine has wall = CPU).
`--ratio wall` takes the ratio on wall time instead.

    .venv/bin/python bench/against_slugs.py [--runs 3] [--timeout 600] [--max-slugs 300]
        [--ratio cpu|wall] [--synth-option OPTION ...] [FILE ...]
"""

from __future__ import annotations

import argparse
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared" / "bench" / "slugs"
HINDSIGHT = [sys.executable, "-m", "hindsight", "synth"]
# Python's bytecode cache is used, as on any installed copy: a shell that sets PYTHONDONTWRITEBYTECODE
# (ours does) makes every run compile Hindsight's sources again, 0.1 s of a 0.3 s start-up.
CHILD_ENVIRONMENT = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


@dataclass(frozen=True, slots=True)
class Recorded:
    name: str
    verdict: str  # realizable, unrealizable or unknown
    seconds: float  # for unknown: the time slugs ran without deciding
    inputs: int
    outputs: int


@dataclass(frozen=True, slots=True)
class Run:
    verdict: str  # realizable, unrealizable, stopped (a limit), error
    cpu: float
    wall: float
    message: str = ""


def recorded_times(readme: Path) -> list[Recorded]:
    """Read the table of slugs' verdicts and times from the bench README."""
    rows = []
    pattern = re.compile(r"^\| (\S+\.slugsin) \| (\d+) \| (\d+) \| (\w+) \| >? ?([\d.]+) \|")
    for line in readme.read_text(encoding="utf-8").splitlines():
        match = pattern.match(line)
        if match:
            name, inputs, outputs, verdict, seconds = match.groups()
            rows.append(Recorded(name, verdict, float(seconds), int(inputs), int(outputs)))
    return rows


def run_once(command: list[str], timeout: float) -> Run:
    """Run a command; return its verdict (from stdout, or slugs' RESULT line), CPU and wall seconds."""
    started = time.perf_counter()
    process = subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT, env=CHILD_ENVIRONMENT
    )
    try:
        out, err = process.communicate(timeout=timeout + 30)
    except subprocess.TimeoutExpired:
        process.kill()
        out, err = process.communicate()
    wall = time.perf_counter() - started
    cpu = _children_cpu_since_last()  # communicate() reaped it
    text = out.decode() + err.decode()
    if "is realizable" in text or out.decode().strip() == "realizable":
        verdict = "realizable"
    elif "is unrealizable" in text or out.decode().strip() == "unrealizable":
        verdict = "unrealizable"
    elif process.returncode == 4:
        verdict = "stopped"
    else:
        verdict = "error"
    last = err.decode().strip().splitlines()[-1:] if err else []
    return Run(verdict, cpu, wall, last[0] if last and verdict in ("stopped", "error") else "")


_CHILDREN_CPU = [0.0]


def _children_cpu_since_last() -> float:
    """Return the CPU seconds (user + system) of the children reaped since the last call."""
    import resource

    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    total = usage.ru_utime + usage.ru_stime
    delta, _CHILDREN_CPU[0] = total - _CHILDREN_CPU[0], total
    return delta


def target(slugs: float, ours: float) -> str:
    """Return the speed target for a row and whether it is met."""
    if slugs > 0.5:
        return "ok (<= 1.0x)" if ours <= slugs else "MISS (> 1.0x)"
    if slugs >= 0.1:
        return "ok (<= 1.5x)" if ours <= 1.5 * slugs else "MISS (> 1.5x)"
    return "ok (<= 0.2 s)" if ours <= 0.2 else "MISS (> 0.2 s)"


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("files", nargs="*", help="file names from the README's table (default: all)")
    parser.add_argument("--dir", type=Path, default=SHARED, help=f"the bench directory (default {SHARED})")
    parser.add_argument("--runs", type=int, default=3, help="runs per file, medians reported (default 3)")
    parser.add_argument("--timeout", type=float, default=600, help="seconds per run (synth --timeout)")
    parser.add_argument("--max-slugs", type=float, default=math.inf, help="skip files slugs needs longer for")
    parser.add_argument(
        "--synth-option",
        action="append",
        default=[],
        metavar="OPTION",
        help="pass OPTION to `hindsight synth` (repeatable), e.g. --synth-option=--declared-order",
    )
    parser.add_argument(
        "--ratio",
        choices=("cpu", "wall"),
        default="cpu",
        help="our time in the ratio: CPU seconds (default) or wall seconds",
    )
    args = parser.parse_args()
    rows = [r for r in recorded_times(args.dir / "README.md") if not args.files or r.name in args.files]
    slugs_binary = shutil.which("slugs")
    print(f"slugs: {'measured (' + slugs_binary + ')' if slugs_binary else 'times recorded in README.md'}")
    print("| file | slugs verdict | ours | ours CPU s | ours wall s | slugs s | ours / slugs | target |")
    print("|---|---|---|---|---|---|---|---|")
    over_half: list[float] = []
    for row in rows:
        if row.seconds > args.max_slugs:
            continue
        path = str(args.dir / row.name)
        ours: list[Run] = []
        theirs: list[Run] = []
        _children_cpu_since_last()
        for _ in range(args.runs):
            if slugs_binary:
                theirs.append(run_once([slugs_binary, path], args.timeout))
            ours.append(
                run_once(
                    [
                        *HINDSIGHT,
                        path,
                        "--only-realizability",
                        "--timeout",
                        str(args.timeout),
                        *args.synth_option,
                    ],
                    args.timeout,
                )
            )
            if ours[-1].verdict in ("stopped", "error"):
                break
        cpu = statistics.median(r.cpu for r in ours)
        wall = statistics.median(r.wall for r in ours)
        ratio_time = wall if args.ratio == "wall" else cpu
        slugs_seconds = statistics.median(r.wall for r in theirs) if theirs else row.seconds
        verdicts = {r.verdict for r in ours}
        verdict = verdicts.pop() if len(verdicts) == 1 else "/".join(sorted(verdicts))
        if verdict in ("stopped", "error"):
            verdict += f": {ours[-1].message}"
        if row.verdict == "unknown":
            ratio, goal = f"< {ratio_time / slugs_seconds:.3f}", "decide in < 600 s"
            goal = (
                "ok" if verdict in ("realizable", "unrealizable") and cpu < 600 else "MISS"
            ) + f" ({goal})"
            slugs_text = f"> {slugs_seconds:g}"
        elif verdict not in ("realizable", "unrealizable"):
            ratio, goal, slugs_text = "-", "MISS (not decided)", f"{slugs_seconds:g}"
        else:
            if verdict != row.verdict:
                verdict += " (DISAGREES)"
            ratio, goal, slugs_text = (
                f"{ratio_time / slugs_seconds:.2f}",
                target(slugs_seconds, ratio_time),
                f"{slugs_seconds:g}",
            )
            if slugs_seconds > 0.5:
                over_half.append(ratio_time / slugs_seconds)
        print(
            f"| {row.name.removesuffix('.slugsin')} | {row.verdict} | {verdict} | {cpu:.3f} | {wall:.3f} "
            f"| {slugs_text} | {ratio} | {goal} |",
            flush=True,
        )
    if over_half:
        mean = math.exp(sum(math.log(r) for r in over_half) / len(over_half))
        verdict = "ok" if mean <= 0.25 else "MISS"
        print(
            f"\ngeometric mean of ours / slugs on the {len(over_half)} files slugs needs > 0.5 s for: "
            f"{mean:.3f} (target <= 0.25: {verdict})"
        )


if __name__ == "__main__":
    main()
