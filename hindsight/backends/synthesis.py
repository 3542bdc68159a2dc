"""Synthesize a verified controller: solve, check the automaton independently, explain a failure.

In: a compiled `gr1.Spec`. Out: `Verified` (the solver's automaton, checked by `backends.verifier`
before anyone may run it; None when only realizability was asked) or `Unrealized` (the solver's
reason and, when asked, the diagnosis as text for the user and JSON for `x.diagnosis.json`). The one
place `hindsight synth`, `hindsight run` and the runtime's re-synthesis go through. An automaton
that fails verification is a bug in Hindsight, raised as `VerificationError`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from hindsight.backends.solver import Realizable, SolveStatistics, solve
from hindsight.compiler import gr1

if TYPE_CHECKING:  # the automaton classes load with the strategy, not at start-up
    from hindsight.backends.automaton import Automaton


@dataclass(frozen=True, slots=True)
class Verified:
    """A realizable verdict whose automaton (if any) the independent verifier accepted."""

    automaton: Automaton | None  # None when only realizability was asked
    statistics: SolveStatistics


@dataclass(frozen=True, slots=True)
class Explanation:
    """The diagnosis of an unrealizable spec, as text and as JSON."""

    text: str  # what the user reads (docs/diagnosis.md)
    json: str  # the x.diagnosis.json file


@dataclass(frozen=True, slots=True)
class Unrealized:
    """An unrealizable verdict, with its explanation when one was asked."""

    reason: str
    explanation: Explanation | None  # None when no explanation was asked
    statistics: SolveStatistics


Synthesis = Verified | Unrealized


class VerificationError(AssertionError):
    """The solver's automaton does not realize its spec: a bug in Hindsight, never in the spec."""


def synthesize_verified(
    spec: gr1.Spec,
    *,
    strategy: bool = True,
    explain: bool = True,
    source_path: str | None = None,
    **solver_options: Any,
) -> Synthesis:
    """Solve a spec; verify its automaton, or explain why it is unrealizable (with `explain`).

    `solver_options` go to `backends.solver.solve` unchanged (`reorder=`, `limits=`, `progress=`).
    """
    result = solve(spec, strategy=strategy, **solver_options)
    if not isinstance(result, Realizable):
        explanation = None
        if explain:
            from hindsight.backends.diagnosis_report import explain_unrealizable

            text, data = explain_unrealizable(spec, source_path)  # never raises (docs/diagnosis.md)
            explanation = Explanation(text, data)
        return Unrealized(result.reason, explanation, result.statistics)
    if result.automaton is not None:
        from hindsight.backends.verifier.verify import verify

        verdict = verify(result.automaton, spec)
        if not verdict.ok:
            raise VerificationError(f"the solver's automaton fails verification: {verdict.problems[:3]}")
    return Verified(result.automaton, result.statistics)
