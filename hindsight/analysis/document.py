"""A mission, map or scenario text analysed for an editor: its diagnostics and the names it can use.

In: a file's path, its text, and a reader for the files it names (a spec's map; Studio passes one
confined to its folder). Out: an `Analysis`: the compiler's diagnostics, exactly the command line's;
the names the text may use (regions, groups, sensors, actions, customs) with where each is declared;
the sentences with their spans; and the compilation when there is one. The spec is parsed (with its
map) even when a later pass fails, so names and the map are known while a sentence is still wrong.
Offsets are code-point offsets into the text, as the compiler's spans are.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Literal

from hindsight.compiler import files, maps
from hindsight.compiler import syntax as s
from hindsight.compiler.diagnostics import CompileError, Diagnostic, Diagnostics
from hindsight.compiler.errorcodes import TOO_DEEP
from hindsight.compiler.ltlmop.project import compile_project, is_ltlmop_spec
from hindsight.compiler.map_reader import load_map
from hindsight.compiler.parse import split_sentences
from hindsight.compiler.pipeline import (
    PASSES,
    Compilation,
    Parsed,
    ReadFile,
    Stage,
    compilation_of,
    dump_stage,
    run_passes,
)
from hindsight.compiler.source import Source, Span

Kind = Literal["spec", "map", "scenario"]
NameKind = Literal["region", "group", "sensor", "action", "custom", "obstacle"]
SUFFIXES: tuple[tuple[str, Kind], ...] = (
    (".map.yaml", "map"),
    (".scenario.yaml", "scenario"),
    (".spec", "spec"),
)
NOWHERE = Span(0, 0)
_SEPARATOR = re.compile(r"^---[ \t]*$", re.MULTILINE)


@dataclass(frozen=True, slots=True)
class Place:
    """A span in a file: the file's source (for its path and lines) and the span."""

    source: Source
    span: Span


@dataclass(frozen=True, slots=True)
class Declaration:
    """A name the text can use: its kind, where it is declared, and a line saying what it is."""

    name: str
    kind: NameKind
    place: Place | None
    detail: str


@dataclass(frozen=True, slots=True)
class SentencePlace:
    """A sentence of the spec as written; `index` is the compiler's when it parsed (None: it did not)."""

    index: int | None
    span: Span
    text: str


@dataclass(frozen=True, slots=True)
class Analysis:
    """What an editor shows about one text."""

    kind: Kind
    source: Source
    diagnostics: tuple[Diagnostic, ...]
    declarations: tuple[Declaration, ...]
    sentences: tuple[SentencePlace, ...] = ()
    header: Span | None = None  # a spec's header, above its '---'
    world: maps.Map | None = None
    compilation: Compilation | None = None
    anchor: Span = NOWHERE  # where diagnostics about other files (a spec's map) are shown
    reads: tuple[str, ...] = ()  # the files the analysis read (a spec's map, even one that failed)

    def declared(self, name: str) -> Declaration | None:
        """Return the declaration of a name (the first, when a name is declared twice)."""
        return next((d for d in self.declarations if d.name == name), None)

    def of_kind(self, *kinds: NameKind) -> list[str]:
        """Return the names of these kinds, in declaration order, each once."""
        return list(dict.fromkeys(d.name for d in self.declarations if d.kind in kinds))


def kind_of(path: str) -> Kind | None:
    """Return the kind of file a path names by its suffix (None: not one Hindsight reads)."""
    return next((kind for suffix, kind in SUFFIXES if path.endswith(suffix)), None)


def analyze(path: str, text: str, read: ReadFile | None = None) -> Analysis:
    """Analyse a text as the file `path`: a spec, a map or a scenario, by its suffix (a spec otherwise)."""
    kind = kind_of(path)
    if kind == "map":
        return analyze_map(path, text)
    if kind == "scenario":
        return analyze_scenario(path, text)
    return analyze_spec(path, text, read)


def read_confined(path: Path) -> str:
    """Read a file a spec names as the command line does: within the size cap, inside the root if set."""
    return files.read_text(path, files.limits_from_environment(), confined=True)


# ---------------------------------------------------------------- specs


def analyze_spec(path: str, text: str, read: ReadFile | None = None) -> Analysis:
    """Compile a spec's text; keep its parse (names, map) even when a later pass reports errors."""
    source = Source(path, text)
    reads: list[str] = []
    given = read if read is not None else read_confined

    def reader(file: Path) -> str:
        reads.append(str(file))
        return given(file)

    if is_ltlmop_spec(text):
        return replace(_analyze_project(source, reader), reads=tuple(reads))
    diagnostics = Diagnostics()
    parsed: Parsed | None = None
    compilation = None
    try:
        parse = PASSES[0]
        stage = parse.step(source, diagnostics, reader)
        assert isinstance(stage, Parsed)
        parsed = stage
        if not diagnostics.has_errors:
            stages: tuple[Stage, ...] = (parsed,)
            dumps = ((parse.name, dump_stage(parsed)),)
            more, more_dumps = run_passes(parsed, diagnostics, reader, start=PASSES[1].name)
            compilation = compilation_of(stages + more, dumps + more_dumps, diagnostics, Path(path).stem)
    except CompileError:
        pass
    except RecursionError:
        diagnostics.error(TOO_DEEP, "the sentence nests too deeply to compile", None, None)
    separator = _SEPARATOR.search(text)
    header = Span(0, separator.start()) if separator is not None else None
    spec = parsed.syntax if parsed is not None else None
    world = parsed.unit.world if parsed is not None else None
    anchor = spec.header.map.span if spec is not None and spec.header.map is not None else NOWHERE
    return Analysis(
        kind="spec",
        source=source,
        diagnostics=diagnostics.items,
        declarations=declarations(spec, world),
        sentences=_sentences(source, separator.end() if separator is not None else None, spec),
        header=header,
        world=world,
        compilation=compilation,
        anchor=anchor,
        reads=tuple(reads),
    )


def _analyze_project(source: Source, read: ReadFile) -> Analysis:
    """An LTLMoP project's .spec, compiled as `hindsight run` compiles it (its names are LTLMoP's)."""
    try:
        compilation = compile_project(source, read)
    except CompileError as error:
        return Analysis("spec", source, error.diagnostics, ())
    world = compilation.unit.world
    names = declarations(None, world)
    return Analysis("spec", source, compilation.diagnostics, names, world=world, compilation=compilation)


def declarations(spec: s.Spec | None, world: maps.Map | None) -> tuple[Declaration, ...]:
    """Return a spec's names: the map's regions, the groups, then the header's sensors, actions, customs."""
    found: list[Declaration] = []
    if world is not None:
        found.extend(_region(world, region) for region in world.regions)
    if spec is None:
        return tuple(found)
    for sentence in spec.sentences:
        body = sentence.body
        if isinstance(body, s.GroupDef):
            members = ", ".join(_member_text(spec.source, m) for m in body.members) or "no members"
            line = spec.source.line_col(body.name.span.start)[0]
            detail = f"group (line {line}): {members}"
            found.append(Declaration(body.name.name, "group", Place(spec.source, body.name.span), detail))
    header = spec.header
    kinds: tuple[tuple[NameKind, tuple[s.Declared, ...], str], ...] = (
        ("sensor", header.sensors, "sensor: an input the environment sets"),
        ("action", header.actions, "action: a robot output that drives an actuator"),
        ("custom", header.customs, "custom proposition: a robot output with no actuator"),
    )
    for kind, names, what in kinds:
        for declared in names:
            line = spec.source.line_col(declared.span.start)[0]
            place = Place(spec.source, declared.span)
            found.append(Declaration(declared.name, kind, place, f"{what} (header, line {line})"))
    return tuple(found)


def _region(world: maps.Map, region: maps.Region) -> Declaration:
    line = world.source.line_col(region.span.start)[0]
    neighbours = ", ".join(world.neighbours(region.name)) or "none"
    detail = (
        f"region of {world.source.path} (line {line}): {len(region.points)} corners, "
        f"{world.area(region.name):g} m²; neighbours: {neighbours}"
    )
    return Declaration(region.name, "region", Place(world.source, region.span), detail)


def _member_text(source: Source, member: s.Name | s.Locative) -> str:
    if isinstance(member, s.Name):
        return member.name
    return " ".join(source.text[member.span.start : member.span.end].split())


def _sentences(source: Source, body_start: int | None, spec: s.Spec | None) -> tuple[SentencePlace, ...]:
    """Every sentence as written (also those that did not parse), with the compiler's index if it has one."""
    if body_start is None:
        return ()
    parsed = {sentence.span.start: sentence.index for sentence in spec.sentences} if spec else {}
    places = []
    for chunk in split_sentences(source.text, body_start):
        text = " ".join(source.text[chunk.start : chunk.end].split())
        places.append(SentencePlace(parsed.get(chunk.start), Span(chunk.start, chunk.end), text))
    return tuple(places)


# ---------------------------------------------------------------- maps


def analyze_map(path: str, text: str) -> Analysis:
    """Read a map's text with the map reader; its regions and obstacles are its names."""
    source = Source(path, text)
    diagnostics = Diagnostics()
    world = load_map(source, diagnostics)
    found: list[Declaration] = []
    if world is not None:
        found.extend(_region(world, region) for region in world.regions)
        for obstacle in world.obstacles:
            line = source.line_col(obstacle.span.start)[0]
            detail = f"obstacle (line {line}): {len(obstacle.points)} corners"
            found.append(Declaration(obstacle.name, "obstacle", Place(source, obstacle.span), detail))
    return Analysis("map", source, diagnostics.items, tuple(found), world=world)


# ---------------------------------------------------------------- scenarios


def analyze_scenario(path: str, text: str) -> Analysis:
    """Check a scenario as `hindsight run` does (its spec read from disk); names from the spec it runs."""
    from hindsight.runtime.prepare import check_scenario
    from hindsight.runtime.scenario import read_scenario

    source = Source(path, text)
    diagnostics = Diagnostics()
    data = read_scenario(source, diagnostics)
    if data is not None:
        check_scenario(data, diagnostics)
    spec, world = _spec_of(data.spec_path) if data is not None else (None, None)
    anchor = data.spec.span if data is not None else NOWHERE
    names = tuple(d for d in declarations(spec, world) if d.kind in ("region", "sensor"))
    return Analysis("scenario", source, diagnostics.items, names, world=world, anchor=anchor)


def _spec_of(path: Path) -> tuple[s.Spec | None, maps.Map | None]:
    """Parse the spec a scenario runs, with its map, for its names (its problems are the check's)."""
    try:
        source = Source(str(path), read_confined(path))
        stage = PASSES[0].step(source, Diagnostics(), read_confined)
    except (OSError, RecursionError):
        return None, None
    assert isinstance(stage, Parsed)
    return stage.syntax, stage.unit.world
