"""Extract a symbolic strategy (BDDs, as slugs' `--symbolicStrategy`) from the GR(1) fixpoint's iterates.

In: the `Encoding`, the realizable `Fixpoint` and the initial semantics. Out: a `SymbolicStrategy`
(backends/symbolic_json.py: pure data, a BDD DAG over the variables, each followed by its next copy,
and a goal counter in fresh bits) with three roots: `init` (the initial states, goal 0), `invariant`
(Z, at every goal) and `strategy` (over current state, goal counter and next state and counter: one
move per invariant state and admissible next input). The moves have the priorities of strategy.py,
computed for every state at once: reach goal j inside Z; else move into the lowest Y rank below the
state's own that some move reaches; else stay in the X of the first assumption i whose X holds the
state, on a transition falsifying A_i. Ties: keep every output, then the region bits, then 0 per
output bit in order (`least`: strategy.prefer_zero by projections). The goal counter then advances
as in the explicit automaton: past j and every following goal that holds on the same transition.
So the explicit automaton is this relation's reachable part (tests/test_symbolic_strategy.py).
docs/automaton.md ("Symbolic strategies") documents the file; docs/solver.md the measurements.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import assert_never

from hindsight.backends.solver.encoding import BDD, Encoding, Function, encode_spec, primed
from hindsight.backends.solver.fixpoint import Fixpoint, initially_winning, solve_game
from hindsight.backends.solver.limits import Limits, ProgressCallback, Watch
from hindsight.backends.solver.strategy import prefer, prefer_zero
from hindsight.backends.solver.supervised import watched
from hindsight.backends.symbolic_json import FALSE_NODE, TRUE_NODE, SymbolicStrategy
from hindsight.compiler import gr1

GOAL_BIT = "@goal"  # the goal counter's bits are @goal0, @goal1, ... (@ is in no spec variable's name)


@dataclass(frozen=True, slots=True)
class SymbolicStatistics:
    """What the extraction built: its seconds and the roots' node counts (CUDD's, complemented edges)."""

    seconds: float
    strategy_nodes: int
    invariant_nodes: int
    init_nodes: int


def goal_bits(count: int, taken: Sequence[str] = ()) -> tuple[str, ...]:
    """Return the names of the bits that count `count` goals (most significant first; none for one goal)."""
    width = (count - 1).bit_length()
    prefix = GOAL_BIT
    while any(name.startswith(prefix) for name in taken):
        prefix = "@" + prefix
    return tuple(f"{prefix}{k}" for k in range(width))


def goal_cube(bdd: BDD, bits: Sequence[str], j: int) -> Function:
    """Return the cube `counter == j` over `bits` (most significant first)."""
    width = len(bits)
    return bdd.cube({name: bool(j >> (width - 1 - k) & 1) for k, name in enumerate(bits)})


def _goal_names(encoding: Encoding) -> tuple[str, ...]:
    return goal_bits(len(encoding.sys_liveness), encoding.variables)


def symbolic_roots(
    encoding: Encoding, fixpoint: Fixpoint, semantics: gr1.Initial, region_bits: tuple[str, ...] = ()
) -> dict[str, Function]:
    """Return the roots `init`, `invariant` and `strategy` as BDDs (declaring the goal bits)."""
    bdd = encoding.bdd
    # reordering off, the fixpoint's order kept: it is a function of the spec (its siftings depend only
    # on the spec and the solver's operations), so the file is the same on every run and hash seed;
    # shuffling back to the declaration order first blew factory 7x5_2_10errors up, and sifting while
    # the relation is built took cinderella 14x6 from seconds to minutes (decision 0110)
    bdd.configure(reordering=False)
    n = len(encoding.sys_liveness)
    bits = _goal_names(encoding)
    for name in bits:
        bdd.declare(name, primed(name))
    next_bits = tuple(primed(name) for name in bits)
    counter = [goal_cube(bdd, bits, j) for j in range(n)]
    next_counter = [goal_cube(bdd, next_bits, j) for j in range(n)]
    z = fixpoint.z
    z_next = encoding.prime(z)
    # the system's safety alone: Z (over x, y) and env_safety (over x, y, x') restrict which (state,
    # next input) pairs are asked, not the moves of one pair, and every priority and tie-break below is
    # per pair, so the moves of winning states and admissible inputs are the same without them; the
    # file's invariant is Z, and the checker asks only admissible pairs. Conjoined, they made the
    # relation larger (cinderella 14x6: 183,729 nodes against 136,503) and on factory 7x5_2_0errors
    # blew up (Z & Z' & sys_safety past 15 million nodes, env_safety alone past 20 million)
    allowed = bdd.true
    for part in encoding.sys_safety.parts:
        allowed &= part
    choice = bdd.false
    for j in range(n):
        choice |= counter[j] & _choice(encoding, fixpoint, j, allowed, z_next)
    # ... but simplified with them as care sets (restrict agrees with choice on every pair inside the
    # care set, so on every pair that is asked): moving_obstacle 24x24_7glitches' strategy 311,443
    # nodes, a 35 MB file without it
    choice = _care(bdd, choice, (z, *encoding.env_safety.parts))
    choice = _tie_break(bdd, choice, encoding.outputs, region_bits)
    advance = bdd.false
    for j in range(n):
        advance |= counter[j] & _next_goal(encoding, j, z_next, next_counter)
    strategy = choice & advance
    valid = bdd.false
    for cube in counter:
        valid |= cube
    invariant = z & valid
    match semantics:
        case "robotics":
            init = encoding.env_init & encoding.sys_init
        case "standard":
            init = prefer_zero(bdd, encoding.env_init & encoding.sys_init & z, encoding.outputs)
        case _:
            assert_never(semantics)
    init &= counter[0]
    return {"init": init, "invariant": invariant, "strategy": strategy}


def _care(bdd: BDD, u: Function, cares: Sequence[Function]) -> Function:
    """Return u simplified (CUDD's restrict) with each care set in turn, where dd.cudd offers it."""
    try:
        from dd.cudd import restrict
    except ImportError:
        return u
    for care in cares:
        u = restrict(u, care)
    return u


def _choice(encoding: Encoding, fixpoint: Fixpoint, j: int, allowed: Function, z_next: Function) -> Function:
    """Return goal j's chosen moves (over x, y, x', y'), before the tie-break, by priority."""
    bdd = encoding.bdd
    outputs = encoding.primed_outputs
    iterates = fixpoint.goals[j]
    ys = iterates.y
    reach = allowed & encoding.sys_liveness[j] & z_next
    choice = reach
    covered = bdd.exist(outputs, reach)  # the (state, next input) pairs with a move so far
    # a lower rank, the lowest reachable first: moves into Y_r from states of a higher rank
    for r in range(len(ys) - 1):
        lower = allowed & ~ys[r] & encoding.prime(ys[r]) & ~covered
        if lower != bdd.false:
            choice |= lower
            covered |= bdd.exist(outputs, lower)
    # no progress: stay in the X of the first assumption whose X (at the state's rank) holds the state
    below = bdd.false
    for r, xs in enumerate(iterates.x):
        remaining = ys[r] & ~below
        below = ys[r]
        for i, x in enumerate(xs):
            first = remaining & x
            if first == bdd.false:
                continue
            remaining &= ~x
            stay = first & allowed & ~encoding.env_liveness[i] & encoding.prime(x) & ~covered
            choice |= stay
            if remaining == bdd.false:
                break
    return choice


def _tie_break(bdd: BDD, choice: Function, outputs: Sequence[str], region_bits: Sequence[str]) -> Function:
    """Keep every output where some chosen move does, then the region bits, then 0 per output bit."""
    next_outputs = [primed(name) for name in outputs]
    same = bdd.true
    for name in outputs:
        same &= bdd.var(name).equiv(bdd.var(primed(name)))
    u = prefer(bdd, choice, same, next_outputs)
    if region_bits:
        same_region = bdd.true
        for name in region_bits:
            same_region &= bdd.var(name).equiv(bdd.var(primed(name)))
        u = prefer(bdd, u, same_region, next_outputs)
    return least(bdd, u, next_outputs)


def least(bdd: BDD, u: Function, names: Sequence[str]) -> Function:
    """Return strategy.prefer_zero(bdd, u, names), the lexicographically least `names` (0 first) for each
    valuation of the other variables, by projections: P_k = exists names[k+1:]. u, from the last name
    up, one variable at a time; then D_k = P_k & D_(k-1) with names[k] set to 0 wherever that leaves a
    choice. Each step quantifies one variable, where prefer_zero quantifies all of them at every name:
    cinderella 14x6's strategy, 27 outputs, 3.3 s instead of 11.3 s (the same BDD)."""
    projections = [u]
    for name in reversed(names[1:]):
        projections.append(bdd.exist([name], projections[-1]))
    projections.reverse()  # projections[k] is over names[: k + 1] and the other variables
    chosen = bdd.true
    for name, projection in zip(names, projections, strict=True):
        p = projection & chosen
        zero = p & ~bdd.var(name)
        chosen = p if zero == bdd.false else p & (~bdd.var(name) | ~bdd.exist([name], zero))
    return chosen


def _next_goal(encoding: Encoding, j: int, z_next: Function, next_counter: Sequence[Function]) -> Function:
    """Return the next counter from goal j as a relation over (x, y, x', y', counter')."""
    n = len(encoding.sys_liveness)
    liveness = encoding.sys_liveness
    # reaching j advances past j and every following goal that holds too (a full wrap comes back to j)
    after = next_counter[j]
    for step in range(n - 1, 0, -1):
        k = (j + step) % n
        after = (~liveness[k] & next_counter[k]) | (liveness[k] & after)
    reached = liveness[j] & z_next
    return (reached & after) | (~reached & next_counter[j])


def export(
    bdd: BDD,
    inputs: tuple[str, ...],
    outputs: tuple[str, ...],
    bits: tuple[str, ...],
    goals: tuple[str, ...],
    semantics: gr1.Initial,
    roots: dict[str, Function],
) -> SymbolicStrategy:
    """Return the roots' DAG as data: no complemented edges, nodes numbered in a depth-first post-order
    from the roots in order (low before high), the terminals FALSE_NODE and TRUE_NODE first."""
    variables: list[str] = []
    for name in inputs + outputs + bits:
        variables += [name, primed(name)]
    position = {name: k for k, name in enumerate(variables)}
    levels = sorted(variables, key=bdd.level_of_var)
    order = tuple(position[name] for name in levels)
    var_at = {bdd.level_of_var(name): position[name] for name in variables}
    ids: dict[int, int] = {int(bdd.false): FALSE_NODE, int(bdd.true): TRUE_NODE}
    nodes: list[tuple[int, int, int]] = []
    root_ids: list[tuple[str, int]] = []
    for name, root in roots.items():
        stack: list[tuple[Function, bool]] = [(root, False)]
        while stack:
            u, expanded = stack.pop()
            key = int(u)
            if key in ids:
                continue
            low, high = u.low, u.high
            if u.negated:
                low, high = ~low, ~high
            if not expanded:
                stack.append((u, True))
                stack.append((high, False))
                stack.append((low, False))
                continue
            ids[key] = len(nodes) + 2
            nodes.append((var_at[u.level], ids[int(low)], ids[int(high)]))
        root_ids.append((name, ids[int(root)]))
    return SymbolicStrategy(
        semantics=semantics,
        inputs=inputs,
        outputs=outputs,
        goal_bits=bits,
        goals=goals,
        variables=tuple(variables),
        order=order,
        roots=tuple(root_ids),
        nodes=tuple(nodes),
    )


def solve_symbolic(
    spec: gr1.Spec,
    *,
    reorder: bool = True,
    static_order: bool = True,
    limits: Limits | None = None,
    progress: ProgressCallback | None = None,
) -> tuple[SymbolicStrategy | None, SymbolicStatistics]:
    """Solve a spec and return its symbolic strategy (None when unrealizable) with what it cost.

    Raises `LimitExceeded` (and only that) when `limits` stop the solve, as `backends.solver.solve`.
    """
    return watched(
        limits,
        progress,
        lambda watch: solve_symbolic_watched(spec, watch, reorder=reorder, static_order=static_order),
    )


def solve_symbolic_watched(
    spec: gr1.Spec, watch: Watch, *, reorder: bool = True, static_order: bool = True
) -> tuple[SymbolicStrategy | None, SymbolicStatistics]:
    """`solve_symbolic`'s work under a `Watch` the caller runs (supervised.watched), so that what the
    caller does next with the strategy (symbolic_synth: the check) stays under the same limits."""
    from hindsight.backends.solver import describe_goals

    encoding = encode_spec(spec, reorder=reorder, static_order=static_order, watch=watch)
    outcome = solve_game(encoding, watch=watch)
    if not isinstance(outcome, Fixpoint) or not initially_winning(encoding, outcome.z, spec.initial):
        return None, SymbolicStatistics(0.0, 0, 0, 0)
    started = time.perf_counter()
    region_bits = spec.regions.bits if spec.regions is not None else ()
    roots = symbolic_roots(encoding, outcome, spec.initial, region_bits)
    nodes = {name: u.dag_size for name, u in roots.items()}
    bits = _goal_names(encoding)
    strategy = export(
        encoding.bdd, encoding.inputs, encoding.outputs, bits, describe_goals(spec), spec.initial, roots
    )
    del roots
    statistics = SymbolicStatistics(
        time.perf_counter() - started, nodes["strategy"], nodes["invariant"], nodes["init"]
    )
    return strategy, statistics
