"""validate_gr1: the GR(1) fragment rules, checked on the compiler's final output.

In: an encoded `gr1.Spec`. Out: the same spec. Each violation is a bug of an earlier pass (user errors
are reported before lowering), reported as `invalid-gr1` at the sentence the conjunct came from.
Rules (`Stay` is gone by type): every variable is declared; init has no next; safety has at most one level
of next and an environment safety primes inputs only; liveness reads the current step only.
"""

from __future__ import annotations

from hindsight.compiler import gr1
from hindsight.compiler.diagnostics import Diagnostics
from hindsight.compiler.errorcodes import INVALID_GR1
from hindsight.compiler.source import Source


def fragment_problems(spec: gr1.Spec, part: gr1.Part, conjunct: gr1.Conjunct) -> list[str]:
    """Return what is wrong with one conjunct of a part (empty when it is in the fragment)."""
    declared = {v.name: v for v in spec.variables}
    problems: list[str] = []
    formula = conjunct.formula
    for name, primed in gr1.atoms(formula):
        variable = declared.get(name)
        if variable is None:
            problems.append(f"undeclared variable '{name}'")
        elif primed and part == "env_safety" and not variable.is_input:
            problems.append(f"an environment safety reads the next value of output '{name}'")
    depth = gr1.next_depth(formula)
    if part.endswith("_init") and depth > 0:
        problems.append("an initial condition reads the next step")
    if part.endswith("_safety") and depth > 1:
        problems.append("a safety nests next")
    if part.endswith("_liveness") and depth > 0:
        problems.append("a liveness reads the next step")
    return sorted(set(problems))


def validate_gr1(spec: gr1.Spec, source: Source, diagnostics: Diagnostics) -> gr1.Spec:
    """Report every conjunct outside the GR(1) fragment."""
    for part in gr1.PARTS:
        for conjunct in spec.part(part):
            for problem in fragment_problems(spec, part, conjunct):
                diagnostics.error(
                    INVALID_GR1,
                    f"{part}: {problem} in '{gr1.show(conjunct.formula)}'",
                    source,
                    conjunct.provenance.span,
                    "this is a bug in Hindsight; please report it with the spec",
                )
    return spec
