"""Step a rank strategy: choose each move from the fixpoint's iterates when the environment moves.

In: a rank `SymbolicStrategy` (symbolic_json.py, kind "ranks") and the `gr1.Spec` it was made for (the
controller reads the spec's sys_safety, goals and env goals, which the file does not repeat). Out: a
`RankController` with `initial()` and `step(state, goal, inputs) -> Move`, as symbolic_step's. The
move, for a state of Z pursuing goal j with the next inputs: one that reaches J_j inside Z (goal
j + 1 next); else one into the lowest rank below the state's own that some move reaches; else one
that stays in X[j][r][i], for the first env goal i whose X holds the state, with A_i false. Among the
moves of that target, CUDD's first (a fixed order: the same inputs give the same move). The rank
checker (verifier/ranks.py) proves these targets always have a move for admissible inputs.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from hindsight.backends.symbolic_json import SymbolicStrategy, rank_root
from hindsight.backends.symbolic_step import Move, NoMove, rebuild, show
from hindsight.backends.verifier.symbolic import translate
from hindsight.compiler import gr1


class RankController:
    """A rank strategy rebuilt as BDDs beside the spec's safety and goals, stepped one move at a time."""

    def __init__(self, strategy: SymbolicStrategy, spec: gr1.Spec) -> None:
        if strategy.kind != "ranks":
            raise ValueError("not a rank strategy")
        self.strategy, self.spec = strategy, spec
        bdd, roots = rebuild(strategy)
        self.bdd = bdd
        self.init, self.z = roots["init"], roots["invariant"]
        assumptions = max(1, len(spec.env_liveness))
        self.x = [
            [[roots[rank_root(j, r, i)] for i in range(assumptions)] for r in range(ranks)]
            for j, ranks in enumerate(strategy.ranks())
        ]
        self.y = [[_union(bdd, rank) for rank in ranks] for ranks in self.x]
        self.to_next = {name: f"{name}'" for name in strategy.inputs + strategy.outputs}
        memo: dict[tuple[int, bool], Any] = {}
        self.safety = bdd.true
        for conjunct in spec.sys_safety:
            self.safety &= translate(bdd, conjunct.formula, memo)
        self.goals = [translate(bdd, c.formula, memo) for c in spec.sys_liveness] or [bdd.true]
        self.env_goals = [translate(bdd, c.formula, memo) for c in spec.env_liveness] or [bdd.true]
        self.z_next = bdd.let(self.to_next, self.z)

    def initial(self, limit: int = 1000) -> list[tuple[dict[str, bool], int]]:
        """Return up to `limit` initial states (inputs and outputs, goal 0), in CUDD's order."""
        names = self.strategy.inputs + self.strategy.outputs
        found = []
        for values in self.bdd.pick_iter(self.init, care_vars=set(names)):
            found.append(({name: values[name] for name in names}, 0))
            if len(found) >= limit:
                break
        return found

    def step(self, state: Mapping[str, bool], goal: int, inputs: Mapping[str, bool]) -> Move:
        """Return the move from (state, goal) when the environment gives `inputs` next."""
        bdd, strategy = self.bdd, self.strategy
        now = {name: bool(state[name]) for name in strategy.inputs + strategy.outputs}
        if bdd.let(now, self.z) == bdd.false:
            raise NoMove(f"{show(state)} lies outside the strategy's winning region")
        pair = {**now, **{f"{name}'": bool(inputs[name]) for name in strategy.inputs}}
        moves = bdd.let(pair, self.safety)  # over the next outputs
        reached = moves & bdd.let(pair, self.goals[goal] & self.z_next)
        if reached != bdd.false:
            return self._pick(reached, (goal + 1) % len(self.goals))
        ranks = self.y[goal]
        rank = next((r for r, y in enumerate(ranks) if bdd.let(now, y) == bdd.true), None)
        if rank is None:
            raise NoMove(f"{show(state)} has no rank for goal {goal}")
        for lower in ranks[:rank]:
            into = moves & bdd.let(pair, bdd.let(self.to_next, lower))
            if into != bdd.false:
                return self._pick(into, goal)
        for i, x in enumerate(self.x[goal][rank]):
            if bdd.let(now, x) == bdd.true:
                stay = moves & bdd.let(pair, ~self.env_goals[i] & bdd.let(self.to_next, x))
                if stay != bdd.false:
                    return self._pick(stay, goal)
                break
        raise NoMove(f"no move from {show(state)} at goal {goal} for the next inputs {show(inputs)}")

    def _pick(self, u: Any, goal: int) -> Move:
        care = {f"{name}'" for name in self.strategy.outputs}
        values = self.bdd.pick(u, care_vars=care)
        assert values is not None
        return Move({name: values[f"{name}'"] for name in self.strategy.outputs}, goal)


def _union(bdd: Any, us: Sequence[Any]) -> Any:
    result = bdd.false
    for u in us:
        result |= u
    return result
