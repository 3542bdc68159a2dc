"""The re-synthesize action's low-level controller (thesis Algorithm 2, lines 4-9), as the run's hook.

In: the run's `Request` (the `Snapshot` of where the robot is: outputs, sensors, goal; the `Discovery`).
Out: the rewritten mission's GR(1) spec and its automaton, or a `run.Refusal` when the rewrite is
refused (the rendered diagnostic) or the new mission is unrealizable (with the diagnosis `hindsight
explain` gives: the core and the environment's play-out). The mission is rewritten by
`compiler.resynthesis.resynthesize_spec` (map, group, initial state, goal order), then solved and
checked by the independent verifier before the robot may use it (`backends.synthesis.synthesize_verified`).
Every attempt is kept in `steps`, for the command line to write out and for the trace to explain.
"""

from __future__ import annotations

from dataclasses import dataclass

from hindsight.backends.automaton import Automaton
from hindsight.backends.solver.limits import LimitExceeded, Limits
from hindsight.backends.synthesis import Unrealized, synthesize_verified
from hindsight.compiler import gr1, resynthesis
from hindsight.compiler.diagnostics import CompileError, render_all
from hindsight.compiler.pipeline import Compilation
from hindsight.compiler.source import Source
from hindsight.runtime import run


@dataclass(frozen=True, slots=True)
class Step:
    """One re-synthesis: when, which region, the mission it produced and its automaton (or why not)."""

    time: float
    region: str
    sensor: str
    compilation: Compilation | None
    automaton: Automaton | None
    failure: str | None = None  # a rendered diagnostic or the solver's reason
    explanation: str | None = None  # why it is unrealizable (docs/diagnosis.md), or the diagnostic


class Resynthesizer:
    """The hook `runtime.run.run` calls; holds the mission as last rewritten (one per run)."""

    def __init__(
        self, compilation: Compilation, scenario_source: Source | None = None, *, limits: Limits | None = None
    ) -> None:
        self.compilation = compilation
        self.limits = limits  # bound each re-synthesis; one stopped by a limit is refused
        self.scenario_source = scenario_source  # where hidden regions are written: errors point there
        self.steps: list[Step] = []

    def __call__(self, request: run.Request) -> tuple[gr1.Spec, Automaton] | run.Refusal:
        found = request.discovery
        try:
            rewritten = resynthesis.resynthesize_spec(self.compilation, found, request.snapshot)
        except CompileError as error:
            rendered = render_all(error.diagnostics)
            return self._refused(request, None, rendered, rendered)
        try:
            result = synthesize_verified(
                rewritten.spec, source_path=rewritten.unit.source.path, limits=self.limits
            )
        except LimitExceeded as stopped:
            return self._refused(request, rewritten, str(stopped))
        if isinstance(result, Unrealized):
            text = result.explanation.text if result.explanation is not None else ""
            return self._refused(request, rewritten, f"unrealizable: {result.reason}", text)
        assert result.automaton is not None, "a strategy was asked for"
        self.compilation = rewritten
        self.steps.append(Step(request.time, found.region.name, found.sensor, rewritten, result.automaton))
        return rewritten.spec, result.automaton

    def _refused(
        self, request: run.Request, rewritten: Compilation | None, why: str, explanation: str = ""
    ) -> run.Refusal:
        found = request.discovery
        step = Step(request.time, found.region.name, found.sensor, rewritten, None, why, explanation or None)
        self.steps.append(step)
        return run.Refusal(why, explanation)
