"""Self-checks behind `hindsight compile --check`: the outputs of every pass and every reader agree.

In: a spec's (or an LTLMoP project's) source and its successful `Compilation`. Out: a list of
problems, each a sentence about a bug in Hindsight (never in the spec). The passes run again through
`compiler.recheck` (each output validated in its language, each dump the same as the first run's; an
LTLMoP project is translated twice first); here the backends' round trips: the GR(1) text reads back
to the same spec, and the slugsin file reads back to equivalent formulas (compared on BDDs).
"""

from __future__ import annotations

from typing import Any, assert_never

from hindsight.compiler import files, gr1
from hindsight.compiler.diagnostics import Diagnostics
from hindsight.compiler.ltlmop.project import compile_project, is_ltlmop_spec, translate_project
from hindsight.compiler.pipeline import Compilation
from hindsight.compiler.recheck import recheck_passes, validate_stage
from hindsight.compiler.source import Source


def check_compilation(source: Source, compilation: Compilation) -> list[str]:
    """Return every disagreement between passes, dumps and readers (empty when all agree)."""
    if is_ltlmop_spec(source.text):
        problems = check_project(source, compilation)
    else:
        problems = recheck_passes(source, compilation)
    problems += check_gr1_text(compilation.spec)
    problems += check_slugsin(compilation.spec)
    return problems


def check_project(source: Source, compilation: Compilation) -> list[str]:
    """Check an LTLMoP project's compilation: the same translation twice, then the passes on it again.

    Structured English: the passes re-run on the translated mission (as for a mission). Raw LTL: every
    stage validated in its language, and a second compilation of the project gives the same dumps."""
    translations = [translate_project(source, files.read_referenced, Diagnostics()) for _ in range(2)]
    first, second = translations
    if first is None or second is None:
        return ["the LTLMoP project no longer translates on a second run"]
    problems = []
    if (first.source.text, first.imported.map_text, first.imported.report) != (
        second.source.text,
        second.imported.map_text,
        second.imported.report,
    ):
        problems.append("the LTLMoP translation differs between two runs")
    if first.imported.formulas is None:
        return problems + recheck_passes(first.source, compilation, first.read)
    problems += [problem for stage in compilation.stages for problem in validate_stage(stage)]
    if compile_project(source).dumps != compilation.dumps:
        problems.append("a second compilation of the raw LTL project gives different dumps")
    return problems


def check_gr1_text(spec: gr1.Spec) -> list[str]:
    """Emit the spec as GR(1) text and read it back: every field must come back equal."""
    from hindsight.backends.gr1_text import emit_gr1, read_gr1

    text = emit_gr1(spec)
    try:
        again = read_gr1(text, f"{spec.name}.gr1")
    except Exception as error:  # any failure of our own reader is the finding
        return [f"the emitted GR(1) text does not read back: {type(error).__name__}: {error}"]
    return [
        f"GR(1) text round trip changes '{field}'"
        for field in spec.__dataclass_fields__
        if getattr(spec, field) != getattr(again, field)
    ]


def check_slugsin(spec: gr1.Spec) -> list[str]:
    """Emit the spec as slugsin and read it back: same variables, equivalent conjuncts part by part."""
    from hindsight.backends.slugsin import emit_slugsin, read_slugsin

    try:
        again = read_slugsin(emit_slugsin(spec), f"{spec.name}.slugsin")
    except Exception as error:  # any failure of our own reader is the finding
        return [f"the emitted slugsin does not read back: {type(error).__name__}: {error}"]
    problems = []
    if again.inputs != spec.inputs:
        problems.append(f"slugsin round trip changes the inputs: {spec.inputs} -> {again.inputs}")
    if again.outputs != spec.outputs:
        problems.append(f"slugsin round trip changes the outputs: {spec.outputs} -> {again.outputs}")
    equivalent = _Equivalence(spec.inputs + spec.outputs)
    for part in gr1.PARTS:
        ours = [c.formula for c in spec.part(part)]
        theirs = [c.formula for c in again.part(part)]
        if not ours and theirs in ([], [gr1.TRUE]):
            continue  # an empty part is written as no line or as the single conjunct `1`
        if len(ours) != len(theirs):
            problems.append(f"slugsin round trip: {part} has {len(theirs)} conjuncts, not {len(ours)}")
            continue
        for index, (mine, read) in enumerate(zip(ours, theirs, strict=True)):
            if not equivalent(mine, read):
                problems.append(
                    f"slugsin round trip: {part}[{index}] '{gr1.show(mine)}' came back as '{gr1.show(read)}'"
                )
    return problems


class _Equivalence:
    """Decide whether two formulas over the same variables (now and next) are equivalent, on BDDs."""

    def __init__(self, names: tuple[str, ...]) -> None:
        from dd import autoref

        self.bdd = autoref.BDD()
        self.bdd.declare(*[f"{name}{suffix}" for name in names for suffix in ("", "@next")])

    def __call__(self, left: gr1.Formula, right: gr1.Formula) -> bool:
        return bool(self._build(left, False) == self._build(right, False))

    def _build(self, formula: gr1.Formula, primed: bool) -> Any:
        bdd = self.bdd
        match formula:
            case gr1.Const(value):
                return bdd.true if value else bdd.false
            case gr1.Var(name):
                return bdd.var(f"{name}@next" if primed else name)
            case gr1.Next(arg):
                return self._build(arg, True)
            case gr1.Not(arg):
                return ~self._build(arg, primed)
            case gr1.And(args):
                result = bdd.true
                for arg in args:
                    result &= self._build(arg, primed)
                return result
            case gr1.Or(args):
                result = bdd.false
                for arg in args:
                    result |= self._build(arg, primed)
                return result
            case gr1.Implies(left, right):
                return ~self._build(left, primed) | self._build(right, primed)
            case gr1.Iff(left, right):
                return self._build(left, primed).equiv(self._build(right, primed))
            case _:
                assert_never(formula)
