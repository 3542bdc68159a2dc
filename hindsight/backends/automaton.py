"""The automaton data type: an explicit strategy, as the solver produces it and the runtime runs it.

States carry their full valuation (inputs first, then outputs, in declaration order), the goal they
pursue (the thesis's gamma_r; LTLMoP's "rank") and their successors. `initial` lists the initial
states. The JSON schema that stores it is documented in docs/automaton.md.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal


@dataclass(frozen=True, slots=True)
class State:
    id: int
    values: tuple[bool, ...]  # aligned with Automaton.variables
    goal: int
    successors: tuple[int, ...]


@dataclass(frozen=True, slots=True)
class Automaton:
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    goals: tuple[str, ...]  # a readable description of each system goal, in goal order
    initial: tuple[int, ...]
    states: tuple[State, ...]  # states[i].id == i
    semantics: Literal["robotics", "standard"] = "robotics"

    @property
    def variables(self) -> tuple[str, ...]:
        return self.inputs + self.outputs

    def valuation(self, state: State) -> dict[str, bool]:
        """Return a state's values by variable name."""
        return dict(zip(self.variables, state.values, strict=True))
