"""What the editor shows while the user types: diagnostics, names to complete, explanations, the map.

In: a mission's text and its path inside the Studio's folder. Out: plain JSON-ready data. The
compilation, diagnostics, completion names, sentences and the map come from `hindsight.analysis`, the
analysis `hindsight lsp` answers from (with a map reader confined to the folder), so the two editors
show the same; the explanation comes from `backends.explain.explain`.
Diagnostics carry the same message, code, hint and rendering as the command line's, with offsets into
the text for the underline.
"""

from __future__ import annotations

import posixpath
import re
from dataclasses import replace
from pathlib import Path
from typing import Any

from hindsight.analysis.document import SentencePlace, analyze_map, analyze_spec
from hindsight.analysis.queries import completion_names, keywords
from hindsight.compiler import maps
from hindsight.compiler.diagnostics import Diagnostic, render
from hindsight.compiler.pipeline import Compilation
from hindsight.compiler.source import Source
from hindsight.studio.files import Folder

# each vacuity game of a checked mission gets this long (the check runs in the server, as the user types)
EXPLAIN_SECONDS = 2.0


def confined_reader(folder: Folder) -> Any:
    """Return the pipeline's file reader for maps: `compiler.files` with the folder as the root."""
    return folder.read_referenced


def compile_text(folder: Folder, path: str, text: str) -> tuple[Compilation | None, tuple[Diagnostic, ...]]:
    """Compile a mission's text as if it were the file `path` (relative to the folder), as the check does."""
    analysis = analyze_spec(path, text, confined_reader(folder))
    return analysis.compilation, analysis.diagnostics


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
    analysis = analyze_spec(path, text, confined_reader(folder))
    compilation = analysis.compilation
    result: dict[str, Any] = {
        "ok": compilation is not None,
        "diagnostics": [diagnostic_data(d, path) for d in analysis.diagnostics],
        "names": completion_names(analysis),
        "keywords": keywords(),
        "map": map_data(analysis.world),
    }
    if compilation is not None:
        from hindsight.backends.explain import explain
        from hindsight.backends.solver.limits import Limits
        from hindsight.backends.vacuity import find_vacuous_goals

        vacuous = find_vacuous_goals(compilation.spec, Limits(timeout=EXPLAIN_SECONDS))
        result["explain"] = explain(compilation.spec, vacuous)
        result["sentences"] = sentence_places(compilation, analysis.sentences)
        result["groups"] = [[name, list(members)] for name, members in compilation.spec.groups]
    return result


def sentence_places(compilation: Compilation, sentences: tuple[SentencePlace, ...]) -> list[dict[str, Any]]:
    """Return each sentence's offsets in the text, with the names it mentions (for map clicks)."""
    regions_known = set(compilation.unit.regions)
    words = {v.name for v in compilation.spec.variables} | regions_known
    groups = dict(compilation.spec.groups)
    places: list[dict[str, Any]] = []
    for sentence in sentences:
        if sentence.index is None:
            continue
        mentioned = set(re.findall(r"[A-Za-z_]\w*", sentence.text))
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


def check_map(path: str, text: str) -> dict[str, Any]:
    """Return a map file's diagnostics (the map reader's) and, when it loads, its drawing data."""
    analysis = analyze_map(path, text)
    world = analysis.world
    return {
        "ok": world is not None and not any(d.severity == "error" for d in analysis.diagnostics),
        "diagnostics": [diagnostic_data(d, path) for d in analysis.diagnostics],
        "map": map_data(world),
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
    """Return diagnostics whose absolute source paths (and the folder's path in their messages) are
    rewritten relative to the folder."""
    rewritten = []
    prefix = f"{folder.root}/"
    for diagnostic in diagnostics:
        source = diagnostic.source
        if source is not None and Path(source.path).is_absolute() and folder.contains(Path(source.path)):
            source = Source(folder.relative(Path(source.path)), source.text)
        message = diagnostic.message.replace(prefix, "").replace(str(folder.root), "the Studio's folder")
        rewritten.append(replace(diagnostic, source=source, message=message))
    return tuple(rewritten)
