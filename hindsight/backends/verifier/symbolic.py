"""The independent checker of symbolic strategies: does a BDD strategy (symbolic_json.py) realize a spec?

In: a `SymbolicStrategy` (the file's data: variables, order, nodes, roots) and the `gr1.Spec`. Out: a
`Verdict` as the explicit verifier's (verify.py), each problem with a witness valuation. The DAG is
rebuilt in a fresh BDD manager of this module's own, and the spec's formulas are translated to BDDs
here, by this module's own translation: nothing is shared with the solver (backends/solver). Checked:

- (a) initial: every `init` state satisfies env_init & sys_init, lies in the invariant, and covers what
  the initial semantics demands (robotics: every state of env_init & sys_init; standard: every input
  valuation env_init allows);
- (b) closure: from every invariant state and every next input env_safety allows, the strategy has a
  move, exactly one, it satisfies sys_safety, and it stays in the invariant (the goal counter valid);
- (c) liveness: among the states reachable from `init` in the closed loop, no cycle meets every
  environment goal infinitely often while missing a system goal j for ever: per j, the Emerson-Lei
  fixpoint nu Z. AND_i mu Y. pre(E_j & Z & ((A_i & Z') | Y')) on the closed-loop moves E_j that miss
  goal j is empty. It is computed on the whole invariant first (closed under the moves, so it holds
  every reachable state); only when it finds a cycle there are the reachable states computed and the
  check repeated on them, so that only a cycle a run can reach is reported.

The admissible (state, next input) pairs are never built as one BDD: the checks ask them through
`Admissible`, env_safety's conjuncts in clusters with early quantification, the invariant last.

`Verdict.reachable_states` and `transitions` count the invariant's states and the closed loop's moves
from them (the symbolic checks cover all of them; `transitions` is None when the pairs pass
COUNT_NODES as one BDD); `reachable()` gives the reachable part.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, assert_never

from hindsight.backends.symbolic_json import SymbolicStrategy
from hindsight.backends.verifier.verify import Problem, Verdict, check_spec, describe, interface_problems
from hindsight.compiler import gr1

BDD = Any
Function = Any


def verify_symbolic(
    strategy: SymbolicStrategy, spec: gr1.Spec, attach: Callable[[BDD], None] | None = None
) -> Verdict:
    """Check that every run of the symbolic strategy from its initial states satisfies the spec.

    `attach` is given the checker's fresh manager before any work: `synth --symbolic` passes its
    limits' `Watch.attach`, so that CUDD gives up at the solve's deadline or memory bound here too (dd
    then raises, and the caller's watch tells that from a fault).
    """
    shape = check_shape(strategy, spec) + check_spec(spec)
    if shape:
        return Verdict(tuple(shape))
    return _Checker(strategy, spec, attach).run()


def check_shape(strategy: SymbolicStrategy, spec: gr1.Spec) -> list[Problem]:
    problems = interface_problems("strategy", strategy.inputs, strategy.outputs, strategy.semantics, spec)
    goals = max(1, len(spec.sys_liveness))
    if len(strategy.goals) != goals:
        problems.append(
            Problem("goal-number", f"strategy counts {len(strategy.goals)} goals, the spec has {goals}")
        )
    return problems


CACHE_PER_NODE = 16  # the checker's first computed table: this many slots per node of the file ...
CACHE_SLOTS = (2**18, 2**22)  # ... between CUDD's own first size and 4 million slots (about 128 MB)


def new_manager(nodes: int = 0) -> BDD:
    """Return a fresh manager for a file of `nodes` nodes. Its first computed table grows with the file:
    the checks start from scratch on BDDs the solver built step by step, and CUDD grows its table only
    as hits accrue (moving_obstacle 64x64_27glitches' moves into Z took 12.3 s from 262,144 slots,
    6.8 s from 2,097,152)."""
    from hindsight.backends.dd_modules import import_autoref, import_cudd

    cudd = import_cudd()
    if cudd is None:  # dd without CUDD: its pure Python BDDs
        return import_autoref().BDD()
    low, high = CACHE_SLOTS
    slots = min(high, max(low, 1 << (CACHE_PER_NODE * nodes - 1).bit_length()))
    return cudd.BDD(initial_cache_size=slots)


def next_name(name: str) -> str:
    return f"{name}'"


class _Checker:
    def __init__(
        self, strategy: SymbolicStrategy, spec: gr1.Spec, attach: Callable[[BDD], None] | None = None
    ) -> None:
        self.strategy, self.spec = strategy, spec
        bdd, roots = load(strategy, attach)
        self.bdd = bdd
        self.init, self.invariant, self.moves = roots["init"], roots["invariant"], roots["strategy"]
        self.state_vars = tuple(spec.inputs + spec.outputs + strategy.goal_bits)
        self.next_vars = tuple(next_name(name) for name in self.state_vars)
        self.next_inputs = tuple(next_name(name) for name in spec.inputs)
        self.next_outputs = tuple(next_name(name) for name in spec.outputs + strategy.goal_bits)
        self.to_current = dict(zip(self.next_vars, self.state_vars, strict=True))
        self.to_next = dict(zip(self.state_vars, self.next_vars, strict=True))
        memo: dict[tuple[int, bool], Function] = {}

        def part(conjuncts: Sequence[gr1.Conjunct]) -> Function:
            u = bdd.true
            for conjunct in conjuncts:
                u &= translate(bdd, conjunct.formula, memo)
            return u

        self.env_init, self.sys_init = part(spec.env_init), part(spec.sys_init)
        self.sys_safety = part(spec.sys_safety)
        env_safety = [translate(bdd, conjunct.formula, memo) for conjunct in spec.env_safety]
        self.admissible = Admissible(bdd, self.invariant, clusters(bdd, env_safety))
        self.env_goals = [translate(bdd, c.formula, memo) for c in spec.env_liveness] or [bdd.true]
        self.sys_goals = [translate(bdd, c.formula, memo) for c in spec.sys_liveness] or [bdd.true]

    def run(self) -> Verdict:
        bdd = self.bdd
        problems = [*self.check_initial(), *self.check_closure()]
        if problems:
            return Verdict(tuple(problems))
        # the invariant is closed under the moves (checked above) and holds every reachable state, so
        # no bad cycle in it means none among the reachable states; only a cycle found there needs the
        # reachable states, to tell one that can happen from one that cannot (the forward image is
        # what costs: cinderella 14x6's fourth step took 33 s, the whole cycle check 0.2 s)
        problems += self.check_goal_cycles(self.invariant)
        if problems:
            problems = self.check_goal_cycles(self.reachable())
        states = int(bdd.count(self.invariant, nvars=len(self.state_vars)))
        return Verdict(tuple(problems), states, self.count_transitions())

    def count_transitions(self) -> int | None:
        """Count the closed loop's moves from invariant states, or None past COUNT_NODES.

        The checks above found exactly one move for each admissible (state, next input) pair, so the
        moves are as many as the pairs; counting them needs the pairs as one BDD, which only this does.
        """
        pairs = self.admissible.conjunction(COUNT_NODES)
        if pairs is None:
            return None
        return int(self.bdd.count(pairs, nvars=len(self.state_vars) + len(self.next_inputs)))

    # ------------------------------------------------------------ (a) initial states

    def check_initial(self) -> list[Problem]:
        return initial_problems(
            self.bdd,
            Initial(self.init, self.invariant, self.env_init, self.sys_init),
            self.spec,
            self.strategy.goal_bits,
            self.witness,
            self.state,
        )

    # ------------------------------------------------------------ (b) closure

    def check_closure(self) -> list[Problem]:
        """Check every admissible pair's moves: env_safety reads no next output (check_spec), so a set of
        moves meets the admissible pairs iff its projection on (state, next input) does, and each check
        asks that of a projection, the pairs kept in parts (Admissible)."""
        bdd = self.bdd
        problems = []
        outputs = self.next_outputs
        missing = ~bdd.exist(list(outputs), self.moves)
        values: dict[str, bool] | None
        if self.admissible.meets(missing):
            values = self.admissible.witness(missing, self.state_vars + self.next_inputs)
            problems.append(
                Problem(
                    "missing-successor",
                    f"invariant state {self.state(values)} has no move for the admissible next inputs"
                    f" {self.inputs(values)}",
                )
            )
        values = self.admissible_move(self.moves & ~self.sys_safety)
        if values is not None:
            problems.append(
                Problem(
                    "unsafe-transition",
                    f"move {self.state(values)} -> {self.state(values, primed=True)} violates"
                    f" sys_safety {_failing(self.spec.sys_safety, values)}",
                )
            )
        values = self.admissible_move(self.moves & ~bdd.let(self.to_next, self.invariant))
        if values is not None:
            problems.append(
                Problem(
                    "leaves-invariant",
                    f"move {self.state(values)} -> {self.state(values, primed=True)} leaves the"
                    " invariant (a losing state or an unused goal counter value)",
                )
            )
        # the moves are deterministic on every pair, admissible or not, as the extraction builds them;
        # only when they are not are the pairs with several moves asked against the admissible ones
        if not deterministic(bdd, self.moves, outputs):
            values = self.admissible_move(ambiguous(bdd, self.moves, outputs))
            if values is not None:
                problems.append(
                    Problem(
                        "nondeterministic",
                        f"state {self.state(values)} has more than one move for the next inputs"
                        f" {self.inputs(values)}",
                    )
                )
        return problems

    # ------------------------------------------------------------ (c) liveness

    def pre(self, states: Function, target: Function) -> Function:
        """Return the states among `states` with an admissible next input whose move lies in `target`
        (a set of transitions: current and next variables)."""
        step = and_exists(self.bdd, self.moves, target, self.next_outputs) & states
        return self.admissible.exists(step, self.next_inputs)

    def reachable(self) -> Function:
        """Return the states the closed loop reaches from `init`."""
        bdd = self.bdd
        reached = frontier = self.init
        while frontier != bdd.false:
            image = bdd.let(self.to_current, self.admissible.exists(frontier & self.moves, self.state_vars))
            frontier = image & ~reached
            reached |= frontier
        return reached

    def check_goal_cycles(self, states: Function) -> list[Problem]:
        """Per sys goal j: nu Z. AND_i mu Y. pre(Z & ~goal_j & ((A_i & Z') | Y')) from `states`, empty
        iff no closed-loop cycle inside `states` meets every env goal and misses goal j."""
        bdd = self.bdd
        problems = []
        for j, goal in enumerate(self.sys_goals):
            z = states
            while True:
                z_next = bdd.let(self.to_next, z)
                new = z
                for assumption in self.env_goals:
                    target = assumption & z_next
                    y = bdd.false
                    while True:
                        y_new = self.pre(z, ~goal & (target | bdd.let(self.to_next, y)))
                        if y_new == y:
                            break
                        y = y_new
                    new &= y
                if new == z:
                    break
                z = new
            if z != bdd.false:
                text = describe(self.spec.sys_liveness[j].formula) if self.spec.sys_liveness else "true"
                problems.append(
                    Problem(
                        "goal-cycle",
                        f"from the reachable state {self.state(self.witness(z))} a run keeps every env goal"
                        f" infinitely often but never reaches sys goal {j} ({text})",
                    )
                )
        return problems

    # ------------------------------------------------------------ witnesses

    def witness(self, u: Function) -> dict[str, bool]:
        """Return one valuation of every state and next variable inside u (CUDD's first)."""
        values = self.bdd.pick(u, care_vars=set(self.state_vars + self.next_vars) | self.bdd.support(u))
        assert values is not None, "a witness of an empty set"
        return {str(name): bool(value) for name, value in values.items()}

    def admissible_move(self, moves: Function) -> dict[str, bool] | None:
        """Return one of `moves` (current and next variables) from an admissible pair, or None if none is:
        env_safety reads no next output, so that is whether their projection meets the pairs."""
        pairs = self.bdd.exist(list(self.next_outputs), moves)
        if not self.admissible.meets(pairs):
            return None
        pair = self.admissible.witness(pairs, self.state_vars + self.next_inputs)
        return self.witness(moves & self.bdd.cube(pair))

    def state(self, values: Mapping[str, bool], primed: bool = False) -> str:
        """Show a state (inputs, outputs, the goal counter as a number) of a witness, now or next."""

        def value(name: str) -> bool:
            return values.get(next_name(name) if primed else name, False)

        shown = show_values({name: value(name) for name in self.spec.inputs + self.spec.outputs})
        bits = self.strategy.goal_bits
        goal = sum(value(name) << (len(bits) - 1 - k) for k, name in enumerate(bits))
        return f"{shown} at goal {goal}"

    def inputs(self, values: Mapping[str, bool]) -> str:
        return show_values({name: values.get(next_name(name), False) for name in self.spec.inputs})


@dataclass(frozen=True, slots=True)
class Initial:
    """What the initial check reads: the file's `init` and invariant, and the spec's two inits."""

    init: Function
    invariant: Function
    env_init: Function
    sys_init: Function


def initial_problems(
    bdd: BDD,
    roots: Initial,
    spec: gr1.Spec,
    bits: Sequence[str],
    witness: Callable[[Function], dict[str, bool]],
    show: Callable[[Mapping[str, bool]], str],
) -> list[Problem]:
    """(a): every `init` state satisfies env_init & sys_init inside the invariant, and `init` covers
    what the initial semantics demands (`bits`: the goal counter's, which `init` may fix)."""
    problems = []
    init = roots.init
    both = roots.env_init & roots.sys_init
    bad = init & ~(both & roots.invariant)
    if bad != bdd.false:
        problems.append(
            Problem(
                "initial-invalid",
                f"initial state {show(witness(bad))} violates env_init & sys_init or lies"
                " outside the invariant",
            )
        )
    match spec.initial:
        case "robotics":
            missing = both & ~bdd.exist(list(bits), init) if bits else both & ~init
            what = "valuation satisfying env_init & sys_init has no initial state"
            names: Sequence[str] = spec.inputs + spec.outputs
        case "standard":
            outputs = list(spec.outputs) + list(bits)
            missing = bdd.exist(list(spec.outputs), roots.env_init) & ~bdd.exist(outputs, init)
            what = "input valuation allowed by env_init has no initial state"
            names = spec.inputs
        case _:
            assert_never(spec.initial)
    if missing != bdd.false:
        values = witness(missing)
        shown = show_values({name: values.get(name, False) for name in names})
        problems.append(Problem("initial-missing", f"{what}: {shown}"))
    return problems


class Admissible:
    """The (state, next input) pairs the environment may give: the invariant & env_safety, in parts.

    As one BDD these pairs can be far larger than anything the checks need: factory 7x5_2_0errors'
    passed 15 million nodes at its 33rd of 39 conjuncts, where the strategy has 75,701. Every check
    asks `exists V. u & part_1 & ... & part_n & invariant` instead, each variable of V quantified right
    after the last part that reads it (early quantification, as an image computation does). The
    invariant comes last: u is a set of pairs to test (a few thousand nodes), which env_safety's parts
    keep small as they quantify the next inputs, where u & invariant first made 387,466 nodes and took
    11 s on that file, against 0.2 s.
    """

    def __init__(self, bdd: BDD, invariant: Function, parts: Sequence[Function]) -> None:
        self.bdd, self.invariant = bdd, invariant
        self.parts = (*parts, invariant)
        self.supports = tuple(frozenset(bdd.support(u)) for u in self.parts)
        self.names = frozenset().union(*self.supports)

    def exists(self, u: Function, names: Iterable[str]) -> Function:
        """Return exists names. u & every part & the invariant."""
        bdd = self.bdd
        quantified = set(names)
        last: dict[str, int] = {}
        for k, support in enumerate(self.supports):
            for name in support & quantified:
                last[name] = k
        early = quantified - last.keys()
        if early:
            u = bdd.exist(early, u)
        for k, part in enumerate(self.parts):
            if u == bdd.false:
                break
            u = and_exists(bdd, u, part, [name for name, at in last.items() if at == k])
        return u

    def meets(self, u: Function) -> bool:
        """Return whether some admissible pair lies in u."""
        return bool(self.exists(u, self.names | frozenset(self.bdd.support(u))) != self.bdd.false)

    def witness(self, u: Function, names: Sequence[str]) -> dict[str, bool]:
        """Return a valuation of `names` (the state and next inputs) of an admissible pair inside u,
        fixing one variable at a time (0 first) while some admissible pair stays inside."""
        bdd = self.bdd
        values: dict[str, bool] = {}
        for name in names:
            for value in (False, True):
                literal = bdd.var(name) if value else ~bdd.var(name)
                if value or self.meets(u & literal):
                    u &= literal
                    values[name] = value
                    break
        assert self.meets(u), "a witness of an empty set"
        return values

    def conjunction(self, budget: int) -> Function | None:
        """Return the pairs as one BDD, or None once it passes `budget` nodes."""
        u = self.invariant
        for part in self.parts[:-1]:
            u &= part
            if u.dag_size > budget:
                return None
        return u


COUNT_NODES = 250_000  # counting transitions stops here: factory 7x5_2_0errors' pairs pass it in 0.3 s
CLUSTER_NODES = 5_000  # env_safety conjuncts are conjoined in order while the cluster stays this small


def clusters(bdd: BDD, conjuncts: Sequence[Function]) -> list[Function]:
    """Group env_safety's conjuncts, in their order, into conjunctions of at most CLUSTER_NODES nodes
    (a conjunct larger than that alone)."""
    parts: list[Function] = []
    current = bdd.true
    for u in conjuncts:
        joined = current & u
        if current != bdd.true and joined.dag_size > CLUSTER_NODES:
            parts.append(current)
            joined = u
        current = joined
    if current != bdd.true or not parts:
        parts.append(current)
    return parts


def and_exists(bdd: BDD, u: Function, v: Function, names: Iterable[str]) -> Function:
    """Return exists names. u & v, in one CUDD call where dd.cudd is the manager."""
    quantified = set(names)
    if not quantified:
        return u & v
    try:
        from dd import cudd
    except ImportError:
        return bdd.exist(quantified, u & v)
    if isinstance(bdd, cudd.BDD):
        return cudd.and_exists(u, v, quantified)
    return bdd.exist(quantified, u & v)


def deterministic(bdd: BDD, u: Function, names: Sequence[str]) -> bool:
    """Return whether u allows at most one valuation of `names` for each valuation of the other variables.

    Two valuations of `names` inside u that agree on the others first differ at some names[k]; then the
    projection P_k = exists names[k+1:]. u holds with names[k] and with not names[k] for one valuation
    of the others and names[:k]. Conversely such a pair in P_k extends to two valuations in u. So u is
    deterministic iff no P_k's two cofactors by names[k] meet: each P_k quantifies one more name than
    P_(k+1), and each meet is a containment test that builds no BDD (cinderella 14x6's moves, 28 names:
    1.1 s, where `ambiguous` takes 10 s).
    """
    projection = u
    projections = [projection]
    for name in reversed(names[1:]):
        projection = bdd.exist([name], projection)
        projections.append(projection)
    for name, projection in zip(reversed(names), projections, strict=True):
        with_it = bdd.let({name: True}, projection)
        without_it = bdd.let({name: False}, projection)
        if not with_it <= ~without_it:
            return False
    return True


def ambiguous(bdd: BDD, u: Function, names: Sequence[str]) -> Function:
    """Return the part of u where the other variables allow more than one valuation of `names`.

    Two valuations differ in some name n; so there are two iff, for some n, u holds with n and with
    not n (each with some valuation of the rest of `names`): empty iff u is deterministic in `names`."""
    quantified = list(names)
    several = bdd.false
    for name in names:
        with_it = bdd.exist(quantified, u & bdd.var(name))
        without_it = bdd.exist(quantified, u & ~bdd.var(name))
        several |= with_it & without_it
    return u & several


def load(strategy: SymbolicStrategy, attach: Callable[[BDD], None] | None) -> tuple[BDD, dict[str, Function]]:
    """Return a fresh manager (given to `attach` before any work) holding the file's variables in its
    order, reordering off, and the file's roots rebuilt in it."""
    bdd = new_manager(len(strategy.nodes))
    if attach is not None:
        attach(bdd)
    for k in strategy.order:
        bdd.add_var(strategy.variables[k])
    bdd.configure(reordering=False)
    return bdd, rebuild(bdd, strategy)


def rebuild(bdd: BDD, strategy: SymbolicStrategy) -> dict[str, Function]:
    """Return the roots of the file's DAG as BDDs of `bdd` (node k + 2 is `if var then high else low`)."""
    built: list[Function] = [bdd.false, bdd.true]
    literals = [bdd.var(name) for name in strategy.variables]
    for var, low, high in strategy.nodes:
        built.append(bdd.ite(literals[var], built[high], built[low]))
    return {name: built[index] for name, index in strategy.roots}


def translate(bdd: BDD, formula: gr1.Formula, memo: dict[tuple[int, bool], Function]) -> Function:
    """Return the BDD of a formula (current variables by name, next values as `name'`): a post-order walk."""
    for node, primed, operands in gr1.post_order(formula, memo):
        values = [memo[id(child), child_primed] for child, child_primed in operands]
        memo[id(node), primed] = _combine(bdd, node, primed, values)
    return memo[id(formula), False]


def _combine(bdd: BDD, node: gr1.Formula, primed: bool, values: list[Function]) -> Function:
    match node:
        case gr1.Const(value):
            return bdd.true if value else bdd.false
        case gr1.Var(name):
            return bdd.var(next_name(name) if primed else name)
        case gr1.Next() | gr1.Not():
            return values[0] if isinstance(node, gr1.Next) else ~values[0]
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
            return bdd.apply("<=>", values[0], values[1])
        case _:
            assert_never(node)


def _failing(conjuncts: Iterable[gr1.Conjunct], values: Mapping[str, bool]) -> str:
    """Name the conjuncts false on a witness (current values by name, next ones as `name'`)."""
    now = {name: value for name, value in values.items() if not name.endswith("'")}
    after = {name[:-1]: value for name, value in values.items() if name.endswith("'")}
    false = [
        f"#{k} {describe(c.formula)}"
        for k, c in enumerate(conjuncts)
        if not gr1.evaluate(c.formula, now, after)
    ]
    return ", ".join(false) or "(undecided)"


def show_values(values: Mapping[str, bool]) -> str:
    return "{" + ", ".join(f"{name}={int(value)}" for name, value in values.items()) + "}"
