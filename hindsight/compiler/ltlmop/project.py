"""Compile an LTLMoP project in place: `hindsight compile/synth/explain/run lab.spec` on LTLMoP files.

In: the project's Source and a file reader. Out: a `Translation`, the mission Source to compile (the
project's path, its sentences on their own line numbers, a one-line header) and a reader that serves
the decomposed map from memory and every other file from disk; or None after located diagnostics.
The pipeline runs unchanged on it, so diagnostics point at the lines the user wrote.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

from hindsight.compiler import files, syntax
from hindsight.compiler.diagnostics import CompileError, Diagnostic, Diagnostics
from hindsight.compiler.lowered import Spec as LoweredSpec
from hindsight.compiler.lowered import dump
from hindsight.compiler.ltlmop.detect import is_ltlmop_spec
from hindsight.compiler.ltlmop.importer import Imported, import_project
from hindsight.compiler.map_reader import load_map
from hindsight.compiler.source import Source, Span
from hindsight.compiler.syntax import Encoding

if TYPE_CHECKING:
    from hindsight.compiler.pipeline import Compilation, Output, Stage

ReadFile = Callable[[Path], str]

__all__ = ["Translation", "compile_project", "imported_files", "is_ltlmop_spec", "translate_project"]


@dataclass(frozen=True, slots=True)
class Translation:
    source: Source
    read: ReadFile
    imported: Imported


def map_file_name(spec_path: str) -> str:
    """Return the name the imported map gets: `<project>.map.yaml`."""
    return f"{Path(spec_path).stem}.map.yaml"


def translate_project(
    source: Source, read: ReadFile, diagnostics: Diagnostics, *, scale: float | None = None
) -> Translation | None:
    """Translate a project for the pipeline; None when the project or its map has an error."""
    name = map_file_name(source.path)
    imported = import_project(source, read, diagnostics, map_name=name, scale=scale)
    if imported is None:
        return None
    virtual = Path(source.path).parent / name

    def reader(path: Path) -> str:
        if path == virtual:
            return imported.map_text
        return read(path)

    return Translation(Source(source.path, imported.aligned), reader, imported)


def imported_files(imported: Imported, stem: str) -> dict[str, str]:
    """Return the files `hindsight import-ltlmop` writes: the mission, its map and the report.

    A raw LTL project has no sentences, so no mission: its map and report (the command adds its GR(1))."""
    if imported.formulas is not None:
        return {imported.map_name: imported.map_text, f"{stem}.import.txt": imported.report}
    return {
        f"{stem}.spec": imported.mission,
        imported.map_name: imported.map_text,
        f"{stem}.import.txt": imported.report,
    }


def _read_file(path: Path) -> str:
    """Read a file the project names (its .regions, a config): the limits of compiler/files.py."""
    return files.read_referenced(path)


def compile_project(
    source: Source, read: ReadFile | None = None, *, stop_after: str | None = None, scale: float | None = None
) -> Compilation:
    """Translate and compile an LTLMoP project; raise CompileError with every diagnostic on an error."""
    from hindsight.compiler.pipeline import compile_source

    diagnostics = Diagnostics()
    translation = translate_project(source, read or _read_file, diagnostics, scale=scale)
    if translation is None:
        raise CompileError(diagnostics.items)
    if translation.imported.formulas is not None:
        return _compile_formulas(translation, translation.imported.formulas, diagnostics, stop_after)
    try:
        compilation = compile_source(translation.source, translation.read, stop_after=stop_after)
    except CompileError as error:
        raise CompileError((*diagnostics.items, *relocate(error.diagnostics, translation))) from None
    found = relocate(compilation.diagnostics, translation)
    return replace(compilation, diagnostics=(*diagnostics.items, *found))


RAW_LTL_DUMP = "# a raw LTL project (parser: ltl) has no sentences: its formulas start at lower_to_gr1\n"


def _compile_formulas(
    translation: Translation, spec: LoweredSpec, diagnostics: Diagnostics, stop_after: str | None
) -> Compilation:
    """Compile a raw LTL project: its lowered GR(1) through the passes from encode_regions on."""
    from hindsight.compiler.pipeline import (
        PASS_NAMES,
        Checked,
        Lowered,
        Parsed,
        Unit,
        compilation_of,
        run_passes,
    )

    imported = translation.imported
    source = imported.project.source
    virtual = Path(source.path).parent / imported.map_name
    found = Diagnostics()
    world = load_map(Source(str(virtual), imported.map_text), found)
    pieces = tuple(piece.name for piece in imported.decomposition.pieces)
    assert world is None or world.names == pieces, f"the map's regions {world.names} are not {pieces}"
    encoding: Encoding = "binary" if imported.project.flag("use_region_bit_encoding") else "one-hot"
    unit = Unit(source, world)
    stage = Lowered(unit, spec, encoding, imported.project.flag("fastslow"))
    # Its surface program is its declarations alone (the runtime reads the header of a Checked stage).
    header = _header(spec, imported.map_name, encoding, imported.project.flag("fastslow"))
    program = syntax.Spec(source, header, ())
    first = PASS_NAMES.index("lower_to_gr1")
    dumps = (
        ("parse", RAW_LTL_DUMP + syntax.dump(program) + "\n"),
        ("check_names", RAW_LTL_DUMP + syntax.dump(program) + "\n"),
        *((name, RAW_LTL_DUMP) for name in PASS_NAMES[2:first]),
        ("lower_to_gr1", dump(spec)),
    )
    assert tuple(name for name, _ in dumps) == PASS_NAMES[: first + 1]
    later: tuple[tuple[Stage, ...], tuple[tuple[str, Output], ...]] = ((), ())
    if stop_after is None or PASS_NAMES.index(stop_after) > first:
        try:
            later = run_passes(stage, found, translation.read, start="encode_regions", stop_after=stop_after)
        except CompileError as error:
            raise CompileError((*diagnostics.items, *relocate(error.diagnostics, translation))) from None
    elif stop_after is not None:
        dumps = dumps[: PASS_NAMES.index(stop_after) + 1]  # the stages are all kept: they are at hand
    stages = (Parsed(unit, program), Checked(unit, program), stage, *later[0])
    compilation = compilation_of(stages, (*dumps, *later[1]), found, Path(source.path).stem)
    moved = relocate(compilation.diagnostics, translation)
    return replace(compilation, diagnostics=(*diagnostics.items, *moved))


def _header(spec: LoweredSpec, map_name: str, encoding: Encoding, fastslow: bool) -> syntax.Header:
    """Return the header a raw LTL project declares: its map, sensors, actions and customs."""

    def declared(*kinds: str) -> tuple[syntax.Declared, ...]:
        return tuple(syntax.Declared(v.name) for v in spec.variables if v.kind in kinds)

    return syntax.Header(
        syntax.Declared(map_name),
        declared("sensor"),
        declared("action"),
        declared("custom"),
        dialect="classic",
        initial=spec.initial,
        encoding=encoding,
        fastslow=fastslow,
    )


def relocate(diagnostics: tuple[Diagnostic, ...], translation: Translation) -> tuple[Diagnostic, ...]:
    """Point diagnostics of the translated text back into the project file where it says the same.

    A name of the one-line header goes to its line under Sensors/Actions/Customs; a sentence that the
    import left unchanged to its own line and column; a rewritten sentence keeps the rewritten text
    (on the project's line number) and says so in its hint.
    """
    project = translation.imported.project
    original, aligned = project.source, translation.source
    declared = {p.name: p.span for p in (*project.sensors, *project.actions, *project.customs)}
    virtual_map = str(Path(original.path).parent / translation.imported.map_name)
    moved: list[Diagnostic] = []
    for item in diagnostics:
        if item.source is not None and item.source.path == virtual_map:
            moved.append(_map_diagnostic(item, translation))
            continue
        if item.source is not aligned or item.span is None:
            moved.append(item)
            continue
        line, _ = aligned.line_col(item.span.start)
        shift = original_offset(original, line) - original_offset(aligned, line)
        name = aligned.text[item.span.start : item.span.end]
        if line == 1 and name in declared:
            moved.append(replace(item, source=original, span=declared[name]))
        elif line > 2 and aligned.line_text(line) == original.line_text(line):
            moved.append(
                replace(item, source=original, span=Span(item.span.start + shift, item.span.end + shift))
            )
        elif line > 2:
            note = "the sentence as Hindsight reads it; `hindsight import-ltlmop` reports each rewrite"
            moved.append(replace(item, hint=f"{item.hint}; {note}" if item.hint else note))
        else:
            moved.append(item)
    return tuple(moved)


def _map_diagnostic(item: Diagnostic, translation: Translation) -> Diagnostic:
    """Point a diagnostic about a piece of the decomposed map (which is in no file) at its region.

    A piece lies in user regions (its first one with a line is the place) or in none (the free space:
    the boundary's line). A hint naming another piece's line in the map gets that piece's region line."""
    imported = translation.imported
    if item.source is None or item.span is None:
        return item
    name = item.source.text[item.span.start : item.span.end]
    regions = imported.regions
    message = f"{item.message} (a piece of the map Hindsight made from this file)"
    hint = item.hint
    if hint:

        def line_of(found: re.Match[str]) -> str:
            line = regions.source.line_col(_span_of(found[1], translation).start)[0]
            return f"'{found[1]}' is a piece of the region on line {line}"

        hint = re.sub(r"'([^']+)' is on line \d+(?: of [^;]*)?", line_of, hint)
    return replace(item, source=regions.source, span=_span_of(name, translation), message=message, hint=hint)


def _span_of(piece_name: str, translation: Translation) -> Span:
    """Return the span in the .regions file of the region a piece of the decomposed map comes from."""
    imported = translation.imported
    regions = imported.regions.regions
    spans = {r.name: r.span for r in regions}
    piece = next((p for p in imported.decomposition.pieces if p.name == piece_name), None)
    covers = piece.covers if piece is not None else ()
    # a renamed region (a keyword...) has its new name in the covers: the boundary's line then
    found = next((spans[c] for c in covers if c in spans), None)
    if found is None:
        found = next((r.span for r in regions if r.name.lower() == "boundary"), None)
    if found is None:
        found = regions[0].span if regions else Span(0, 1)
    return found


def original_offset(source: Source, line: int) -> int:
    """Return the offset where a 1-based line starts."""
    return len("".join(source.text.splitlines(keepends=True)[: line - 1]))
