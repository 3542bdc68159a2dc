"""Compile an LTLMoP project in place: `hindsight compile/synth/explain/run lab.spec` on LTLMoP files.

In: the project's Source and a file reader. Out: a `Translation`, the mission Source to compile (the
project's path, its sentences on their own line numbers, a one-line header) and a reader that serves
the decomposed map from memory and every other file from disk; or None after located diagnostics.
The pipeline runs unchanged on it, so diagnostics point at the lines the user wrote.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from compiler.diagnostics import Diagnostics
from compiler.ltlmop.importer import Imported, import_project
from compiler.ltlmop.spec_file import is_ltlmop_spec
from compiler.source import Source

ReadFile = Callable[[Path], str]

__all__ = ["Translation", "imported_files", "is_ltlmop_spec", "translate_project"]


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
    """Return the files `hindsight import-ltlmop` writes: the mission, its map and the report."""
    return {
        f"{stem}.spec": imported.mission,
        imported.map_name: imported.map_text,
        f"{stem}.import.txt": imported.report,
    }
