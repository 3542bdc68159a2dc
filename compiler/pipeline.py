"""The pipeline: the ordered list of passes from a spec file to an encoded GR(1) spec.

    parse -> check_names -> expand_groups -> desugar_memory -> lower_to_gr1 -> encode_regions
          -> validate_gr1

expand_groups and desugar_memory are the thesis's passes (groups and quantifiers, implicit memory). The
pipeline stops before the next pass when a pass reported an error, and keeps each pass's output as
a span-free dump for `--dump-after` and the golden files. Reading the map file is the only I/O (and,
when it is missing, listing its folder for a close name).
"""

from __future__ import annotations

import difflib
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

from compiler import gr1, ir, lowered, map_reader, maps
from compiler import syntax as s
from compiler.diagnostics import CompileError, Diagnostic, Diagnostics
from compiler.parse import parse
from compiler.passes.check_names import check_names
from compiler.passes.desugar_memory import desugar_memory
from compiler.passes.encode_regions import encode_regions
from compiler.passes.expand_groups import expand_groups
from compiler.passes.lower_to_gr1 import lower_to_gr1
from compiler.passes.validate_gr1 import validate_gr1
from compiler.source import Source


@dataclass(frozen=True, slots=True)
class Unit:
    """What the passes work on: the spec's source, its syntax, its map, its lowered GR(1), its GR(1)."""

    source: Source
    syntax: s.Spec | None = None
    world: maps.Map | None = None
    ir: ir.Spec | None = None
    lowered: lowered.Spec | None = None
    gr1: gr1.Spec | None = None

    @property
    def regions(self) -> tuple[str, ...]:
        return self.world.names if self.world is not None else ()


ReadFile = Callable[[Path], str]
Step = Callable[[Unit, Diagnostics, ReadFile], Unit]


def _parse(unit: Unit, diagnostics: Diagnostics, read: ReadFile) -> Unit:
    spec = parse(unit.source, diagnostics)
    return replace(unit, syntax=spec, world=_load_map(spec, diagnostics, read))


def _check_names(unit: Unit, diagnostics: Diagnostics, read: ReadFile) -> Unit:
    assert unit.syntax is not None
    return replace(unit, syntax=check_names(unit.syntax, unit.regions, diagnostics))


def _expand_groups(unit: Unit, diagnostics: Diagnostics, read: ReadFile) -> Unit:
    assert unit.syntax is not None
    return replace(unit, syntax=expand_groups(unit.syntax, diagnostics))


def _desugar_memory(unit: Unit, diagnostics: Diagnostics, read: ReadFile) -> Unit:
    assert unit.syntax is not None
    return replace(unit, ir=desugar_memory(unit.syntax, diagnostics))


def _lower_to_gr1(unit: Unit, diagnostics: Diagnostics, read: ReadFile) -> Unit:
    assert unit.ir is not None
    return replace(unit, lowered=lower_to_gr1(unit.ir, unit.regions, diagnostics))


def _encode_regions(unit: Unit, diagnostics: Diagnostics, read: ReadFile) -> Unit:
    assert unit.lowered is not None and unit.syntax is not None
    return replace(unit, gr1=encode_regions(unit.lowered, unit.world, unit.syntax.header.encoding))


def _validate_gr1(unit: Unit, diagnostics: Diagnostics, read: ReadFile) -> Unit:
    assert unit.gr1 is not None
    return replace(unit, gr1=validate_gr1(unit.gr1, unit.source, diagnostics))


PASSES: tuple[tuple[str, Step], ...] = (
    ("parse", _parse),
    ("check_names", _check_names),
    ("expand_groups", _expand_groups),
    ("desugar_memory", _desugar_memory),
    ("lower_to_gr1", _lower_to_gr1),
    ("encode_regions", _encode_regions),
    ("validate_gr1", _validate_gr1),
)
PASS_NAMES = tuple(name for name, _ in PASSES)


@dataclass(frozen=True, slots=True)
class Compilation:
    """A successful compilation: the GR(1) spec, the pass dumps and the warnings."""

    unit: Unit
    spec: gr1.Spec
    dumps: tuple[tuple[str, str], ...]
    diagnostics: tuple[Diagnostic, ...]

    @property
    def lowered(self) -> lowered.Spec:
        """Return the spec as lower_to_gr1 left it (for a compilation stopped after that pass)."""
        assert self.unit.lowered is not None, "the compilation stopped before lower_to_gr1"
        return self.unit.lowered


def dump_unit(unit: Unit) -> str:
    """Print the program as it stands: GR(1) once lowered, else the syntax tree."""
    if unit.gr1 is not None:
        return gr1.dump(unit.gr1)
    if unit.lowered is not None:
        return lowered.dump(unit.lowered)
    if unit.ir is not None:
        return ir.dump(unit.ir)
    assert unit.syntax is not None
    return s.dump(unit.syntax) + "\n"


Rewrite = Callable[[str, Unit], Unit]  # (the next pass's name, the unit it is about to get) -> that unit


def run_passes(
    unit: Unit,
    diagnostics: Diagnostics,
    read: ReadFile,
    *,
    start: str = PASS_NAMES[0],
    stop_after: str | None = None,
    before: Rewrite | None = None,
) -> tuple[Unit, tuple[tuple[str, str], ...]]:
    """Run the passes from `start` (to `stop_after`), dumping after each; raise CompileError on an error.

    `before` may rewrite the unit just before a pass (re-synthesis puts its new initial state and goal
    order in before `validate_gr1`, so the result is validated like any other).
    """
    dumps: list[tuple[str, str]] = []
    for name, step in PASSES[PASS_NAMES.index(start) :]:
        if before is not None:
            unit = before(name, unit)
        unit = step(unit, diagnostics, read)
        if diagnostics.has_errors:
            raise CompileError(diagnostics.items)
        dumps.append((name, dump_unit(unit)))
        if name == stop_after:
            break
    return unit, tuple(dumps)


def compile_source(
    source: Source, read: ReadFile | None = None, *, stop_after: str | None = None
) -> Compilation:
    """Run the passes on a spec; raise CompileError with every diagnostic if one reports an error."""
    diagnostics = Diagnostics()
    reader = read if read is not None else _read_file
    unit, dumps = run_passes(Unit(source), diagnostics, reader, stop_after=stop_after)
    name = unit.syntax.source.path if unit.syntax else source.path
    spec = replace(unit.gr1, name=Path(name).stem) if unit.gr1 is not None else gr1.Spec(())
    return Compilation(unit, spec, dumps, diagnostics.items)


def compile_file(path: str | Path) -> Compilation:
    """Read and compile a spec file (the map path in its header is relative to the spec)."""
    path = Path(path)
    return compile_source(Source(str(path), path.read_text(encoding="utf-8")))


def _read_file(path: Path) -> str:
    return path.read_text(encoding="utf-8")


def _load_map(spec: s.Spec, diagnostics: Diagnostics, read: ReadFile) -> maps.Map | None:
    declared = spec.header.map
    if declared is None:
        return None
    path = Path(spec.source.path).parent / declared.name
    try:
        text = read(path)
    except OSError as error:
        diagnostics.error(
            "map-not-found",
            f"cannot read map '{declared.name}': {error.strerror or error}",
            spec.source,
            declared.span,
            _map_hint(path, declared.name),
        )
        return None
    return map_reader.load_map(Source(str(path), text), diagnostics)


def _map_hint(path: Path, written: str) -> str:
    """Suggest a map file of the same folder with a close name (the one place that lists a folder)."""
    try:
        neighbours = sorted(p.name for p in path.parent.iterdir() if p.name.endswith(".map.yaml"))
    except OSError:
        neighbours = []
    close = difflib.get_close_matches(path.name, neighbours, n=1, cutoff=0.6)
    if not close:
        return "the map path is relative to the spec file"
    return f"did you mean '{(Path(written).parent / close[0]).as_posix()}'? (paths are relative to the spec)"
