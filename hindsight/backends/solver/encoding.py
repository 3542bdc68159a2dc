"""Encode a GR(1) spec as BDDs: one manager per solve (engine.py), each variable followed by its primed copy.

In: a `compiler.gr1.Spec`. Out: an `Encoding` holding the manager, the init predicates, the safety parts as
conjunctively partitioned transition relations (clusters up to a size bound, each with the primed variables
that may be quantified once it is conjoined), and the liveness goals as predicates over (current, next).
Formulas are translated once per node (`id`): slugsin DAGs share sub-formulas.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import assert_never

from hindsight.backends.solver import capi, engine
from hindsight.backends.solver.engine import BDD as BDD
from hindsight.backends.solver.engine import Function as Function
from hindsight.backends.solver.limits import Watch
from hindsight.backends.solver.order import support_order
from hindsight.compiler import gr1

and_exists: Callable[[Function, Function, Sequence[str]], Function] = engine.and_exists

CLUSTER_NODES = 1000  # a cluster grows by conjunction while its BDD stays below this many nodes
REORDER_DURING_ENCODING = 50_000  # a conjunct this big turns dynamic reordering on while encoding


@dataclass(frozen=True, slots=True)
class Relation:
    """A conjunction of `parts`; `quantify[k]` are the primed variables no later part mentions."""

    parts: tuple[Function, ...]
    quantify: tuple[tuple[str, ...], ...]
    quantify_first: tuple[str, ...]  # primed variables of its player that no part mentions


@dataclass(frozen=True, slots=True)
class Encoding:
    """A spec as BDDs: its variables, initial conditions, partitioned safety relations and goals."""

    bdd: BDD
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    env_init: Function
    sys_init: Function
    env_safety: Relation  # over x, y, x'; quantifies x'
    sys_safety: Relation  # over x, y, x', y'; quantifies y'
    env_liveness: tuple[Function, ...]  # A_i over (x, y, x', y')
    sys_liveness: tuple[Function, ...]  # J_j over (x, y, x', y')
    primer: Callable[[Function], Function]  # swaps every variable with its primed copy (capi.primer)
    # the cpre's parts (`system_game`): sys_safety's conjuncts that mention y' (sys_safety itself when
    # all do), and forall x'. env_safety -> (the conjuncts that do not)
    sys_moves: Relation
    sys_invariant: Function

    @property
    def variables(self) -> tuple[str, ...]:
        return self.inputs + self.outputs

    @property
    def primed_inputs(self) -> tuple[str, ...]:
        return tuple(primed(name) for name in self.inputs)

    @property
    def primed_outputs(self) -> tuple[str, ...]:
        return tuple(primed(name) for name in self.outputs)

    def prime(self, u: Function) -> Function:
        """Return a predicate over current variables read at the next step."""
        return self.primer(u)


def declaration_order(spec: gr1.Spec, static_order: bool = True) -> tuple[str, ...]:
    """Return the order the variables are declared in (each is followed by its primed copy)."""
    return support_order(spec) if static_order else tuple(variable.name for variable in spec.variables)


def primed(name: str) -> str:
    """Return the BDD name of a variable's next value."""
    return f"{name}'"


def encode_spec(
    spec: gr1.Spec,
    *,
    reorder: bool = True,
    static_order: bool = True,
    cluster_nodes: int = CLUSTER_NODES,
    group_primes: bool | None = None,
    ordered_conjuncts: bool | None = None,
    watch: Watch | None = None,
) -> Encoding:
    """Build the BDD encoding of a spec in a fresh manager.

    Dynamic reordering starts after the encoding (or as soon as one conjunct's BDD grows past
    `REORDER_DURING_ENCODING` nodes): sifting for the sake of the relation alone picked orders that made
    the fixpoint 2-7x slower on our benchmarks, while the initial order is usually fine to build it.
    The initial order is the support order (order.py) with `static_order`, else the spec's own.
    With `group_primes` (on CUDD; by default with the support order only), each x and x' form a CUDD
    group that sifting moves as one block (`Cudd_MakeTreeNode`; within the block the two may swap):
    from the support order, moving_obstacle 24x24_8glitches' fixpoint went from 16-25 to 6.5-7.8 CPU
    seconds with no family materially worse, while from the declared order it went from 4.3-6.4 to 9.4
    (bench/results/variable-order.md); the declared order stays slugs' plain setting.
    """
    bdd = engine.new_manager(len(spec.variables))
    bdd.configure(reordering=False)
    if watch is not None:
        watch.attach(bdd)
    if group_primes is None:
        group_primes = static_order
    group = group_primes and hasattr(bdd, "group")  # dd.autoref has no groups
    for name in declaration_order(spec, static_order):
        bdd.declare(name, primed(name))
        if group:
            bdd.group({name: 2})
    memo: dict[tuple[int, bool], Function] = {}
    primer = capi.primer(bdd, {v.name: primed(v.name) for v in spec.variables})

    def translate_all(part: Sequence[gr1.Conjunct]) -> list[Function]:
        result = []
        for conjunct in part:
            u = translate(bdd, conjunct.formula, memo)
            if watch is not None:
                watch.encoding()
            if reorder and u.dag_size > REORDER_DURING_ENCODING:
                capi.enable_reordering(bdd)
            result.append(u)
        return result

    def conjoin(part: Sequence[gr1.Conjunct]) -> Function:
        result = bdd.true
        for u in translate_all(part):
            result &= u
        return result

    env_primed = tuple(primed(v.name) for v in spec.variables if v.is_input)
    sys_primed = tuple(primed(v.name) for v in spec.variables if not v.is_input)

    env_init, sys_init = conjoin(spec.env_init), conjoin(spec.sys_init)
    env_safety = partition(
        bdd, _split(translate_all(spec.env_safety), bdd), env_primed, cluster_nodes, ordered=ordered_conjuncts
    )
    sys_parts = _split(translate_all(spec.sys_safety), bdd)
    sys_safety = partition(bdd, sys_parts, sys_primed, cluster_nodes, ordered=ordered_conjuncts)
    sys_moves, sys_invariant = system_game(
        bdd, env_safety, sys_safety, sys_parts, sys_primed, cluster_nodes, ordered=ordered_conjuncts
    )
    encoding = Encoding(
        bdd=bdd,
        inputs=spec.inputs,
        outputs=spec.outputs,
        env_init=env_init,
        sys_init=sys_init,
        env_safety=env_safety,
        sys_safety=sys_safety,
        env_liveness=tuple(translate_all(spec.env_liveness)) or (bdd.true,),
        sys_liveness=tuple(translate_all(spec.sys_liveness)) or (bdd.true,),
        primer=primer,
        sys_moves=sys_moves,
        sys_invariant=sys_invariant,
    )
    if reorder:
        capi.enable_reordering(bdd)
    return encoding


def system_game(
    bdd: BDD,
    env_safety: Relation,
    sys_safety: Relation,
    sys_parts: Sequence[Function],
    sys_primed: Sequence[str],
    cluster_nodes: int,
    *,
    ordered: bool | None = None,
) -> tuple[Relation, Function]:
    """Return the cpre's relation and invariant: sys_safety's conjuncts that mention y', clustered, and
    I = forall x'. env_safety -> B, B the conjunction of the conjuncts that do not (TRUE when all do).

    forall x' distributes over & and B needs no y', so forall x'. env_safety -> exists y'. sys_safety &
    T = I & forall x'. env_safety -> exists y'. rest & T: I is computed once, and the system's image
    never carries B, which relates current variables that the target does not (moving_obstacle's
    collision test of the two positions: the image of 64x64_27glitches' Z was 1.33 million nodes with
    it, 159,000 without; decisions/0113).
    """
    primed_names = frozenset(sys_primed)
    rest: list[Function] = []
    unsafe = bdd.false  # ~B
    for u in sys_parts:
        if bdd.support(u).isdisjoint(primed_names):
            unsafe |= ~u
        else:
            rest.append(u)
    if len(rest) == len(sys_parts):
        return sys_safety, bdd.true
    moves = partition(bdd, rest, sys_primed, cluster_nodes, ordered=ordered)
    return moves, ~exists_conjunction(bdd, env_safety, unsafe)


def exists_conjunction(bdd: BDD, relation: Relation, u: Function) -> Function:
    """Return exists primed. relation & u, quantifying each variable as soon as no later part needs it."""
    if relation.quantify_first:
        u = bdd.exist(relation.quantify_first, u)
    for part, names in zip(relation.parts, relation.quantify, strict=True):
        u = and_exists(u, part, names)
    return u


def _split(parts: list[Function], bdd: BDD) -> list[Function]:
    """Drop parts that are TRUE; a FALSE part makes the whole relation FALSE."""
    if any(u == bdd.false for u in parts):
        return [bdd.false]
    return [u for u in parts if u != bdd.true]


def partition(
    bdd: BDD,
    parts: Sequence[Function],
    quantified: Sequence[str],
    cluster_nodes: int,
    *,
    ordered: bool | None = None,
) -> Relation:
    """Cluster the conjuncts, in the spec's order or in `quantification_order`, and schedule quantification.

    With `ordered` None, both orders are clustered and the quantification order is kept unless its
    `work` is larger than the spec's order's: paired on slugs' bench files, it is 0.26-0.71x the
    fixpoint time on cinderella and 0.32-0.95x on moving_obstacle, where its work is lower, and 1.13-1.17x
    on the factory files whose work it raises (bench/results/clustering.md,
    docs/decisions/0020-quantification-order.md).
    """
    if ordered is False or len(parts) < 2:
        return _cluster(bdd, parts, quantified, cluster_nodes)
    supports = [frozenset(bdd.support(u)) for u in parts]
    order = quantification_order(supports, frozenset(quantified))
    if order == sorted(order):
        return _cluster(bdd, parts, quantified, cluster_nodes)
    reordered = _cluster(bdd, [parts[k] for k in order], quantified, cluster_nodes)
    if ordered:
        return reordered
    plain = _cluster(bdd, parts, quantified, cluster_nodes)
    return reordered if work(reordered) <= work(plain) else plain


def work(relation: Relation) -> int:
    """Return the sum over the clusters of its size times the quantified variables still in the product.

    A proxy for an and-exists chain's cost: each step's product still carries every quantified variable
    of this and later clusters.
    """
    live = sum(len(names) for names in relation.quantify)
    total = 0
    for part, names in zip(relation.parts, relation.quantify, strict=True):
        total += part.dag_size * live
        live -= len(names)
    return total


def lifetime(relation: Relation) -> int:
    """Return how many clusters the quantified variables stay in the product for, summed over them."""
    return sum((k + 1) * len(names) for k, names in enumerate(relation.quantify))


def _cluster(bdd: BDD, parts: Sequence[Function], quantified: Sequence[str], cluster_nodes: int) -> Relation:
    """Cluster conjuncts greedily in order up to a size bound and schedule early quantification.

    Clusters are not merged past the bound, even where no variable can be quantified between them:
    that saved an intermediate product on some cinderella files and cost more in the encoding and in
    the fixpoint on others (docs/decisions/0115-no-cluster-merging.md).
    """
    clusters: list[Function] = []
    for u in parts:
        if clusters:
            merged = clusters[-1] & u
            if merged.dag_size <= cluster_nodes:
                clusters[-1] = merged
                continue
        clusters.append(u)
    quantify, quantify_first = _schedule(bdd, clusters, quantified)
    return Relation(tuple(clusters), quantify, quantify_first)


def quantification_order(supports: Sequence[frozenset[str]], quantified: frozenset[str]) -> list[int]:
    """Return an order of the conjuncts (indices into `supports`) in which each variable dies early.

    A variable of `quantified` is quantified after the last cluster that mentions it, so the order
    should finish one variable's conjuncts before starting on another's. A greedy choice in the spirit
    of the IWLS95 heuristic (Ranjan et al., "Efficient BDD algorithms for FSM synthesis and
    verification", IWLS 1995): at each step take the conjunct with the most progress towards
    quantifying its variables, where a variable still mentioned by `n` remaining conjuncts counts `1/n`
    (1 when this conjunct is its last: it can be quantified right after), per variable of `quantified`
    it mentions; then the conjunct that brings in the fewest other variables not yet in the product;
    then the spec's order.
    """
    remaining = {name: 0 for name in quantified}
    for support in supports:
        for name in support & quantified:
            remaining[name] += 1
    left = list(range(len(supports)))
    introduced: set[str] = set()
    order: list[int] = []

    def benefit(k: int) -> tuple[float, int, int]:
        mentioned = supports[k] & quantified
        # fsum: the correctly rounded sum whatever the set's order, which follows the string hash seed
        # (a plain sum's last bit did, and with it the choice between equal conjuncts)
        progress = math.fsum(1 / remaining[name] for name in mentioned) / len(mentioned) if mentioned else 0.0
        return (progress, -len(supports[k] - quantified - introduced), -k)

    while left:
        best = max(left, key=benefit)
        left.remove(best)
        order.append(best)
        introduced.update(supports[best] - quantified)
        for name in supports[best] & quantified:
            remaining[name] -= 1
    return order


def _schedule(
    bdd: BDD, clusters: Sequence[Function], quantified: Sequence[str]
) -> tuple[tuple[tuple[str, ...], ...], tuple[str, ...]]:
    """Return, per cluster, the variables no later cluster mentions, and those no cluster mentions."""
    last: dict[str, int] = {}
    for k, u in enumerate(clusters):
        support = bdd.support(u)
        for name in quantified:
            if name in support:
                last[name] = k
    quantify = tuple(tuple(name for name in quantified if last.get(name) == k) for k in range(len(clusters)))
    return quantify, tuple(name for name in quantified if name not in last)


def translate(bdd: BDD, formula: gr1.Formula, memo: dict[tuple[int, bool], Function]) -> Function:
    """Return the BDD of a formula, reusing `memo` (keyed by node identity and primed-ness)."""
    try:
        return _translate_recursive(bdd, formula, False, memo)
    except RecursionError:
        # slugsin formulas can nest deeper than Python's recursion limit; the memo keeps what was done
        return _translate_iterative(bdd, formula, memo)


def _literal(node: gr1.Formula, is_primed: bool) -> tuple[str, bool] | None:
    """Return (BDD variable, value) when the node is a possibly negated, possibly primed variable."""
    value = True
    if isinstance(node, gr1.Not):
        node, value = node.arg, False
    if isinstance(node, gr1.Next):
        node, is_primed = node.arg, True
    if isinstance(node, gr1.Var):
        return (primed(node.name) if is_primed else node.name), value
    return None


def _translate_recursive(
    bdd: BDD, node: gr1.Formula, is_primed: bool, memo: dict[tuple[int, bool], Function]
) -> Function:
    key = (id(node), is_primed)
    u = memo.get(key)
    if u is not None:
        return u
    match node:
        case gr1.Var(name):
            u = bdd.var(primed(name) if is_primed else name)
        case gr1.Next(arg):
            u = _translate_recursive(bdd, arg, True, memo)
        case gr1.Not(arg):
            u = ~_translate_recursive(bdd, arg, is_primed, memo)
        case gr1.And(args):
            cube = _cube(args, is_primed)
            if cube is not None:
                u = bdd.cube(cube) if cube else bdd.false
            else:
                u = bdd.true
                for arg in args:
                    u &= _translate_recursive(bdd, arg, is_primed, memo)
                    if u == bdd.false:
                        break
        case gr1.Or(args):
            u = bdd.false
            for arg in args:
                u |= _translate_recursive(bdd, arg, is_primed, memo)
                if u == bdd.true:
                    break
        case gr1.Implies(left, right):
            u = ~_translate_recursive(bdd, left, is_primed, memo) | _translate_recursive(
                bdd, right, is_primed, memo
            )
        case gr1.Iff(left, right):
            u = _translate_recursive(bdd, left, is_primed, memo).equiv(
                _translate_recursive(bdd, right, is_primed, memo)
            )
        case gr1.Const():
            u = _combine(bdd, node, is_primed, [])
        case _:
            assert_never(node)
    memo[key] = u
    return u


def _cube(args: tuple[gr1.Formula, ...], is_primed: bool) -> dict[str, bool] | None:
    """Return a conjunction of literals as a cube (empty when contradictory), or None if it is not one."""
    cube: dict[str, bool] = {}
    for arg in args:
        literal = _literal(arg, is_primed)
        if literal is None:
            return None
        name, value = literal
        if cube.get(name, value) != value:
            return {}
        cube[name] = value
    return cube


def _translate_iterative(bdd: BDD, formula: gr1.Formula, memo: dict[tuple[int, bool], Function]) -> Function:
    for node, is_primed, operands in gr1.post_order(formula, memo):
        memo[id(node), is_primed] = _combine(bdd, node, is_primed, [memo[id(c), p] for c, p in operands])
    return memo[(id(formula), False)]


def _combine(bdd: BDD, node: gr1.Formula, is_primed: bool, values: list[Function]) -> Function:
    match node:
        case gr1.Const(value):
            return bdd.true if value else bdd.false
        case gr1.Var(name):
            return bdd.var(primed(name) if is_primed else name)
        case gr1.Next():
            return values[0]
        case gr1.Not():
            return ~values[0]
        case gr1.And():
            result = bdd.true
            for u in values:
                result &= u
            return result
        case gr1.Or():
            result = bdd.false
            for u in values:
                result |= u
            return result
        case gr1.Implies():
            return ~values[0] | values[1]
        case gr1.Iff():
            return values[0].equiv(values[1])
        case _:
            assert_never(node)
