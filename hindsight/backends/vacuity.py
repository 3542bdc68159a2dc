"""Goals the environment can void: a GR(1) spec (after region encoding) in, the vacuous goals out.

A conditional goal `[]<>(C -> R)` whose condition C (over sensors) the environment can keep false for
ever is met without the robot doing anything. Whether it can is decided by the solver, on the game
where a robot bound by nothing must make C true infinitely often: one solve per such goal, each
within `limits`. A goal whose solve a limit stopped is not reported. The explain emitters print what
this finds (`backends/explain.py`); they solve nothing themselves.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

from hindsight.compiler import gr1

if TYPE_CHECKING:
    from hindsight.backends.solver.limits import Limits

# Memory propositions of the robot and, for assumptions over sensor events, of the environment.
MEMORY_KINDS = frozenset({"memory", "env_memory"})


@dataclass(frozen=True, slots=True)
class VacuousGoal:
    """A system goal (its index in sys_liveness) met whenever its sensor condition is false."""

    goal: int
    condition: gr1.Formula


def find_vacuous_goals(spec: gr1.Spec, limits: Limits | None = None) -> tuple[VacuousGoal, ...]:
    """Return each goal `C -> R` whose sensor condition C the environment can keep false for ever."""
    from hindsight.backends.solver.limits import LimitExceeded

    sensors = {v.name for v in spec.variables if v.kind == "sensor"}
    memories = {v.name for v in spec.variables if v.kind in MEMORY_KINDS}
    found = []
    for number, conjunct in enumerate(spec.sys_liveness):
        formula = conjunct.formula
        if not isinstance(formula, gr1.Implies):
            continue
        condition = formula.left
        atoms = set(gr1.atoms(condition))
        if not atoms or any(primed or name not in sensors for name, primed in atoms):
            continue
        if any(name in memories for name, _ in gr1.atoms(formula.right)):
            continue  # `While C then R` and the "only once" forms: a memory of R met while C, as meant
        try:
            if _environment_can_keep_false(spec, condition, limits):
                found.append(VacuousGoal(number, condition))
        except LimitExceeded:
            continue  # undecided within the limits: no warning rather than a wrong one
    return tuple(found)


def _environment_can_keep_false(spec: gr1.Spec, condition: gr1.Formula, limits: Limits | None) -> bool:
    """Tell whether even a robot bound by nothing cannot make `condition` true infinitely often."""
    from hindsight.backends.solver import Unrealizable, solve

    why = gr1.Provenance("sentence", note="the condition, infinitely often")
    game = replace(spec, sys_init=(), sys_safety=(), sys_liveness=(gr1.Conjunct(condition, why),))
    return isinstance(solve(game, strategy=False, limits=limits), Unrealizable)
