"""Measure one variable-order and reordering variant of the solver on one case, in this process.

The tables of bench/results/variable-order.md were made with this script: one fresh
process per run, a JSON line per run (verdict, CPU seconds of the solve, Z iterations, cpre calls, live
nodes, CUDD's count and milliseconds of reorderings). It patches the encoding's initial order and
`capi.enable_reordering` for the run; the solver itself is unchanged.

    .venv/bin/python bench/order_variants.py CASE [--order support|declared] [--groups GROUPS]
                                             [--first NODES | --first xFACTOR]

CASE is a path to a .slugsin file or `grid:N:K` (bench/grid.py, standard semantics). GROUPS: `none`
(plain sifting), `primes` (x and x' one CUDD group each: the default with the support order), `bits`
(one group per slugsin bit-vector `name@...` with its primed copies, free inside), `bitsfixed` (the same,
MTR_FIXED inside). `--first xF` starts reordering at F times the live nodes after the encoding (at least
CUDD's 4,004).
"""

from __future__ import annotations

import argparse
import ctypes
import json
import resource
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
MTR_DEFAULT, MTR_FIXED = 0, 4


def _cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def _blocks(names: list[str]) -> list[list[str]]:
    """Group consecutive bits of one slugsin bit-vector (`name@0.min.max`, `name@1`, ...)."""
    blocks: list[list[str]] = []
    for name in names:
        if blocks and "@" in name and blocks[-1][0].split("@")[0] == name.split("@")[0]:
            blocks[-1].append(name)
        else:
            blocks.append([name])
    return blocks


def main(argv: list[str] | None = None) -> int:
    formatter = argparse.RawDescriptionHelpFormatter
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=formatter)
    parser.add_argument("case")
    parser.add_argument("--order", choices=("support", "declared"), default="support")
    parser.add_argument("--groups", choices=("none", "primes", "bits", "bitsfixed"), default="primes")
    parser.add_argument("--first", default="4004", help="live nodes, or xFACTOR of the encoding's")
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    from bench.grid import grid_spec
    from hindsight.backends.slugsin import read_slugsin
    from hindsight.backends.solver import capi, encoding, solve

    if args.case.startswith("grid:"):
        _, n, k = args.case.split(":")
        spec = grid_spec(int(n), int(k), "standard")
    else:
        spec = read_slugsin(Path(args.case).read_text(), args.case)
    lib = capi._cudd()
    if lib is None:
        parser.error("needs dd.cudd with the layout capi.py checks")
    lib.Cudd_MakeTreeNode.restype = ctypes.c_void_p
    lib.Cudd_MakeTreeNode.argtypes = [ctypes.c_void_p, ctypes.c_uint, ctypes.c_uint, ctypes.c_uint]
    lib.Cudd_ReadReorderings.restype = ctypes.c_uint
    lib.Cudd_ReadReorderings.argtypes = [ctypes.c_void_p]
    lib.Cudd_ReadReorderingTime.restype = ctypes.c_long
    lib.Cudd_ReadReorderingTime.argtypes = [ctypes.c_void_p]
    managers: list[int] = []
    real_encode = encoding.encode_spec

    def encode(spec: Any, **options: Any) -> Any:
        # the solver's own x/x' groups only when asked; the other groups are made below
        options["static_order"] = args.order == "support"
        options["group_primes"] = args.groups == "primes"
        return real_encode(spec, **options)

    def enable(bdd: Any) -> None:
        manager = capi._manager(bdd)
        assert manager is not None
        managers.append(manager)
        bdd.configure(reordering=True)
        if args.groups in ("bits", "bitsfixed"):
            names = [name for name in sorted(bdd.vars, key=bdd.level_of_var) if not name.endswith("'")]
            for block in _blocks(names):
                if len(block) > 1:
                    flag = MTR_FIXED if args.groups == "bitsfixed" else MTR_DEFAULT
                    lib.Cudd_MakeTreeNode(manager, bdd._index_of_var[block[0]], 2 * len(block), flag)
        lib.Cudd_AutodynEnable(manager, capi.CUDD_REORDER_SIFT)
        first = args.first
        nodes = int(float(first[1:]) * len(bdd)) if first.startswith("x") else int(first)
        lib.Cudd_SetNextReordering(manager, max(nodes, capi.FIRST_REORDERING))

    import hindsight.backends.solver as solver_package

    solver_package.encode_spec = encode  # type: ignore[attr-defined]
    capi.enable_reordering = enable
    started = _cpu()
    result = solve(spec, strategy=False)
    seconds = _cpu() - started
    statistics = result.statistics
    manager = managers[0] if managers else None
    record = {
        "case": Path(args.case).stem,
        "order": args.order,
        "groups": args.groups,
        "first": args.first,
        "verdict": type(result).__name__.lower(),
        "cpu_s": round(seconds, 3),
        "z_iterations": statistics.z_iterations,
        "cpre_calls": statistics.cpre_calls,
        "nodes": statistics.bdd_nodes,
        "reorderings": lib.Cudd_ReadReorderings(manager) if manager else 0,
        "reordering_ms": lib.Cudd_ReadReorderingTime(manager) if manager else 0,
    }
    print(json.dumps(record))
    return 0


if __name__ == "__main__":
    sys.exit(main())
