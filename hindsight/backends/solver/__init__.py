"""Hindsight's GR(1) solver on BDDs (dd.cudd): `solve(spec) -> Realizable | Unrealizable`, never raising.

In: a `compiler.gr1.Spec` (inputs are the sensors, outputs everything else; turn order Mealy, environment
first; initial semantics from `spec.initial`). Out: the verdict with statistics and, unless only
realizability was asked, the explicit strategy automaton. Modules: `encoding` (spec -> BDDs), `fixpoint`
(Z, Y, X, cpre), `strategy` (iterates -> automaton), `limits` (timeout, memory bound, state budget,
progress).
With `limits`, a solve that passes one raises `LimitExceeded` (which limit, and how far it got)
instead of returning; `progress` is called with a `Progress` snapshot at every cpre call and every
256 strategy states.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, assert_never

from hindsight.backends.solver import capi
from hindsight.backends.solver.encoding import Function, encode_spec
from hindsight.backends.solver.fixpoint import Fixpoint, initially_winning, solve_game
from hindsight.backends.solver.limits import LimitExceeded, Limits, Progress, ProgressCallback, Watch
from hindsight.backends.solver.supervised import watched
from hindsight.compiler import gr1

if TYPE_CHECKING:  # the automaton classes load with the strategy, not at start-up
    from hindsight.backends.automaton import Automaton


@dataclass(frozen=True, slots=True)
class SolveStatistics:
    """What a solve did and how long each phase took."""

    variables: int
    z_iterations: int
    cpre_calls: int
    encode_seconds: float
    fixpoint_seconds: float
    strategy_seconds: float
    bdd_nodes: int  # nodes in the manager's unique table at the end (CUDD's live count)


@dataclass(frozen=True, slots=True)
class Realizable:
    """The verdict for a realizable spec, with the strategy when one was asked."""

    automaton: Automaton | None  # None when only realizability was asked
    statistics: SolveStatistics


@dataclass(frozen=True, slots=True)
class Unrealizable:
    """The verdict for an unrealizable spec, and which initial condition fails."""

    reason: str
    statistics: SolveStatistics


Result = Realizable | Unrealizable


def solve(
    spec: gr1.Spec,
    *,
    strategy: bool = True,
    reorder: bool = True,
    static_order: bool = True,
    recycle: bool = True,
    early_exit: bool | None = None,
    ordered_conjuncts: bool | None = None,
    limits: Limits | None = None,
    progress: ProgressCallback | None = None,
) -> Result:
    """Decide realizability of a spec and, with `strategy`, extract an explicit strategy.

    Raises `LimitExceeded` (and only that) when `limits` stop the solve; `progress` sees each step.
    """
    return watched(
        limits,
        progress,
        lambda watch: _solve(
            spec,
            watch,
            strategy=strategy,
            reorder=reorder,
            static_order=static_order,
            recycle=recycle,
            early_exit=early_exit,
            ordered_conjuncts=ordered_conjuncts,
        ),
    )


def _solve(
    spec: gr1.Spec,
    watch: Watch,
    *,
    strategy: bool,
    reorder: bool,
    static_order: bool,
    recycle: bool,
    early_exit: bool | None,
    ordered_conjuncts: bool | None,
) -> Result:
    started = time.perf_counter()
    encoding = encode_spec(
        spec, reorder=reorder, static_order=static_order, ordered_conjuncts=ordered_conjuncts, watch=watch
    )
    encoded = time.perf_counter()
    if early_exit is None:
        early_exit = not strategy
    semantics = spec.initial

    def lost(z: Function) -> bool:
        return not initially_winning(encoding, z, semantics)

    outcome = solve_game(encoding, lost=lost if early_exit else None, recycle=recycle, watch=watch)
    solved = time.perf_counter()
    winning = isinstance(outcome, Fixpoint) and initially_winning(encoding, outcome.z, semantics)
    automaton = None
    if winning and strategy:
        from hindsight.backends.solver.strategy import (
            extract_strategy,  # only when a strategy is asked (start-up)
        )

        assert isinstance(outcome, Fixpoint)
        region_bits = spec.regions.bits if spec.regions is not None else ()
        automaton = extract_strategy(
            encoding, outcome, semantics, describe_goals(spec), region_bits, watch=watch
        )
    finished = time.perf_counter()
    statistics = SolveStatistics(
        variables=len(spec.variables),
        z_iterations=outcome.statistics.z_iterations,
        cpre_calls=outcome.statistics.cpre_calls,
        encode_seconds=encoded - started,
        fixpoint_seconds=solved - encoded,
        strategy_seconds=finished - solved,
        bdd_nodes=capi.live_nodes(encoding.bdd),
    )
    if winning:
        return Realizable(automaton, statistics)
    match semantics:
        case "robotics":
            reason = "some initial state (env_init & sys_init) is not winning for the system"
        case "standard":
            reason = "for some initial input allowed by env_init, no sys_init choice is winning"
        case _:
            assert_never(semantics)
    return Unrealizable(reason, statistics)


# Longer formulas are named by their part and position rather than printed in full.
GOAL_TEXT_LIMIT = 120


def describe_goals(spec: gr1.Spec) -> tuple[str, ...]:
    """Return each system goal's sentence text, or its formula when it has no sentence."""
    if not spec.sys_liveness:
        return ("true",)
    texts = []
    for j, conjunct in enumerate(spec.sys_liveness):
        sentence = conjunct.provenance.sentence
        if sentence is not None and sentence < len(spec.sentences):
            texts.append(spec.sentences[sentence].text)
        elif _tree_size(conjunct.formula) <= GOAL_TEXT_LIMIT:
            texts.append(gr1.show(conjunct.formula))
        else:
            texts.append(f"system liveness {j}")
    return tuple(texts)


def _tree_size(formula: gr1.Formula) -> int:
    """Return the size of a formula printed as a tree, without printing it (DAGs can be exponential)."""
    sizes: dict[int, int] = {}
    stack: list[tuple[gr1.Formula, bool]] = [(formula, False)]
    while stack:
        node, expanded = stack.pop()
        if id(node) in sizes:
            continue
        children = gr1.children(node)
        if not expanded and children:
            stack.append((node, True))
            stack.extend((child, False) for child in children)
            continue
        sizes[id(node)] = 1 + sum(sizes[id(child)] for child in children)
    return sizes[id(formula)]


__all__ = [
    "LimitExceeded",
    "Limits",
    "Progress",
    "ProgressCallback",
    "Realizable",
    "Result",
    "SolveStatistics",
    "Unrealizable",
    "describe_goals",
    "solve",
]
