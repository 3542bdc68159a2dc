"""Exports against real LTLMoP: does the project `export-ltlmop` writes keep our verdict in LTLMoP?

In: LTLMoP projects (every fixture under specs/ltlmop with sentences, and with `--examples DIR` every
`.spec` below DIR, e.g. LTLMoP's own src/examples), and Hindsight missions (every mission under specs/
that compiles and that LTLMoP's structured English can say, i.e. the export has no notes). An LTLMoP
project is imported first (as `import-ltlmop` does) and its mission exported; a mission is exported.
Each export is opened by `ltlmop-verdict` (LTLMoP's own compiler and JTLV), and its verdict compared
with Hindsight's on the same mission.

Out: a table, one row a project: our verdict, LTLMoP's on the export, whether they agree, how many of
the user's region names the export keeps and how many sentences it rewrites; the totals; written to
`--output` (bench/results/ltlmop-round-trip.md) with the command line. Exits 1 when a verdict differs.

The tool: $HINDSIGHT_LTLMOP_VERDICT, else ../shared/tools/ltlmop-reference/ltlmop-verdict beside the
checkout. Each verdict runs with a time limit (`--timeout`, 300 s): LTLMoP's decomposition is 2^n.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from hindsight.backends import solver  # noqa: E402 - after making the repository importable
from hindsight.compiler.diagnostics import CompileError, Diagnostics  # noqa: E402
from hindsight.compiler.ltlmop.exporter import export_mission  # noqa: E402
from hindsight.compiler.ltlmop.project import imported_files, translate_project  # noqa: E402
from hindsight.compiler.ltlmop.regions_file import read_regions  # noqa: E402
from hindsight.compiler.ltlmop.spec_file import is_ltlmop_spec, read_project  # noqa: E402
from hindsight.compiler.pipeline import Compilation, compile_file  # noqa: E402
from hindsight.compiler.source import Source  # noqa: E402

DEFAULT_TOOL = ROOT.parent / "shared" / "tools" / "ltlmop-reference" / "ltlmop-verdict"


@dataclass(frozen=True, slots=True)
class Row:
    name: str
    ours: str
    theirs: str
    names_kept: int
    names_total: int
    rewritten: int
    sentences: int
    seconds: float

    @property
    def kept(self) -> bool:
        return self.ours == self.theirs


def tool() -> Path:
    """Return the ltlmop-verdict script: the environment's override, else the one beside the checkout."""
    override = os.environ.get("HINDSIGHT_LTLMOP_VERDICT")
    return Path(override) if override else DEFAULT_TOOL


def ltlmop_verdict(spec: Path, timeout: float) -> str:
    """Return LTLMoP's verdict on a project: realizable, unrealizable, compile-failed, exception, timeout."""
    try:
        done = subprocess.run(
            [str(tool()), str(spec)], capture_output=True, text=True, timeout=timeout, check=False
        )
    except subprocess.TimeoutExpired:
        return "timeout"
    found = re.findall(r"^VERDICT (\S+)", done.stdout, re.MULTILINE)
    return found[-1] if found else f"no-verdict (exit {done.returncode})"


def our_verdict(compilation: Compilation) -> str:
    result = solver.solve(compilation.spec, strategy=False)
    return "realizable" if isinstance(result, solver.Realizable) else "unrealizable"


def sentences_of(project_text: str, source_path: str) -> list[str]:
    """Return an LTLMoP project's sentences (comments and blank lines left out), whitespace folded."""
    project = read_project(Source(source_path, project_text), Diagnostics())
    if project is None:
        return []
    return [
        " ".join(line.text.partition("#")[0].split())
        for line in project.spec
        if line.text.partition("#")[0].strip()
    ]


def user_region_names(spec: Path) -> list[str]:
    """Return the region names of an LTLMoP project a user wrote: not the boundary, not the obstacles."""
    project = read_project(Source(str(spec), spec.read_text(encoding="utf-8")), Diagnostics())
    if project is None or project.region_file is None:
        return []
    path = spec.parent / project.region_file.value
    regions = read_regions(Source(str(path), path.read_text(encoding="utf-8")), Diagnostics())
    if regions is None:
        return []
    obstacles = {name for name, _ in regions.obstacles}
    return [n for n in regions.names if n.lower() != "boundary" and n not in obstacles]


def import_mission(spec: Path, into: Path) -> Path | None:
    """Import an LTLMoP project into `into` as import-ltlmop does; None when it does not import."""
    diagnostics = Diagnostics()
    source = Source(str(spec), spec.read_text(encoding="utf-8"))
    try:
        translation = translate_project(source, lambda p: Path(p).read_text(encoding="utf-8"), diagnostics)
    except (OSError, UnicodeDecodeError):
        return None
    if translation is None or translation.imported.formulas is not None:
        return None
    into.mkdir(parents=True, exist_ok=True)
    for name, text in imported_files(translation.imported, spec.stem).items():
        (into / name).write_text(text, encoding="utf-8")
    return into / f"{spec.stem}.spec"


def sweep_one(name: str, mission: Path, original: Path | None, work: Path, timeout: float) -> Row | None:
    """Export a compiled mission, open it in LTLMoP and compare; None when it is not LTLMoP's to say."""
    try:
        compilation = compile_file(mission)
    except (CompileError, OSError):
        return None
    exported = export_mission(compilation, mission.stem)
    if original is None and exported.notes:
        return None  # a sentence LTLMoP's structured English does not have
    ours = our_verdict(compilation)
    project = work / "export" / name.replace("/", "_")
    project.mkdir(parents=True)
    (project / f"{mission.stem}.spec").write_text(exported.spec, encoding="utf-8")
    (project / f"{mission.stem}.regions").write_text(exported.regions, encoding="utf-8")
    started = time.monotonic()
    theirs = ltlmop_verdict(project / f"{mission.stem}.spec", timeout)
    seconds = time.monotonic() - started
    written = sentences_of(exported.spec, str(project / f"{mission.stem}.spec"))
    exported_regions = read_regions(Source("x.regions", exported.regions), Diagnostics())
    exported_names = set(exported_regions.names) if exported_regions is not None else set()
    if original is not None:
        users = user_region_names(original)
        before = sentences_of(original.read_text(encoding="utf-8"), str(original))
    else:
        users = [region.name for region in compilation.unit.world.regions] if compilation.unit.world else []
        before = written
    rewritten = sum(1 for a, b in zip(before, written, strict=False) if a != b) + abs(
        len(before) - len(written)
    )
    kept = sum(1 for n in users if n in exported_names)
    return Row(name, ours, theirs, kept, len(users), rewritten, len(before), seconds)


def candidates(examples: list[Path]) -> list[tuple[str, Path, bool]]:
    """Return (name, path, is an LTLMoP project) for every project and mission the sweep takes."""
    found: list[tuple[str, Path, bool]] = []
    for spec in sorted((ROOT / "specs" / "ltlmop").glob("*/*.spec")):
        if spec.parent.name != "errors":
            found.append((f"fixture {spec.parent.name}", spec, True))
    for spec in sorted((ROOT / "specs").rglob("*.spec")):
        parts = spec.relative_to(ROOT / "specs").parts
        if parts[0] in ("ltlmop", "errors") or is_ltlmop_spec(spec.read_text(encoding="utf-8")):
            continue
        found.append((f"mission {spec.relative_to(ROOT / 'specs')}", spec, False))
    for folder in examples:
        for spec in sorted(folder.rglob("*.spec")):
            text = spec.read_text(encoding="utf-8", errors="replace")
            if is_ltlmop_spec(text):
                found.append((f"example {spec.relative_to(folder)}", spec, True))
    return found


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--examples", type=Path, action="append", default=[], metavar="DIR")
    parser.add_argument("--only", metavar="REGEX", help="only the projects whose row name matches")
    parser.add_argument("--timeout", type=float, default=300.0, metavar="S")
    parser.add_argument("--output", type=Path, default=ROOT / "bench" / "results" / "ltlmop-round-trip.md")
    args = parser.parse_args()
    if not tool().exists():
        sys.stderr.write(f"ltlmop_round_trip: no ltlmop-verdict at {tool()} (set HINDSIGHT_LTLMOP_VERDICT)\n")
        return 2
    rows: list[Row] = []
    skipped: list[str] = []
    with tempfile.TemporaryDirectory() as scratch:
        work = Path(scratch)
        todo = [c for c in candidates(args.examples) if args.only is None or re.search(args.only, c[0])]
        for index, (name, spec, is_project) in enumerate(todo, 1):
            sys.stderr.write(f"[{index}/{len(todo)}] {name}\n")
            mission = import_mission(spec, work / "import" / str(index)) if is_project else spec
            row = (
                sweep_one(name, mission, spec if is_project else None, work, args.timeout)
                if mission
                else None
            )
            if row is None:
                skipped.append(name)
                continue
            rows.append(row)
            sys.stderr.write(f"    ours {row.ours}, LTLMoP {row.theirs} ({row.seconds:.1f} s)\n")
    text = table(rows, skipped, " ".join(["python", "bench/ltlmop_round_trip.py", *sys.argv[1:]]))
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(text, encoding="utf-8")
    sys.stdout.write(text)
    return 0 if all(row.kept for row in rows) else 1


def table(rows: list[Row], skipped: list[str], command: str) -> str:
    kept = sum(row.kept for row in rows)
    lines = [
        "# Exports opened in real LTLMoP",
        "",
        f"Command: `{command}` (LTLMoP's verdicts by `ltlmop-verdict`, its compiler and JTLV).",
        "",
        "| project | ours | LTLMoP on the export | same | region names kept | sentences rewritten | s |",
        "|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        lines.append(
            f"| {row.name} | {row.ours} | {row.theirs} | {'yes' if row.kept else '**no**'} | "
            f"{row.names_kept}/{row.names_total} | {row.rewritten}/{row.sentences} | {row.seconds:.1f} |"
        )
    names = sum(r.names_kept for r in rows), sum(r.names_total for r in rows)
    rewritten = sum(r.rewritten for r in rows), sum(r.sentences for r in rows)
    lines += [
        "",
        f"**{kept} of {len(rows)}** exports keep their verdict in LTLMoP. Region names kept: "
        f"{names[0]} of {names[1]}; sentences rewritten: {rewritten[0]} of {rewritten[1]}.",
    ]
    if skipped:
        lines += [
            "",
            "Not exported (no mission to export, a compile error, or sentences LTLMoP cannot say): "
            + ", ".join(skipped)
            + ".",
        ]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    sys.exit(main())
