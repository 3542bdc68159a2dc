"""Goals met by doing nothing, and sentences that ask nothing: a GR(1) spec (after region encoding) in,
what the analysis finds out.

A conditional goal `[]<>(C -> R)` is met without the robot doing anything for it in two ways, each
decided by the solver, one solve each within `limits`:
- `environment`: C (without memories) the environment can keep false for ever, whatever the robot does
  (the game where a robot bound by nothing must make C true infinitely often is unrealizable);
- `robot`: C names the robot's own propositions (actions, customs, memories, `resynthesize`; not only
  where it is) and the robot still wins with the goal replaced by `[]<>!C` and R forbidden where C
  holds or held a step before (`C -> !R'` and `!(C' & R')` added to its safety): it keeps C false, or
  waits for it to become false.
A goal whose solve a limit stopped is not reported. `always_true` finds each sentence true at every
step where the region bits name regions (it enumerates values and solves nothing). The explain
emitters print what this finds (`backends/explain.py`) and solve nothing themselves;
`backends/vacuity_warnings.py` gives both as compile's located warnings.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Literal

from hindsight.compiler import gr1

if TYPE_CHECKING:
    from hindsight.backends.solver.limits import Limits

# Memory propositions of the robot and, for assumptions over sensor events, of the environment.
MEMORY_KINDS = frozenset({"memory", "env_memory"})

# Who makes the goal ask nothing: the environment keeps its condition false, or the robot meets all
# its goals without ever meeting this one's requirement.
Kind = Literal["environment", "robot"]


@dataclass(frozen=True, slots=True)
class VacuousGoal:
    """A system goal (its index in sys_liveness) met whenever its condition is false, and why."""

    goal: int
    condition: gr1.Formula
    kind: Kind = "environment"


def find_vacuous_goals(spec: gr1.Spec, limits: Limits | None = None) -> tuple[VacuousGoal, ...]:
    """Return each goal `C -> R` met by doing nothing: C (without memories) that the environment can keep
    false for ever whatever the robot does, or C over the robot's propositions, where the robot wins
    without ever meeting R (`_met_without`)."""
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
        if not atoms or any(primed for _, primed in atoms):
            continue
        if any(name in memories for name, _ in gr1.atoms(formula.right)):
            continue  # `While C then R` and the "only once" forms: a memory of R met while C, as meant
        robots = [name for name, _ in atoms if name not in sensors]
        asked = bool(robots) and not robots_in_regions(spec, robots)  # where the robot is: not its doing
        try:
            if not any(name in memories for name, _ in atoms) and _environment_can_keep_false(
                spec, condition, limits
            ):
                found.append(VacuousGoal(number, condition, "environment"))
            elif asked and _met_without(spec, number, condition, formula.right, limits):
                found.append(VacuousGoal(number, condition, "robot"))
        except LimitExceeded:
            continue  # undecided within the limits: no warning rather than a wrong one
    return tuple(found)


def robots_in_regions(spec: gr1.Spec, names: list[str]) -> bool:
    """Tell whether any of the names is a region bit (a condition on where the robot is)."""
    return spec.regions is not None and any(name in spec.regions.bits for name in names)


def _environment_can_keep_false(spec: gr1.Spec, condition: gr1.Formula, limits: Limits | None) -> bool:
    """Tell whether even a robot bound by nothing cannot make `condition` true infinitely often."""
    from hindsight.backends.solver import Unrealizable, solve

    why = gr1.Provenance("sentence", note="the condition, infinitely often")
    game = replace(spec, sys_init=(), sys_safety=(), sys_liveness=(gr1.Conjunct(condition, why),))
    return isinstance(solve(game, strategy=False, limits=limits), Unrealizable)


def _met_without(
    spec: gr1.Spec, number: int, condition: gr1.Formula, requirement: gr1.Formula, limits: Limits | None
) -> bool:
    """Tell whether the robot wins the spec with goal `number` (`condition -> requirement`) replaced by
    `[]<>!condition`, never entering `requirement` where `condition` holds or held the step before: the
    goal never needs it (a memory in the condition that resets on arrival still counts as asked)."""
    from hindsight.backends.solver import Realizable, solve

    why = gr1.Provenance("sentence", note="the goal met without its requirement")
    goals = list(spec.sys_liveness)
    goals[number] = gr1.Conjunct(gr1.Not(condition), why)
    after = gr1.prime(requirement)
    never = (
        gr1.Conjunct(gr1.Implies(condition, gr1.Not(after)), why),
        gr1.Conjunct(gr1.Not(gr1.And((gr1.prime(condition), after))), why),
    )
    game = replace(spec, sys_safety=(*spec.sys_safety, *never), sys_liveness=tuple(goals))
    return isinstance(solve(game, strategy=False, limits=limits), Realizable)


# ---------------------------------------------------------------- sentences that ask nothing

# A sentence's conjuncts are checked by enumerating their variables, at most this many.
_MOST_ATOMS = 14

_RegionCodes = tuple[tuple[str, ...], list[dict[str, bool]]]


def always_true(spec: gr1.Spec) -> tuple[tuple[int, gr1.Conjunct], ...]:
    """Return (sentence index, first conjunct) for each sentence every conjunct of which holds in every
    pair of steps where the region bits name regions: such a sentence asks nothing."""
    parts: dict[int, list[gr1.Conjunct]] = {}
    parts_checked: tuple[gr1.Part, ...] = ("env_safety", "env_liveness", "sys_safety", "sys_liveness")
    for part in parts_checked:
        for conjunct in spec.part(part):
            if conjunct.provenance.sentence is not None and conjunct.provenance.origin in (
                "sentence",
                "quantifier",
            ):
                parts.setdefault(conjunct.provenance.sentence, []).append(conjunct)
    codes = _region_codes(spec)
    return tuple(
        (index, conjuncts[0])
        for index, conjuncts in sorted(parts.items())
        if all(_valid(c.formula, codes) for c in conjuncts)
    )


def _region_codes(spec: gr1.Spec) -> _RegionCodes:
    if spec.regions is None:
        return (), []
    from hindsight.compiler import maps

    bits = tuple(spec.regions.bits)
    return bits, [maps.code(spec.regions, name) for name in spec.regions.regions]


def _valid(formula: gr1.Formula, codes: _RegionCodes) -> bool:
    """Tell whether a formula is true on every pair of steps whose region bits name regions."""
    atoms = sorted(set(gr1.atoms(formula)))
    if len(atoms) > _MOST_ATOMS:
        return False
    bits, valid = codes
    for values in itertools.product((False, True), repeat=len(atoms)):
        given = dict(zip(atoms, values, strict=True))
        now = {name: value for (name, primed), value in given.items() if not primed}
        after = {name: value for (name, primed), value in given.items() if primed}
        if valid and not all(
            any(all(code[b] == step[b] for b in bits if b in step) for code in valid) for step in (now, after)
        ):
            continue  # the bits name no region: no run has these values
        if not gr1.evaluate(formula, now, after):
            return False
    return True
