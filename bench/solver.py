"""Benchmark the GR(1) solver against omega on grid games and slugs' example files.

For each case, each measurement runs in its own subprocess: our solver deciding realizability only,
ours with the explicit strategy, and omega (`omega.games.gr1` on the same BDDs, realizability only).
Times are the child's CPU seconds for the solve (Python start-up, imports and reading the case excluded);
memory is the child's peak resident set (ru_maxrss). The share of time inside CUDD comes from `perf`
sampling the realizability run, when `perf` is installed. Prints a table; see docs/solver.md.

    .venv/bin/python bench/solver.py [--sizes 4,8,12,16,20,24,28] [--goals 4] [--timeout 300] [--no-omega]
                                     [--no-slugs] [--no-strategy] [--no-reorder]
    .venv/bin/python bench/solver.py --against-slugs [bench/against_slugs.py's options]
    .venv/bin/python bench/solver.py --scaling [bench/scaling.py's options]

`--against-slugs` compares whole processes with slugs instead, on every file of ../shared/bench/slugs/
(slugs itself when it is on PATH, alternating; else the times its README records): bench/against_slugs.py.
`--scaling` runs each family of those files at growing sizes until a time limit and plots time against
size, ours and slugs' (`make bench-scaling`): bench/scaling.py.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
SLUGS = ROOT / "bench" / "slugs"
SLUGS_FILES = (
    "firefighting.slugsin",
    "unrealizable1.slugsin",
    "two_customer_waiter.slugsin",
    "cinderella_stepmother_n5c2_6_by_4.slugsin",
    "factory_assembly_5x4_1_0errors.slugsin",
    "cinderella_stepmother_n6c2_14_by_6.slugsin",
)


# ---------------------------------------------------------------- one measurement (child process)


def load_case(case: str) -> Any:
    """Return the gr1.Spec a case names: `grid:N:K` or `slugs:FILE`."""
    sys.path.insert(0, str(ROOT))
    kind, _, rest = case.partition(":")
    if kind == "grid":
        from bench.grid import grid_spec

        n, goals = rest.split(":")
        return grid_spec(int(n), int(goals), "standard")
    from hindsight.backends.slugsin import read_slugsin

    path = SLUGS / rest
    return read_slugsin(path.read_text(), str(path))


@contextmanager
def perf_window() -> Iterator[None]:
    """Turn perf sampling on for the block when the parent runs us under `perf record --control`."""
    control = os.environ.get("HINDSIGHT_PERF_CONTROL")
    if control is None:
        yield
        return
    ctl, ack = control.split(",")

    def say(command: str) -> None:
        with open(ctl, "w") as out:
            out.write(command + "\n")
        with open(ack) as answer:
            answer.readline()

    say("enable")
    try:
        yield
    finally:
        say("disable")


def measure(tool: str, mode: str, case: str) -> dict[str, Any]:
    """Solve one case with one tool in this process; return the verdict, CPU seconds and details."""
    spec = load_case(case)
    if tool == "ours":
        from hindsight.backends.solver import Realizable, solve

        started, wall = time.process_time(), time.perf_counter()
        with perf_window():
            result = solve(spec, strategy=mode == "strategy", reorder=mode != "no-reorder")
        seconds, wall = time.process_time() - started, time.perf_counter() - wall
        automaton = result.automaton if isinstance(result, Realizable) else None
        return {
            "verdict": "realizable" if isinstance(result, Realizable) else "unrealizable",
            "seconds": seconds,
            "wall": wall,
            "states": len(automaton.states) if automaton is not None else None,
            "cpre": result.statistics.cpre_calls,
        }
    # imported before the clock starts, as ours
    import omega.games.gr1
    import omega.symbolic.temporal  # noqa: F401

    started, wall = time.process_time(), time.perf_counter()
    realizable = solve_with_omega(spec)
    seconds, wall = time.process_time() - started, time.perf_counter() - wall
    if realizable is None:
        return {"verdict": None}
    return {"verdict": "realizable" if realizable else "unrealizable", "seconds": seconds, "wall": wall}


def solve_with_omega(spec: Any) -> bool | None:
    """Decide the spec with omega's GR(1) solver on BDDs from our translator; None when omega can't."""
    import contextlib
    import io

    from omega.games import gr1 as omega_gr1
    from omega.symbolic import temporal

    from hindsight.backends.solver.encoding import primed, translate
    from hindsight.compiler import gr1

    if any(any(primed for _, primed in gr1.atoms(c.formula)) for c in spec.env_liveness + spec.sys_liveness):
        return None  # omega's goals are state predicates
    aut = temporal.Automaton()
    aut.declare_variables(**{v.name: "bool" for v in spec.variables})
    aut.varlist = {"env": list(spec.inputs), "sys": list(spec.outputs)}
    aut.prime_varlists()
    bdd = aut.bdd
    order = [name for v in spec.variables for name in (v.name, primed(v.name))]
    bdd.reorder({name: level for level, name in enumerate(order)})  # the same start order as ours
    memo: dict[tuple[int, bool], Any] = {}

    def conjoin(part: Any) -> Any:
        result = bdd.true
        for conjunct in part:
            result &= translate(bdd, conjunct.formula, memo)
        return result

    env_init, sys_init = conjoin(spec.env_init), conjoin(spec.sys_init)
    if spec.initial == "robotics":
        aut.init["env"], aut.init["sys"], aut.qinit = env_init & sys_init, bdd.true, r"\A \A"
    else:
        aut.init["env"], aut.init["sys"], aut.qinit = env_init, sys_init, r"\A \E"
    aut.action["env"], aut.action["sys"] = conjoin(spec.env_safety), conjoin(spec.sys_safety)
    assumptions = [translate(bdd, c.formula, memo) for c in spec.env_liveness] or [bdd.true]
    aut.win["<>[]"] = [~a for a in assumptions]
    aut.win["[]<>"] = [translate(bdd, c.formula, memo) for c in spec.sys_liveness] or [bdd.true]
    aut.moore, aut.plus_one = False, False  # Mealy, environment first, as ours
    z, _, _ = omega_gr1.solve_streett_game(aut)
    with contextlib.redirect_stdout(io.StringIO()):  # omega prints why the initial condition fails
        return bool(omega_gr1.is_realizable(z, aut))


# ---------------------------------------------------------------- the table (parent process)


def run_child(tool: str, mode: str, case: str, timeout: float, perf: bool = False) -> dict[str, Any]:
    """Run one measurement in a fresh interpreter; add its peak memory or a timeout marker."""
    command = [sys.executable, str(Path(__file__).resolve()), "--child", tool, mode, case]
    environment = dict(os.environ)
    with tempfile.TemporaryDirectory() as scratch:
        if perf:
            ctl, ack, data = (str(Path(scratch) / name) for name in ("ctl", "ack", "perf.data"))
            os.mkfifo(ctl)
            os.mkfifo(ack)
            environment["HINDSIGHT_PERF_CONTROL"] = f"{ctl},{ack}"
            command = ["perf", "record", "-q", "-e", "cpu-clock", "-F", "2000", "-D", "-1",
                       f"--control=fifo:{ctl},{ack}", "-o", data, "--", *command]  # fmt: skip
        process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=environment)
        try:
            out, err = process.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            process.kill()
            process.communicate()
            return {"timeout": True}
        if process.returncode != 0:
            return {"error": err.decode()[-400:]}
        result: dict[str, Any] = json.loads(out.decode().strip().splitlines()[-1])
        if perf:
            result["cudd_share"] = cudd_share(data)
        return result


def cudd_share(data: str) -> float | None:
    """Return the fraction of perf samples inside dd.cudd's shared object (CUDD and its Cython glue)."""
    report = subprocess.run(
        ["perf", "report", "-i", data, "--sort", "dso", "--stdio", "-q"], capture_output=True, text=True
    )
    for line in report.stdout.splitlines():
        words = line.split()
        if len(words) == 2 and words[1].startswith("cudd."):
            return float(words[0].rstrip("%")) / 100
    return None


def child_main(tool: str, mode: str, case: str) -> None:
    result = measure(tool, mode, case)
    result["maxrss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(json.dumps(result))


def seconds(result: dict[str, Any], timeout: float) -> str:
    if result.get("timeout"):
        return f">{timeout:.0f}"
    if "error" in result:
        return "error"
    if result.get("verdict") is None or "seconds" not in result:
        return "-"
    return f"{result['seconds']:.3f}"


def main() -> None:
    if sys.argv[1:2] == ["--against-slugs"]:
        sys.path.insert(0, str(ROOT))
        from bench import against_slugs

        sys.argv[1:2] = []
        against_slugs.main()
        return
    if sys.argv[1:2] == ["--scaling"]:
        sys.path.insert(0, str(ROOT))
        from bench import scaling

        sys.argv[1:2] = []
        scaling.main()
        return
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--child", nargs=3, metavar=("TOOL", "MODE", "CASE"), help=argparse.SUPPRESS)
    parser.add_argument("--sizes", default="4,8,12,16,20,24,28", help="grid sides (default: 4 to 28 by 4)")
    parser.add_argument("--goals", type=int, default=4, help="corners the robot visits (1-4, default 4)")
    parser.add_argument("--timeout", type=float, default=300, help="seconds per run (default 300)")
    parser.add_argument("--no-omega", action="store_true", help="skip omega")
    parser.add_argument("--no-slugs", action="store_true", help="skip slugs' example files")
    parser.add_argument("--no-strategy", action="store_true", help="skip strategy extraction runs")
    parser.add_argument("--no-reorder", action="store_true", help="also time ours with reordering off")
    args = parser.parse_args()
    if args.child:
        child_main(*args.child)
        return
    cases = [f"grid:{n}:{args.goals}" for n in args.sizes.split(",") if n]
    if not args.no_slugs:
        cases += [f"slugs:{name}" for name in SLUGS_FILES]
    has_perf = shutil.which("perf") is not None
    header = (
        f"{'case':44} {'verdict':12} {'ours s':>8} {'strategy s':>10} {'states':>7} {'omega s':>8} "
        f"{'omega/ours':>10} {'ours MB':>8} {'omega MB':>8} {'in CUDD':>7}"
        + (f" {'no reorder s':>12}" if args.no_reorder else "")
    )
    print(header)
    print("-" * len(header))
    for case in cases:
        ours = run_child("ours", "realizability", case, args.timeout)
        strategy = {} if args.no_strategy else run_child("ours", "strategy", case, args.timeout)
        omega = {} if args.no_omega else run_child("omega", "realizability", case, args.timeout)
        profiled = run_child("ours", "realizability", case, args.timeout, perf=True) if has_perf else {}
        unordered = run_child("ours", "no-reorder", case, args.timeout) if args.no_reorder else {}
        ratio = "-"
        if omega.get("verdict") is not None and "seconds" in omega and "seconds" in ours:
            if omega["verdict"] != ours["verdict"]:
                ratio = "DISAGREE"
            else:
                ratio = f"{omega['seconds'] / max(ours['seconds'], 1e-6):.1f}x"
        elif omega.get("timeout") and "seconds" in ours:
            ratio = f">{args.timeout / max(ours['seconds'], 1e-6):.0f}x"
        share = profiled.get("cudd_share")
        name = case.replace("slugs:", "").replace(".slugsin", "").replace("grid:", "grid ")
        print(
            f"{name:44} {ours.get('verdict', '?'):12} {seconds(ours, args.timeout):>8} "
            f"{seconds(strategy, args.timeout) if strategy else '-':>10} {strategy.get('states') or '-':>7} "
            f"{seconds(omega, args.timeout) if omega else '-':>8} {ratio:>10} "
            f"{ours.get('maxrss_mb', 0):>8.0f} {omega.get('maxrss_mb', 0) or 0:>8.0f} "
            f"{f'{share:.0%}' if share is not None else '-':>7}"
            + (f" {seconds(unordered, args.timeout):>12}" if args.no_reorder else ""),
            flush=True,
        )


if __name__ == "__main__":
    main()
