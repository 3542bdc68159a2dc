"""What a run came to: its trace and the missions it ran in, the figures of its row out.

`summarize` is the one place that reads the runtime's tallies (`runtime.progress.goals_met`) and the
trace's events, so that a change in how the runtime counts goals changes the campaign's counts with it
and nothing else here. A goal is named as the `hindsight run` summary names it: its sentence, with
the quantifier member it stands for.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

from hindsight.backends.automaton import Automaton
from hindsight.compiler import gr1
from hindsight.runtime.progress import goal_texts
from hindsight.runtime.run import Trace


@dataclass(frozen=True, slots=True)
class Goal:
    """One goal in one run: how often it was met, how often only vacuously, when first met (or None)."""

    text: str
    met: int
    vacuous: int
    first: float | None


@dataclass(frozen=True, slots=True)
class Outcome:
    """The figures of one run (simulated, so the same on every machine)."""

    goals: tuple[Goal, ...]
    violations: int
    stuck: bool
    resyntheses: int  # succeeded
    refused: int  # re-syntheses refused (unrealizable, or the region could not join the map)
    discoveries: int
    end: str


def summarize(trace: Trace, specs: Sequence[gr1.Spec], automata: Sequence[Automaton]) -> Outcome:
    """Return the run's figures; `specs[k]`/`automata[k]` are those its k-th re-synthesis made (0: first)."""
    from hindsight.runtime.progress import goals_met

    describe = goal_texts

    tallies = goals_met(trace, specs, describe, automata)
    goals = []
    for tally in tallies:
        first = None
        if tally.met:  # the shortest prefix of the trace in which the goal is met: its time
            low, high = 1, len(trace.events)
            while low < high:
                middle = (low + high) // 2
                prefix = dataclasses.replace(trace, events=trace.events[:middle])
                counts = {t.text: t.met for t in goals_met(prefix, specs, describe, automata)}
                low, high = (middle + 1, high) if counts.get(tally.text, 0) == 0 else (low, middle)
            first = trace.events[low - 1].t
        goals.append(Goal(tally.text, tally.met, tally.vacuous, first))
    kinds = [event.kind for event in trace.events]
    return Outcome(
        goals=tuple(goals),
        violations=kinds.count("violation"),
        stuck="stuck" in kinds,
        resyntheses=kinds.count("resynthesis"),
        refused=kinds.count("resynthesis-failed"),
        discoveries=kinds.count("discovery"),
        end=trace.end,
    )
