"""Step a symbolic strategy: given the current state and the next inputs, return the next outputs.

In: a `SymbolicStrategy` (backends/symbolic_json.py). Out: a `SymbolicController` whose `initial`
lists start states and whose `step` answers the environment's next inputs with the strategy's one
move: the next outputs and the next goal. The DAG is rebuilt in a BDD manager of its own; each step
is one cofactor and one pick, so a controller of a strategy too large to list explicitly (cinderella
14x6: hundreds of millions of transitions) runs in microseconds to milliseconds a step.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from hindsight.backends.symbolic_json import SymbolicStrategy


class NoMove(ValueError):
    """The state lies outside the strategy's invariant, or the strategy has no move for the next inputs.

    The moves for next inputs that env_safety forbids are unspecified (docs/automaton.md): the
    controller does not know env_safety, so such inputs may get a move or NoMove."""


@dataclass(frozen=True, slots=True)
class Move:
    outputs: dict[str, bool]  # the next outputs, by name
    goal: int  # the goal pursued from the next state


def rebuild(strategy: SymbolicStrategy) -> tuple[Any, dict[str, Any]]:
    """Return a manager of its own holding the file's variables in the file's order (reordering off)
    and the file's roots rebuilt in it (node k + 2 is `if variable then high else low`)."""
    from hindsight.backends.solver import engine

    bdd = engine.new_manager(len(strategy.variables))
    for k in strategy.order:
        bdd.declare(strategy.variables[k])
    bdd.configure(reordering=False)
    built: list[Any] = [bdd.false, bdd.true]
    literals = [bdd.var(name) for name in strategy.variables]
    for var, low, high in strategy.nodes:
        built.append(bdd.ite(literals[var], built[high], built[low]))
    return bdd, {name: built[index] for name, index in strategy.roots}


class SymbolicController:
    """A symbolic strategy rebuilt as BDDs, to be stepped one environment move at a time."""

    def __init__(self, strategy: SymbolicStrategy) -> None:
        self.strategy = strategy
        self.bdd, roots = rebuild(strategy)
        self.init, self.invariant, self.moves = roots["init"], roots["invariant"], roots["strategy"]
        self.bits = strategy.goal_bits

    def _counter(self, goal: int, primed: bool = False) -> dict[str, bool]:
        width = len(self.bits)
        return {
            (f"{name}'" if primed else name): bool(goal >> (width - 1 - k) & 1)
            for k, name in enumerate(self.bits)
        }

    def _goal(self, values: Mapping[str, bool], primed: bool = False) -> int:
        width = len(self.bits)
        return sum(values[f"{b}'" if primed else b] << (width - 1 - k) for k, b in enumerate(self.bits))

    def initial(self, limit: int = 1000) -> list[tuple[dict[str, bool], int]]:
        """Return up to `limit` initial states (valuation of inputs and outputs, goal), in CUDD's order."""
        names = set(self.strategy.inputs + self.strategy.outputs + self.bits)
        found = []
        for values in self.bdd.pick_iter(self.init, care_vars=names):
            state = {name: values[name] for name in self.strategy.inputs + self.strategy.outputs}
            found.append((state, self._goal(values)))
            if len(found) >= limit:
                break
        return found

    def step(self, state: Mapping[str, bool], goal: int, inputs: Mapping[str, bool]) -> Move:
        """Return the strategy's move from (state, goal) when the environment gives `inputs` next."""
        strategy = self.strategy
        assignment = {name: bool(state[name]) for name in strategy.inputs + strategy.outputs}
        assignment.update(self._counter(goal))
        if self.bdd.let(assignment, self.invariant) == self.bdd.false:  # the moves say nothing there
            raise NoMove(f"{show(state)} at goal {goal} lies outside the strategy's invariant")
        assignment.update({f"{name}'": bool(inputs[name]) for name in strategy.inputs})
        u = self.bdd.let(assignment, self.moves)
        if u == self.bdd.false:
            raise NoMove(f"no move from {show(state)} at goal {goal} for the next inputs {show(inputs)}")
        care = {f"{name}'" for name in strategy.outputs + self.bits}
        values = self.bdd.pick(u, care_vars=care)
        assert values is not None
        outputs = {name: values[f"{name}'"] for name in strategy.outputs}
        return Move(outputs, self._goal(values, primed=True))


def show(values: Mapping[str, bool]) -> str:
    return "{" + ", ".join(f"{name}={int(value)}" for name, value in values.items()) + "}"
