"""How often a run met each of its goals: a trace and the specs it ran in, per-goal counts out.

A state event carries the goal the automaton pursues next (the thesis's gamma_r). When it changes from
j to k, goals j, j+1, ..., k-1 (cyclically) were met on that step; the strategy advances past every
goal that holds at once. A re-synthesis starts a new spec with its own goal order, so goals are told
apart by their text (sentence and quantifier member), which survives the reordering.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from compiler import gr1
from runtime.run import Trace


def goals_met(
    trace: Trace, specs: Sequence[gr1.Spec], describe: Callable[[gr1.Spec], list[str]]
) -> list[tuple[str, int]]:
    """Return (goal text, times met) for the goals of the last spec, then any others, in goal order.

    `specs[0]` is the spec the run started with and `specs[k]` the one its k-th re-synthesis made.
    """
    counts: dict[str, int] = {}
    for spec in specs:
        for text in describe(spec):
            counts.setdefault(text, 0)
    segment, previous = 0, None
    for event in trace.events:
        if event.kind == "resynthesis":
            segment, previous = segment + 1, None
            continue
        if event.kind != "state" or segment >= len(specs):
            continue
        goal = int(event.detail["goal"])  # type: ignore[arg-type]
        texts = describe(specs[segment])
        if previous is not None and goal != previous and texts:
            j = previous
            while j != goal:
                counts[texts[j]] += 1
                j = (j + 1) % len(texts)
        previous = goal
    last = describe(specs[-1]) if specs else []
    ordered = [(text, counts[text]) for text in last]
    return ordered + [(text, n) for text, n in counts.items() if text not in last]
