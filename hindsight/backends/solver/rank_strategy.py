"""A rank strategy: the GR(1) fixpoint's iterates themselves, written as the strategy (no moves built).

In: the `Encoding`, the realizable `Fixpoint` and the initial semantics. Out: a `SymbolicStrategy` of
kind "ranks" (backends/symbolic_json.py) with the roots `init` (env_init & sys_init inside Z), the
invariant Z and, for each system goal j, rank r and environment goal i, the iterate X[r][i] of the last
Z iteration (`x.j.r.i`). A controller chooses each move from them when it is asked
(backends/rank_step.py): reach goal j inside Z, else a lower rank, else stay in X[r][i] on a transition
that falsifies A_i. The independent checker (backends/verifier/ranks.py) checks the iterates against
the spec, so a file too large to build as moves (cinderella n7c1_33_by_10, basicEvasion) is still a
checked strategy, written as fast as the fixpoint: the export is the only work after it.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

from hindsight.backends.solver.encoding import Encoding, Function, encode_spec
from hindsight.backends.solver.fixpoint import Fixpoint, initially_winning, solve_game
from hindsight.backends.solver.limits import Watch
from hindsight.backends.solver.symbolic_strategy import export
from hindsight.backends.symbolic_json import SymbolicStrategy, rank_root
from hindsight.compiler import gr1


@dataclass(frozen=True, slots=True)
class RankStatistics:
    """What the export wrote: its seconds, the ranks per goal and the roots' shared node count."""

    seconds: float
    ranks: tuple[int, ...]
    nodes: int


def rank_roots(encoding: Encoding, fixpoint: Fixpoint) -> dict[str, Function]:
    """Return the roots as BDDs: `init` (every allowed initial state inside Z: robotics semantics needs
    all of them in Z, standard one per input; the checker asks that), `invariant` Z, and `x.j.r.i`."""
    z = fixpoint.z
    roots = {"init": encoding.env_init & encoding.sys_init & z, "invariant": z}
    for j, iterates in enumerate(fixpoint.goals):
        for r, rank in enumerate(iterates.x):
            for i, x in enumerate(rank):
                roots[rank_root(j, r, i)] = x
    return roots


def export_ranks(
    encoding: Encoding, roots: dict[str, Function], semantics: gr1.Initial, goals: tuple[str, ...]
) -> SymbolicStrategy:
    """Return the roots' DAG as a rank strategy, in the manager's order (the fixpoint's, as 0110)."""
    encoding.bdd.configure(reordering=False)  # the export reads the levels: no sifting may move them
    found = export(encoding.bdd, encoding.inputs, encoding.outputs, (), goals, semantics, roots)
    return replace(found, kind="ranks")


def rank_strategy(
    encoding: Encoding, fixpoint: Fixpoint, semantics: gr1.Initial, goals: tuple[str, ...]
) -> SymbolicStrategy:
    """Return the fixpoint's iterates as a rank strategy."""
    return export_ranks(encoding, rank_roots(encoding, fixpoint), semantics, goals)


def solve_ranks_watched(
    spec: gr1.Spec, watch: Watch, *, reorder: bool = True, static_order: bool = True
) -> tuple[SymbolicStrategy | None, RankStatistics]:
    """Solve under a `Watch` (supervised.watched); return the rank strategy, None when unrealizable."""
    from hindsight.backends.solver import describe_goals

    encoding = encode_spec(spec, reorder=reorder, static_order=static_order, watch=watch)
    outcome = solve_game(encoding, watch=watch)
    if not isinstance(outcome, Fixpoint) or not initially_winning(encoding, outcome.z, spec.initial):
        return None, RankStatistics(0.0, (), 0)
    started = time.perf_counter()
    strategy = rank_strategy(encoding, outcome, spec.initial, describe_goals(spec))
    ranks = tuple(len(iterates.x) for iterates in outcome.goals)
    return strategy, RankStatistics(time.perf_counter() - started, ranks, len(strategy.nodes))
