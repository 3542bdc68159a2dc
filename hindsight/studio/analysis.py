"""What the editor shows while the user types: diagnostics, names to complete, explanations, the map.

In: a mission's text and its path inside the Studio's folder. Out: plain JSON-ready data, computed by
the project's own compiler (`compiler.pipeline.compile_source`, with a map reader confined to the
folder), explanation report (`backends.explain.explain`) and map reader (`compiler.maps.load_map`).
Diagnostics carry the same message, code, hint and rendering as the command line's, with offsets into
the text for the underline.
"""

from __future__ import annotations

import posixpath
import re
from dataclasses import replace
from pathlib import Path
from typing import Any

from hindsight.compiler import files, maps
from hindsight.compiler.diagnostics import CompileError, Diagnostic, Diagnostics, render
from hindsight.compiler.names import RESERVED
from hindsight.compiler.pipeline import Compilation, compile_source
from hindsight.compiler.source import Source
from hindsight.studio.files import FileRefused, Folder

try:  # the map reader is moving out of compiler/maps.py
    from hindsight.compiler.map_reader import load_map
except ImportError:  # pragma: no cover - the older layout
    from hindsight.compiler.maps import load_map  # type: ignore[attr-defined,no-redef]

_GROUP = re.compile(r"^\s*group\s+([A-Za-z_]\w*)\s+(?:is|are)\b", re.IGNORECASE | re.MULTILINE)
_HEADER_LIST = re.compile(r"^(sensors|actions|customs)\s*:\s*\[([^\]\n]*)\]", re.MULTILINE)
_HEADER_MAP = re.compile(r"^map\s*:\s*(\S+)", re.MULTILINE)


def confined_reader(folder: Folder) -> Any:
    """Return the pipeline's file reader for maps, refusing paths outside the folder."""

    def read(path: Path) -> str:
        resolved = files.resolved(folder.root / path)  # a link loop stays, and reads as ELOOP
        if not folder.contains(resolved):
            raise PermissionError(13, "the map is outside the Studio's folder")
        try:
            return folder.read_path(resolved)
        except FileRefused as refused:
            raise OSError(2, str(refused)) from None

    return read


def compile_text(folder: Folder, path: str, text: str) -> tuple[Compilation | None, tuple[Diagnostic, ...]]:
    """Compile a mission's text as if it were the file `path` (relative to the folder)."""
    try:
        compilation = compile_source(Source(path, text), confined_reader(folder))
    except CompileError as error:
        return None, error.diagnostics
    except RecursionError:
        return None, (
            Diagnostic("error", "too-deep", "the sentence nests too deeply to compile", None, None),
        )
    return compilation, compilation.diagnostics


def diagnostic_data(diagnostic: Diagnostic, path: str) -> dict[str, Any]:
    """Return a diagnostic as data: where (offsets when it is in `path`), what, the hint, the rendering."""
    source, span = diagnostic.source, diagnostic.span
    here = source is not None and source.path == path
    line = col = None
    if source is not None and span is not None:
        line, col = source.line_col(span.start)
    return {
        "severity": diagnostic.severity,
        "code": diagnostic.code,
        "message": diagnostic.message,
        "hint": diagnostic.hint,
        "path": source.path if source is not None else None,
        "start": span.start if here and span is not None else None,
        "end": span.end if here and span is not None else None,
        "line": line,
        "col": col,
        "rendered": render(diagnostic),
    }


def check_mission(folder: Folder, path: str, text: str) -> dict[str, Any]:
    """Return the diagnostics, completion names and (when it compiles) explanation of a mission."""
    compilation, diagnostics = compile_text(folder, path, text)
    result: dict[str, Any] = {
        "ok": compilation is not None,
        "diagnostics": [diagnostic_data(d, path) for d in diagnostics],
        "names": names_of(folder, path, text, compilation),
        "keywords": sorted(RESERVED),
    }
    if compilation is not None:
        from hindsight.backends.explain import explain

        result["explain"] = explain(compilation.spec)
        result["sentences"] = sentence_places(compilation, Source(path, text))
        result["map"] = map_data(compilation.unit.world)
        result["groups"] = [[name, list(members)] for name, members in compilation.spec.groups]
    else:
        result["map"] = map_of_text(folder, path, text)
    return result


def sentence_places(compilation: Compilation, source: Source) -> list[dict[str, Any]]:
    """Return each sentence's offsets in the text, with the names it mentions (for map clicks)."""
    from hindsight.compiler.parse import parse

    syntax = parse(source, Diagnostics())  # the parser is pure and fast; its spans are the offsets
    regions_known = set(compilation.unit.regions)
    words = {v.name for v in compilation.spec.variables} | regions_known
    groups = dict(compilation.spec.groups)
    places: list[dict[str, Any]] = []
    for sentence in syntax.sentences:
        text = source.text[sentence.span.start : sentence.span.end]
        mentioned = set(re.findall(r"[A-Za-z_]\w*", text))
        regions = mentioned & regions_known
        for group in mentioned & set(groups):
            regions |= set(groups[group])
        places.append(
            {
                "index": sentence.index,
                "start": sentence.span.start,
                "end": sentence.span.end,
                "names": sorted(mentioned & words),
                "regions": sorted(regions),
            }
        )
    return places


def names_of(folder: Folder, path: str, text: str, compilation: Compilation | None) -> dict[str, list[str]]:
    """Return the names to complete: regions, groups, sensors, actions (the header's, even with errors)."""
    declared: dict[str, list[str]] = {"sensors": [], "actions": [], "customs": []}
    header = text.split("\n---", 1)[0]
    for kind, items in _HEADER_LIST.findall(header):
        declared[kind] = [w.strip() for w in items.split(",") if re.fullmatch(r"[A-Za-z_]\w*", w.strip())]
    groups = sorted(set(_GROUP.findall(text)))
    regions: list[str] = []
    if compilation is not None and compilation.unit.world is not None:
        regions = list(compilation.unit.world.names)
    else:
        world = _header_map(folder, path, header)
        regions = list(world.names) if world is not None else []
    return {
        "regions": regions,
        "groups": groups,
        "sensors": declared["sensors"],
        "actions": declared["actions"] + declared["customs"],
    }


def _header_map(folder: Folder, path: str, header: str) -> maps.Map | None:
    found = _HEADER_MAP.search(header)
    if found is None:
        return None
    relative = (Path(path).parent / found.group(1)).as_posix()
    try:
        text = folder.read(relative, kind="map")
    except FileRefused:
        return None
    return load_map(Source(relative, text), Diagnostics())


def map_of_text(folder: Folder, path: str, text: str) -> dict[str, Any] | None:
    """Return the map a mission's header names, drawn even while its sentences have errors."""
    world = _header_map(folder, path, text.split("\n---", 1)[0])
    return map_data(world) if world is not None else None


def check_map(path: str, text: str) -> dict[str, Any]:
    """Return a map file's diagnostics (the map reader's) and, when it loads, its drawing data."""
    diagnostics = Diagnostics()
    world = load_map(Source(path, text), diagnostics)
    return {
        "ok": world is not None and not diagnostics.has_errors,
        "diagnostics": [diagnostic_data(d, path) for d in diagnostics.items],
        "map": map_data(world) if world is not None else None,
    }


def map_data(world: maps.Map | None) -> dict[str, Any] | None:
    """Return a map as drawing data: polygons, obstacles, and the doors (shared edges) between regions."""
    if world is None:
        return None
    from hindsight.runtime.motion import exit_face

    doors: list[dict[str, Any]] = []
    for i, region in enumerate(world.regions):
        for neighbour in world.adjacency[i]:
            if region.name < neighbour:
                face = exit_face(world, region.name, neighbour)
                if face is not None:
                    ends = [list(face.start), list(face.end)]
                    doors.append({"between": [region.name, neighbour], "points": ends})
    return {
        "path": posixpath.normpath(world.source.path),
        "regions": [{"name": r.name, "points": [list(p) for p in r.points]} for r in world.regions],
        "obstacles": [{"name": o.name, "points": [list(p) for p in o.points]} for o in world.obstacles],
        "doors": doors,
    }


def relative_diagnostics(diagnostics: tuple[Diagnostic, ...], folder: Folder) -> tuple[Diagnostic, ...]:
    """Return diagnostics whose absolute source paths are rewritten relative to the folder."""
    rewritten = []
    for diagnostic in diagnostics:
        source = diagnostic.source
        if source is not None and Path(source.path).is_absolute() and folder.contains(Path(source.path)):
            source = Source(folder.relative(Path(source.path)), source.text)
        rewritten.append(replace(diagnostic, source=source))
    return tuple(rewritten)
