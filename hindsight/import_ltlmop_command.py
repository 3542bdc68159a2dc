"""`hindsight import-ltlmop PROJECT.spec -o DIR`: an LTLMoP project as our mission, map and import report.

In: an LTLMoP .spec (its RegionFile and config beside it) and an optional `--scale` (metres per pixel).
Out: DIR/<name>.spec, DIR/<name>.map.yaml and DIR/<name>.import.txt, written all at once; a summary on
stdout, warnings on stderr. A raw LTL project (`parser: ltl`) has no sentences: DIR/<name>.gr1, the GR(1)
its formulas compile to, takes the mission's place. The mission is compiled before anything is written:
one that would not compile is refused (exit 1) with its errors on the lines of the LTLMoP project, and
nothing is written. The logic is compiler/ltlmop (importer, decomposition, report).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from hindsight.common import (
    OK,
    USAGE,
    Failure,
    default_output,
    output_folder,
    read_spec,
    report,
    staging,
    write_text,
)

if TYPE_CHECKING:
    from hindsight.compiler.ltlmop.importer import Imported
    from hindsight.compiler.source import Source


def add_parser(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `import-ltlmop` subcommand and its options."""
    parser = subparsers.add_parser("import-ltlmop", help="turn an LTLMoP project into our mission and map")
    parser.add_argument("project", metavar="PROJECT.spec", help="the LTLMoP project file")
    parser.add_argument(
        "-o", "--output", metavar="DIR", type=output_folder, help="output directory (default: build/<name>)"
    )
    parser.add_argument(
        "--scale",
        type=float,
        metavar="M",
        help="metres per pixel (default 0.01, or the config's calibration)",
    )


def run(args: argparse.Namespace) -> int:
    """Import a project; write the mission, the map and the report atomically into DIR."""
    from hindsight.compiler.diagnostics import Diagnostics, render_all
    from hindsight.compiler.files import read_referenced
    from hindsight.compiler.ltlmop.importer import import_project
    from hindsight.compiler.ltlmop.project import imported_files, is_ltlmop_spec, map_file_name
    from hindsight.compiler.ltlmop.units import scale_problem

    problem = None if args.scale is None else scale_problem(args.scale)
    if problem is not None:
        raise Failure(f"hindsight import-ltlmop: error: {problem}", USAGE)
    source = read_spec(args.project)
    if not is_ltlmop_spec(source.text):
        raise Failure(
            f"hindsight: error: '{args.project}' is not an LTLMoP project (it has no SETTINGS title line)"
        )
    diagnostics = Diagnostics()
    imported = import_project(
        source,
        read_referenced,  # the RegionFile and config: size cap, regular file, inside --root
        diagnostics,
        map_name=map_file_name(args.project),
        scale=args.scale,
    )
    if imported is None:
        raise Failure(render_all(diagnostics.items).rstrip("\n"))
    report(diagnostics.items, sys.stderr)
    stem = Path(args.project).stem
    output = Path(args.output) if args.output is not None else default_output(args.project, stem)
    files = imported_files(imported, stem)
    if imported.formulas is not None:  # raw LTL: no sentences to write, so the GR(1) it compiles to
        from hindsight.backends.gr1_text import emit_gr1
        from hindsight.compiler.diagnostics import CompileError
        from hindsight.compiler.ltlmop.project import compile_project

        try:  # its warnings are the import's, printed above
            files[f"{stem}.gr1"] = emit_gr1(compile_project(source, scale=args.scale).spec)
        except CompileError as error:
            raise Failure(render_all(error.diagnostics).rstrip("\n")) from None
    else:
        _check_mission(source, imported, output / f"{stem}.spec", args.scale)
    with staging(output) as stage:
        for name, text in files.items():
            write_text(stage / name, text)
    summary = imported.report.rstrip("\n").rsplit("\n", 1)[-1]
    pieces = len(imported.decomposition.pieces)
    sys.stdout.write(f"{args.project}: {summary}; {pieces} map regions -> {output}/{', '.join(files)}\n")
    return OK


def _check_mission(source: Source, imported: Imported, path: Path, scale: float | None) -> None:
    """Fail unless the imported mission compiles as written beside its map.

    The errors are shown on the lines of the LTLMoP project (the project compiled in place, whose
    sentences sit on their own lines); where only the written mission fails, on the mission's lines."""
    from hindsight.compiler.diagnostics import CompileError, render_all
    from hindsight.compiler.files import read_referenced
    from hindsight.compiler.ltlmop.project import compile_project
    from hindsight.compiler.pipeline import compile_source
    from hindsight.compiler.source import Source

    map_path = path.parent / imported.map_name

    def read(name: Path) -> str:
        return imported.map_text if name == map_path else read_referenced(name)

    try:
        compile_source(Source(str(path), imported.mission), read)
    except CompileError as error:
        try:
            compile_project(source, scale=scale)
            shown = error.diagnostics
        except CompileError as in_place:
            shown = in_place.diagnostics
        raise Failure(
            render_all(shown).rstrip("\n")
            + f"\nhindsight import-ltlmop: error: the imported mission would not compile; nothing written "
            f"to {path.parent}"
        ) from None
