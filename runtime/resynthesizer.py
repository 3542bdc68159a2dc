"""The re-synthesize action's low-level controller (thesis Algorithm 2, lines 4-9), as the run's hook.

In: the run's `Snapshot` (where the robot is, its outputs, sensors and goal, and the discovered region).
Out: the rewritten mission's GR(1) spec and its automaton, or None when the rewrite is refused or the
new mission is unrealizable. The mission is rewritten by `compiler.resynthesis.resynthesize_spec`
(map, group, initial state, goal order), solved by the bundled solver, and the automaton is checked by
the independent verifier before the robot may use it. Every attempt is kept in `steps`, for the
command line to write out and for the trace to explain.
"""

from __future__ import annotations

from dataclasses import dataclass

from backends.automaton import Automaton
from backends.solver import Realizable, solve
from backends.verifier.verify import verify
from compiler import gr1, resynthesis
from compiler.diagnostics import CompileError, render_all
from compiler.pipeline import Compilation
from compiler.source import Source
from runtime import run


@dataclass(frozen=True, slots=True)
class Step:
    """One re-synthesis: when, which region, the mission it produced and its automaton (or why not)."""

    time: float
    region: str
    sensor: str
    compilation: Compilation | None
    automaton: Automaton | None
    failure: str | None = None  # a rendered diagnostic or the solver's reason


class Resynthesizer:
    """The hook `runtime.run.run` calls; holds the mission as last rewritten (one per run)."""

    def __init__(self, compilation: Compilation, scenario_source: Source | None = None) -> None:
        self.compilation = compilation
        self.scenario_source = scenario_source  # where hidden regions are written: errors point there
        self.steps: list[Step] = []

    def __call__(self, snapshot: run.Snapshot) -> tuple[gr1.Spec, Automaton] | None:
        found = snapshot.discovery
        discovery = resynthesis.Discovery(found.region, found.sensor, self.scenario_source)
        state = resynthesis.Snapshot(snapshot.region, snapshot.outputs, snapshot.sensors, snapshot.goal)
        try:
            rewritten = resynthesis.resynthesize_spec(self.compilation, discovery, state)
        except CompileError as error:
            return self._refused(snapshot, None, render_all(error.diagnostics))
        result = solve(rewritten.spec)
        if not isinstance(result, Realizable) or result.automaton is None:
            reason = result.reason if not isinstance(result, Realizable) else "no automaton"
            return self._refused(snapshot, rewritten, f"unrealizable: {reason}")
        verdict = verify(result.automaton, rewritten.spec)
        if not verdict.ok:
            raise AssertionError(f"the solver's automaton fails verification: {verdict.problems[:3]}")
        self.compilation = rewritten
        self.steps.append(Step(snapshot.time, found.region.name, found.sensor, rewritten, result.automaton))
        return rewritten.spec, result.automaton

    def _refused(self, snapshot: run.Snapshot, rewritten: Compilation | None, why: str) -> None:
        found = snapshot.discovery
        self.steps.append(Step(snapshot.time, found.region.name, found.sensor, rewritten, None, why))
        return None
