"""Run the passes again on a compiled spec and check each output in its own language (`compile --check`).

In: a spec's source and its successful `Compilation`. Out: a list of problems, each a sentence about a
bug in Hindsight (never in the spec): a pass that reports an error the first run did not, an output
that fails its language's validator (the name check for the surface program, the GR(1) fragment rules
once regions are encoded), or a dump that differs from the first run's (the passes are pure).
"""

from __future__ import annotations

from hindsight.compiler import files, gr1
from hindsight.compiler import syntax as s
from hindsight.compiler.diagnostics import Diagnostics
from hindsight.compiler.passes.check_names import check_names
from hindsight.compiler.passes.validate_gr1 import fragment_problems
from hindsight.compiler.pipeline import (
    PASSES,
    Checked,
    Compilation,
    Desugared,
    Encoded,
    Expanded,
    Lowered,
    Parsed,
    ReadFile,
    Stage,
    Validated,
    dump_stage,
)
from hindsight.compiler.source import Source


def recheck_passes(source: Source, compilation: Compilation, read: ReadFile | None = None) -> list[str]:
    """Re-run the passes one by one, validating each output and comparing it with the first run's dump."""
    reader = read if read is not None else files.read_referenced
    problems: list[str] = []
    dumps = dict(compilation.dumps)
    diagnostics = Diagnostics()
    stage: Stage = source
    for entry in PASSES:
        stage = entry.step(stage, diagnostics, reader)
        if diagnostics.has_errors:
            return [f"after {entry.name}: the second run reported errors the first did not"]
        problems += [f"after {entry.name}: {problem}" for problem in validate_stage(stage)]
        if dump_stage(stage) != dumps.get(entry.name):
            problems.append(f"after {entry.name}: the dump differs between two runs")
    return problems


def validate_stage(stage: Stage) -> list[str]:
    """Return what is wrong with one pass's output in its own language."""
    match stage:
        case Parsed(unit, syntax) | Checked(unit, syntax):
            return _name_problems(syntax, unit.regions)
        case Expanded(unit, spec):
            return _name_problems(spec, unit.regions)
        case Desugared() | Lowered():
            return []  # no validator of their own yet (the IR's names are the expanded program's)
        case Encoded(_, spec) | Validated(_, spec):
            return _fragment_problems(spec)
    return []


def _name_problems(syntax: s.Spec, regions: tuple[str, ...]) -> list[str]:
    again = Diagnostics()
    check_names(syntax, regions, again)
    return [
        f"name check fails: {item.code}: {item.message}" for item in again.items if item.severity == "error"
    ]


def _fragment_problems(spec: gr1.Spec) -> list[str]:
    return [
        f"{part}: {problem} in '{gr1.show(conjunct.formula)}'"
        for part in gr1.PARTS
        for conjunct in spec.part(part)
        for problem in fragment_problems(spec, part, conjunct)
    ]
