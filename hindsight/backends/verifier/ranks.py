"""The independent checker of rank strategies: do a fixpoint's iterates (symbolic_json.py, kind "ranks")
prove that the controller reading them (backends/rank_step.py) realizes the spec?

In: a rank `SymbolicStrategy` (the roots `init`, `invariant` Z and `x.j.r.i`) and the `gr1.Spec`. Out:
a `Verdict`, each problem with a witness. As the symbolic checker (symbolic.py, whose translation and
early quantification this module uses), it rebuilds the DAG in a manager of its own and translates
the spec itself: nothing is shared with the solver. Write Y[j][r] = OR_i X[j][r][i] and
cpre(T) = forall x'. env_safety -> exists y'. sys_safety & T over the states of Z. Checked:

- (a) initial: as symbolic.py's, with Z as the invariant;
- (b) ranks cover Z: for every goal j, every state of Z lies in some X[j][r][i], and every X[j][r][i]
  lies inside Z;
- (c) every rank is forced: X[j][r][i] <= cpre((J_j & Z') | Y[j][<r]' | (!A_i & X[j][r][i]')).

These are the fixpoint's own equations, so they hold for its iterates, and they make the controller
win: from a state of Z pursuing goal j at its lowest rank r and first i with the state in X[j][r][i],
(c) gives every admissible input a move that satisfies sys_safety and reaches J_j inside Z (then goal
j + 1, whose ranks cover Z by (b)), or a rank below r, or X[j][r][i] again while A_i is false. Ranks
only go down until the goal is reached, and at one rank the first such i can only go down too; so a
run that never reaches goal j again ends inside one X[j][r][i] with A_i false at every step, and the
environment has broken its goal i. Every move stays in Z, which (a) enters.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

from hindsight.backends.symbolic_json import SymbolicStrategy, rank_root
from hindsight.backends.verifier.symbolic import (
    BDD,
    Admissible,
    Function,
    Initial,
    check_shape,
    clusters,
    initial_problems,
    load,
    next_name,
    show_values,
    translate,
)
from hindsight.backends.verifier.verify import Problem, Verdict, check_spec, describe
from hindsight.compiler import gr1


def verify_ranks(
    strategy: SymbolicStrategy, spec: gr1.Spec, attach: Callable[[BDD], None] | None = None
) -> Verdict:
    """Check a rank strategy against the spec; `attach` as symbolic.verify_symbolic's."""
    shape = check_shape(strategy, spec) + check_spec(spec) + _check_ranks_shape(strategy, spec)
    if shape:
        return Verdict(tuple(shape))
    return _RankChecker(strategy, spec, attach).run()


def _check_ranks_shape(strategy: SymbolicStrategy, spec: gr1.Spec) -> list[Problem]:
    if strategy.kind != "ranks":
        return [Problem("kind", "not a rank strategy (its format is hindsight-symbolic-strategy)")]
    assumptions = max(1, len(spec.env_liveness))
    found = sum(1 for name, _ in strategy.roots if name.startswith("x.0.0."))
    if found != assumptions:
        return [
            Problem("assumption-number", f"ranks are kept for {found} env goals, the spec has {assumptions}")
        ]
    return []


class _RankChecker:
    def __init__(
        self, strategy: SymbolicStrategy, spec: gr1.Spec, attach: Callable[[BDD], None] | None
    ) -> None:
        self.strategy, self.spec = strategy, spec
        bdd, roots = load(strategy, attach)
        self.bdd = bdd
        self.init, self.z = roots["init"], roots["invariant"]
        self.ranks = strategy.ranks()
        assumptions = max(1, len(spec.env_liveness))
        self.x = [
            [[roots[rank_root(j, r, i)] for i in range(assumptions)] for r in range(ranks)]
            for j, ranks in enumerate(self.ranks)
        ]
        self.state_vars = tuple(spec.inputs + spec.outputs)
        self.next_vars = tuple(next_name(name) for name in self.state_vars)
        self.next_inputs = tuple(next_name(name) for name in spec.inputs)
        self.next_outputs = tuple(next_name(name) for name in spec.outputs)
        self.to_next = dict(zip(self.state_vars, self.next_vars, strict=True))
        memo: dict[tuple[int, bool], Function] = {}

        def each(conjuncts: Sequence[gr1.Conjunct]) -> list[Function]:
            return [translate(bdd, conjunct.formula, memo) for conjunct in conjuncts]

        def conjunction(conjuncts: Sequence[gr1.Conjunct]) -> Function:
            u = bdd.true
            for v in each(conjuncts):
                u &= v
            return u

        self.env_init, self.sys_init = conjunction(spec.env_init), conjunction(spec.sys_init)
        # both safety parts in clusters with early quantification: the robot's moves exists y'. T &
        # sys_safety, and the admissible pairs of Z (env_safety, Z last) that must all have one.
        # sys_safety's conjuncts that name no next output (B) stay out of the moves: exists y'. B & M
        # & T = B & exists y'. M & T, so a pair is unanswered where B or the moves of M fail, and B's
        # part is one set for every rank (moving_obstacle's collision test: the moves into its Z
        # were 7 times larger with it)
        next_outputs = frozenset(self.next_outputs)
        moves: list[Function] = []
        broken: list[Function] = []  # ~u for each conjunct u of B
        for u in each(spec.sys_safety):
            if bdd.support(u).isdisjoint(next_outputs):
                broken.append(~u)
            else:
                moves.append(u)
        self.moves = Admissible(bdd, bdd.true, clusters(bdd, moves))
        self.unsafe = _union(bdd, broken)  # ~B
        env_safety = clusters(bdd, each(spec.env_safety))
        self.env_safety = Admissible(bdd, bdd.true, env_safety)
        self.admissible = Admissible(bdd, self.z, env_safety)
        self.env_goals = each(spec.env_liveness) or [bdd.true]
        self.sys_goals = each(spec.sys_liveness) or [bdd.true]

    def run(self) -> Verdict:
        problems = initial_problems(
            self.bdd,
            Initial(self.init, self.z, self.env_init, self.sys_init),
            self.spec,
            (),
            self.witness,
            self.show,
        )
        problems += self.check_cover()
        if not problems:
            problems += self.check_forced()
        states = int(self.bdd.count(self.z, nvars=len(self.state_vars)))
        return Verdict(tuple(problems), states, None)

    def check_cover(self) -> list[Problem]:
        """(b): per goal, the ranks cover Z and lie inside it."""
        bdd = self.bdd
        problems = []
        for j, ranks in enumerate(self.x):
            covered = bdd.false
            for r, rank in enumerate(ranks):
                for i, x in enumerate(rank):
                    covered |= x
                    outside = x & ~self.z
                    if outside != bdd.false:
                        problems.append(
                            Problem(
                                "rank-outside",
                                f"state {self.show(self.witness(outside))} of goal {j}'s rank {r}"
                                f" (env goal {i}) lies outside the winning region",
                            )
                        )
            gap = self.z & ~covered
            if gap != bdd.false:
                problems.append(
                    Problem(
                        "rank-gap",
                        f"winning state {self.show(self.witness(gap))} has no rank for sys goal {j}"
                        f" ({self.goal_text(j)})",
                    )
                )
        return problems

    def check_forced(self) -> list[Problem]:
        """(c): every X[j][r][i] <= cpre((J_j & Z') | Y[j][<r]' | (!A_i & X[j][r][i]')).

        exists y' distributes over |, so the robot's moves into the goal and into each rank are
        computed once and joined, and only the moves that stay need one chain per (r, i)."""
        bdd = self.bdd
        z_next = bdd.let(self.to_next, self.z)
        # the states with an admissible next input where sys_safety's conjuncts without y' fail
        unsafe = self.env_safety.exists(self.unsafe, self.next_inputs)
        for j, ranks in enumerate(self.x):
            reach = self.moves.exists(self.sys_goals[j] & z_next, self.next_outputs)
            for r, rank in enumerate(ranks):
                for i, x in enumerate(rank):
                    stay = ~self.env_goals[i] & bdd.let(self.to_next, x)
                    unanswered = ~(reach | self.moves.exists(stay, self.next_outputs))
                    # the states with an admissible next input that has no move into the target,
                    # env_safety's parts quantifying the next inputs before X is met: x & unanswered
                    # first made 677,713 nodes from 2,104 and 5,463 on basicEvasion (half the check)
                    unforced = x & (unsafe | self.env_safety.exists(unanswered, self.next_inputs))
                    if unforced != bdd.false:
                        unanswered |= self.unsafe
                        picked = self.witness(unforced)
                        state = bdd.cube({name: picked[name] for name in self.state_vars})
                        values = self.admissible.witness(
                            state & unanswered, self.state_vars + self.next_inputs
                        )
                        inputs = self.show(values, primed=True, inputs_only=True)
                        return [
                            Problem(
                                "rank-not-forced",
                                f"from state {self.show(values)} (sys goal {j}, rank {r}, env goal {i})"
                                f" the admissible next inputs {inputs}"
                                " have no move that satisfies sys_safety and reaches the goal inside"
                                " the winning region, a lower rank or this rank with the env goal false",
                            )
                        ]
                # the ranks above may also move into this one
                below = bdd.let(self.to_next, _union(bdd, rank))
                reach |= self.moves.exists(below, self.next_outputs)
        return []

    def witness(self, u: Function) -> dict[str, bool]:
        values = self.bdd.pick(u, care_vars=set(self.state_vars + self.next_vars) | self.bdd.support(u))
        assert values is not None, "a witness of an empty set"
        return {str(name): bool(value) for name, value in values.items()}

    def show(self, values: Mapping[str, bool], primed: bool = False, inputs_only: bool = False) -> str:
        names = self.spec.inputs if inputs_only else self.spec.inputs + self.spec.outputs
        return show_values({name: values.get(next_name(name) if primed else name, False) for name in names})

    def goal_text(self, j: int) -> str:
        return describe(self.spec.sys_liveness[j].formula) if self.spec.sys_liveness else "true"


def _union(bdd: BDD, us: Sequence[Function]) -> Function:
    result = bdd.false
    for u in us:
        result |= u
    return result
