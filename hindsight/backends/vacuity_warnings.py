"""Compile's warnings of goals met by doing nothing and sentences that ask nothing, located.

In: a GR(1) spec (after region encoding), its source, the solver's limits, and optionally the vacuous
goals already found. Out: `Diagnostic` warnings, `vacuous-goal` for each goal `backends/vacuity.py`
finds (the message and hint the explain report gives, `explain.goal_warnings`) and `asks-nothing` for
each sentence `vacuity.always_true` finds, at the sentence's span. Studio lists the same warnings.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from hindsight.backends.explain import goal_warnings
from hindsight.backends.vacuity import VacuousGoal, always_true, find_vacuous_goals
from hindsight.compiler import gr1
from hindsight.compiler.diagnostics import Diagnostic
from hindsight.compiler.errorcodes import ASKS_NOTHING, VACUOUS_GOAL

if TYPE_CHECKING:
    from hindsight.backends.solver.limits import Limits
    from hindsight.compiler.source import Source, Span


def vacuity_diagnostics(
    spec: gr1.Spec,
    source: Source | None,
    limits: Limits | None = None,
    vacuous: Sequence[VacuousGoal] | None = None,
) -> list[Diagnostic]:
    """Return the located warnings `hindsight compile` gives: goals met by doing nothing
    (`vacuous-goal`; `vacuous`, or those found within `limits`) and sentences that ask nothing
    (`asks-nothing`)."""
    found_goals = find_vacuous_goals(spec, limits) if vacuous is None else vacuous
    spans = _sentence_spans(spec)
    found: list[Diagnostic] = []
    for warning in goal_warnings(spec, found_goals):
        index = warning["sentence"] - 1 if warning["sentence"] is not None else None
        found.append(
            Diagnostic(
                "warning", VACUOUS_GOAL.code, warning["message"], source, spans.get(index), warning["hint"]
            )
        )
    for index, _ in always_true(spec):
        found.append(
            Diagnostic(
                "warning",
                ASKS_NOTHING.code,
                "this sentence is always true, so it asks nothing of the robot or the environment",
                source,
                spans.get(index),
                "a sentence true at every step constrains nothing; check what it should say (the robot is "
                "in one region at a time, so 'not (you are in a and you are in b)' always holds)",
            )
        )
    return found


def _sentence_spans(spec: gr1.Spec) -> dict[int | None, Span]:
    """Return each sentence's span, as its conjuncts' provenance gives it (the last one found)."""
    return {
        c.provenance.sentence: c.provenance.span
        for part in gr1.PARTS
        for c in spec.part(part)
        if c.provenance.span
    }
