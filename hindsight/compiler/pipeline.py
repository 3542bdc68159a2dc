"""The pipeline: the ordered chain of passes from a spec file to a validated GR(1) spec.

    Source --parse--> Parsed --check_names--> Checked --expand_groups--> Expanded
           --desugar_memory--> Desugared --lower_to_gr1 (+ collect_resynthesis)--> Lowered
           --encode_regions--> Encoded --validate_gr1--> Validated

Each stage is a typed value: the compilation `Unit` (the spec's source and the map its header names,
read by parse: the only I/O, with the folder listing for a close name when the map is missing) and
the program in that stage's language (`syntax`, `expanded`, `ir`, `lowered`, `gr1`). `CHAIN` states the
chain, and mypy checks that each pass takes what the one before it gives. The pipeline stops before
the next pass when a pass reported an error, and keeps each pass's output, printed as a span-free dump
only when asked (`--dump-after`, the golden files).
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Generic, NamedTuple, TypeAlias, TypeVar, assert_never

from hindsight.compiler import expanded, files, gr1, ir, lowered, map_reader, maps
from hindsight.compiler import syntax as s
from hindsight.compiler.diagnostics import CompileError, Diagnostic, Diagnostics
from hindsight.compiler.errorcodes import EMPTY_MISSION, FILE_TOO_LARGE, MAP_NOT_FOUND, PATH_OUTSIDE_ROOT
from hindsight.compiler.parse import parse
from hindsight.compiler.passes.check_names import check_names
from hindsight.compiler.passes.collect_resynthesis import collect_resynthesis
from hindsight.compiler.passes.desugar_memory import desugar_memory
from hindsight.compiler.passes.encode_regions import encode_regions
from hindsight.compiler.passes.expand_groups import expand_groups
from hindsight.compiler.passes.fastslow import add_intermediate_safety
from hindsight.compiler.passes.lower_to_gr1 import lower_to_gr1
from hindsight.compiler.passes.validate_gr1 import validate_gr1
from hindsight.compiler.source import Source, Span

# ---------------------------------------------------------------- the stages


@dataclass(frozen=True, slots=True)
class Unit:
    """The compilation unit: the spec's source and the map its header names (None: it names none)."""

    source: Source
    world: maps.Map | None

    @property
    def regions(self) -> tuple[str, ...]:
        return self.world.names if self.world is not None else ()


@dataclass(frozen=True, slots=True)
class Parsed:
    unit: Unit
    syntax: s.Spec


@dataclass(frozen=True, slots=True)
class Checked:
    """The surface program once every name is known and fits its phrase."""

    unit: Unit
    syntax: s.Spec


@dataclass(frozen=True, slots=True)
class Expanded:
    unit: Unit
    spec: expanded.Spec


@dataclass(frozen=True, slots=True)
class Desugared:
    unit: Unit
    spec: ir.Spec


@dataclass(frozen=True, slots=True)
class Lowered:
    unit: Unit
    spec: lowered.Spec
    encoding: s.Encoding  # the header's region encoding, for encode_regions
    fastslow: bool = False  # the header's fastslow: encode_regions adds the moment before the motion


@dataclass(frozen=True, slots=True)
class Encoded:
    unit: Unit
    spec: gr1.Spec


@dataclass(frozen=True, slots=True)
class Validated:
    unit: Unit
    spec: gr1.Spec


Stage: TypeAlias = Source | Parsed | Checked | Expanded | Desugared | Lowered | Encoded | Validated
Output: TypeAlias = Stage | str  # what a pass gave: a stage, printed on demand, or its dump's text
ReadFile = Callable[[Path], str]

# ---------------------------------------------------------------- the passes on stages


def _parse(source: Source, diagnostics: Diagnostics, read: ReadFile) -> Parsed:
    spec = parse(source, diagnostics)
    if not spec.sentences and not diagnostics.has_errors:
        _warn_empty_mission(source, diagnostics)
    return Parsed(Unit(source, _load_map(spec, diagnostics, read)), spec)


def _warn_empty_mission(source: Source, diagnostics: Diagnostics) -> None:
    """A header and no sentences: it compiles, but asks nothing of the robot (an empty file is an error)."""
    separator = re.search(r"^---[ \t]*$", source.text, flags=re.MULTILINE)
    start = separator.start() if separator is not None else 0
    diagnostics.warning(
        EMPTY_MISSION,
        "the mission has no sentences: it asks nothing of the robot, so any controller realizes it",
        source,
        Span(start, start + 3),
        "write the mission's sentences below the '---' line, for example 'Visit kitchen'",
    )


def _check_names(stage: Parsed, diagnostics: Diagnostics, read: ReadFile) -> Checked:
    return Checked(stage.unit, check_names(stage.syntax, stage.unit.regions, diagnostics))


def _expand_groups(stage: Checked, diagnostics: Diagnostics, read: ReadFile) -> Expanded:
    return Expanded(stage.unit, expand_groups(stage.syntax, diagnostics, stage.unit.world))


def _desugar_memory(stage: Expanded, diagnostics: Diagnostics, read: ReadFile) -> Desugared:
    return Desugared(stage.unit, desugar_memory(stage.spec, diagnostics))


def _lower_to_gr1(stage: Desugared, diagnostics: Diagnostics, read: ReadFile) -> Lowered:
    spec = lower_to_gr1(stage.spec, stage.unit.regions, diagnostics)
    rules = collect_resynthesis(stage.spec, diagnostics)
    header = stage.spec.header
    return Lowered(stage.unit, replace(spec, resynthesis=rules), header.encoding, header.fastslow)


def _encode_regions(stage: Lowered, diagnostics: Diagnostics, read: ReadFile) -> Encoded:
    spec = encode_regions(stage.spec, stage.unit.world, stage.encoding)
    # immediate actions need the region bits, so their safety comes with the encoding (fastslow.py)
    return Encoded(stage.unit, add_intermediate_safety(spec) if stage.fastslow else spec)


def _validate_gr1(stage: Encoded, diagnostics: Diagnostics, read: ReadFile) -> Validated:
    return Validated(stage.unit, validate_gr1(stage.spec, stage.unit.source, diagnostics))


# ---------------------------------------------------------------- the chain

In = TypeVar("In", bound=Stage)
Out = TypeVar("Out")
Step = Callable[[Any, Diagnostics, ReadFile], Stage]


class Pass(NamedTuple):
    """A named pass: `step` takes the stage the pass before it gives (`accepts`) to the next one."""

    name: str
    step: Step
    accepts: type


class Chain(Generic[Out]):
    """The passes so far and the type of the stage they end in; `then` adds one that takes that stage."""

    def __init__(self, passes: tuple[Pass, ...], ends_in: type[Out]) -> None:
        self.passes = passes
        self.ends_in = ends_in

    def then(self, name: str, step: Callable[[Out, Diagnostics, ReadFile], In], gives: type[In]) -> Chain[In]:
        return Chain((*self.passes, Pass(name, step, self.ends_in)), gives)


CHAIN = (
    Chain((), Source)
    .then("parse", _parse, Parsed)
    .then("check_names", _check_names, Checked)
    .then("expand_groups", _expand_groups, Expanded)
    .then("desugar_memory", _desugar_memory, Desugared)
    .then("lower_to_gr1", _lower_to_gr1, Lowered)
    .then("encode_regions", _encode_regions, Encoded)
    .then("validate_gr1", _validate_gr1, Validated)
)
PASSES: tuple[Pass, ...] = CHAIN.passes
PASS_NAMES = tuple(p.name for p in PASSES)


def dump_stage(stage: Stage) -> str:
    """Print the program as a stage holds it, span-free: the syntax tree, the IR, or the GR(1) spec."""
    match stage:
        case Source():
            return stage.text
        case Parsed(_, spec) | Checked(_, spec):
            return s.dump(spec) + "\n"
        case Expanded(_, spec):
            return s.dump(spec) + "\n"
        case Desugared(_, spec):
            return ir.dump(spec)
        case Lowered(_, spec):
            return lowered.dump(spec)
        case Encoded(_, spec) | Validated(_, spec):
            return gr1.dump(spec)
    assert_never(stage)


def run_passes(
    stage: Stage,
    diagnostics: Diagnostics,
    read: ReadFile,
    *,
    start: str = PASS_NAMES[0],
    stop_after: str | None = None,
) -> tuple[tuple[Stage, ...], tuple[tuple[str, Output], ...]]:
    """Run the passes from `start` (to `stop_after`) on the stage `start` takes.

    Return every stage reached and each pass's name with its output; raise CompileError when a pass
    reported an error.
    """
    stages: list[Stage] = []
    dumps: list[tuple[str, Output]] = []
    for name, step, accepts in PASSES[PASS_NAMES.index(start) :]:
        if not isinstance(stage, accepts):
            raise TypeError(f"{name} takes a {accepts.__name__} stage, not a {type(stage).__name__}")
        stage = step(stage, diagnostics, read)
        if diagnostics.has_errors:
            raise CompileError(diagnostics.items)
        stages.append(stage)
        dumps.append((name, stage))
        if name == stop_after:
            break
    return tuple(stages), tuple(dumps)


# ---------------------------------------------------------------- compiling


StageT = TypeVar("StageT", Parsed, Checked, Expanded, Desugared, Lowered, Encoded, Validated)


@dataclass(frozen=True, slots=True)
class Compilation:
    """A successful compilation: its unit, the GR(1) spec, each stage reached, each pass's output, the
    warnings."""

    unit: Unit
    spec: gr1.Spec
    stages: tuple[Stage, ...]
    outputs: tuple[tuple[str, Output], ...]  # (pass name, output), in pass order
    diagnostics: tuple[Diagnostic, ...]

    @property
    def dumps(self) -> tuple[tuple[str, str], ...]:
        """Return each pass's name and its output printed span-free (printed now, not at compile time)."""
        return tuple((name, out if isinstance(out, str) else dump_stage(out)) for name, out in self.outputs)

    def stage(self, kind: type[StageT]) -> StageT:
        """Return the stage of that kind (ValueError if the compilation stopped before it)."""
        for stage in self.stages:
            if isinstance(stage, kind):
                return stage
        raise ValueError(f"the compilation stopped before its {kind.__name__} stage")

    @property
    def lowered(self) -> lowered.Spec:
        """Return the spec as lower_to_gr1 left it (also for a compilation stopped after that pass)."""
        return self.stage(Lowered).spec


def compilation_of(
    stages: tuple[Stage, ...], dumps: tuple[tuple[str, Output], ...], diagnostics: Diagnostics, name: str
) -> Compilation:
    """Return the compilation a run of the passes reached, its GR(1) spec named `name`."""
    last = stages[-1]
    assert not isinstance(last, Source), "a run of the passes starts after its first stage"
    spec = replace(last.spec, name=name) if isinstance(last, Encoded | Validated) else gr1.Spec(())
    return Compilation(last.unit, spec, stages, dumps, diagnostics.items)


def compile_source(
    source: Source, read: ReadFile | None = None, *, stop_after: str | None = None
) -> Compilation:
    """Run the passes on a spec; raise CompileError with every diagnostic if one reports an error."""
    diagnostics = Diagnostics()
    reader = read if read is not None else _read_file
    stages, dumps = run_passes(source, diagnostics, reader, stop_after=stop_after)
    return compilation_of(stages, dumps, diagnostics, Path(source.path).stem)


def compile_file(path: str | Path) -> Compilation:
    """Read and compile a spec file (the map path in its header is relative to the spec).

    The spec is read within the size cap (compiler/files.py); a FileProblem (an OSError) is raised."""
    path = Path(path)
    return compile_source(Source(str(path), files.read_text(path, files.limits_from_environment())))


def _read_file(path: Path) -> str:
    """Read a file the spec refers to: within the size cap, and inside the root when one is set."""
    return files.read_text(path, files.limits_from_environment(), confined=True)


def _load_map(spec: s.Spec, diagnostics: Diagnostics, read: ReadFile) -> maps.Map | None:
    declared = spec.header.map
    if declared is None:
        return None
    path = Path(spec.source.path).parent / declared.name
    try:
        text = read(path)
    except files.FileProblem as problem:
        message = f"cannot read map '{declared.name}': {problem.message}"
        diagnostics.error(problem.code, message, spec.source, declared.span, _problem_hint(problem))
        return None
    except OSError as error:
        diagnostics.error(
            MAP_NOT_FOUND,
            f"cannot read map '{declared.name}': {error.strerror or error}",
            spec.source,
            declared.span,
            _map_hint(path, declared.name),
        )
        return None
    return map_reader.load_map(Source(str(path), text), diagnostics)


def _problem_hint(problem: files.FileProblem) -> str:
    if problem.code == PATH_OUTSIDE_ROOT.code:
        return "the files a spec refers to must lie inside the folder given by --root or HINDSIGHT_ROOT"
    if problem.code == FILE_TOO_LARGE.code:
        return f"a map is a small YAML file; {files.MAX_FILE_ENV} raises the cap"
    return "a map is a YAML file (.map.yaml); see docs/maps.md"


def _map_hint(path: Path, written: str) -> str:
    """Suggest a map file of the same folder with a close name (the one place that lists a folder)."""
    import difflib  # only for a map that is not there

    try:
        neighbours = sorted(p.name for p in path.parent.iterdir() if p.name.endswith(".map.yaml"))
    except OSError:
        neighbours = []
    close = difflib.get_close_matches(path.name, neighbours, n=1, cutoff=0.6)
    if not close:
        return "the map path is relative to the spec file"
    return f"did you mean '{(Path(written).parent / close[0]).as_posix()}'? (paths are relative to the spec)"
