"""How often a run met each of its goals: a trace and the specs it ran in, per-goal counts out.

A state event carries the goal the automaton pursues next (the thesis's gamma_r). When it changes from
j to k, goals j, j+1, ..., k-1 (cyclically) were met on that step, in the state the robot left: the
strategy advances past every goal that holds at once. A re-synthesis starts a new spec with its own
goal order, so goals are told apart by their text (sentence and quantifier member), which survives the
reordering. Given the automata the run executed, a goal `C -> R` met in a state where neither C nor R
holds is counted as vacuous, not as met (the classic `If C then visit R` is met whenever C is false).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from hindsight.backends.automaton import Automaton
from hindsight.compiler import gr1
from hindsight.runtime.run import Trace


@dataclass(frozen=True, slots=True)
class Tally:
    """A goal's text, how often the run met it, and how often only vacuously (its condition false)."""

    text: str
    met: int
    vacuous: int = 0


def goals_met(
    trace: Trace,
    specs: Sequence[gr1.Spec],
    describe: Callable[[gr1.Spec], list[str]],
    automata: Sequence[Automaton] = (),
) -> list[Tally]:
    """Return a tally for the goals of the last spec, then any others, in goal order.

    `specs[0]` is the spec the run started with and `specs[k]` the one its k-th re-synthesis made;
    `automata[k]`, when given, is the automaton that ran `specs[k]` (the state events name its states).
    """
    met: dict[str, int] = {}
    vacuous: dict[str, int] = {}
    for spec in specs:
        for text in describe(spec):
            met.setdefault(text, 0)
            vacuous.setdefault(text, 0)
    segment, previous, left = 0, None, None
    for event in trace.events:
        if event.kind == "resynthesis":
            segment, previous, left = segment + 1, None, None
            continue
        if event.kind != "state" or segment >= len(specs):
            continue
        goal = int(event.detail["goal"])  # type: ignore[arg-type]
        texts = describe(specs[segment])
        if previous is not None and goal != previous and texts:
            values = _values(automata, segment, left)
            j = previous
            while j != goal:
                counts = vacuous if _vacuous(specs[segment].sys_liveness[j].formula, values) else met
                counts[texts[j]] += 1
                j = (j + 1) % len(texts)
        previous = goal
        state = event.detail.get("state")
        left = state if isinstance(state, int) else None
    last = describe(specs[-1]) if specs else []
    ordered = [Tally(text, met[text], vacuous[text]) for text in last]
    return ordered + [Tally(text, n, vacuous[text]) for text, n in met.items() if text not in last]


def _values(automata: Sequence[Automaton], segment: int, state: int | None) -> dict[str, bool] | None:
    if segment >= len(automata) or state is None or not 0 <= state < len(automata[segment].states):
        return None
    automaton = automata[segment]
    return automaton.valuation(automaton.states[state])


def _vacuous(goal: gr1.Formula, values: dict[str, bool] | None) -> bool:
    """Tell whether an implication goal held only because its condition was false in that state (a
    state that meets its requirement meets it, also once the memory in its condition has reset)."""
    if values is None or not isinstance(goal, gr1.Implies):
        return False
    return not gr1.evaluate(goal.left, values, values) and not gr1.evaluate(goal.right, values, values)
