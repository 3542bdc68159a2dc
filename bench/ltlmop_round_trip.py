"""LTLMoP both ways against real LTLMoP: imports get LTLMoP's verdict, exports keep ours in LTLMoP.

In: LTLMoP projects (every fixture under specs/ltlmop with sentences, and with `--examples DIR` every
structured-English `.spec` below DIR, e.g. LTLMoP's own src/examples) and Hindsight missions (every
mission under specs/ that compiles and whose export means what it means here: as sentences, or as raw
LTL where LTLMoP's English cannot say it). An LTLMoP project is opened by `ltlmop-verdict` as it is
(LTLMoP's verdict), imported as `import-ltlmop` does and solved (ours), and its mission exported and
opened in LTLMoP again. A mission is solved, exported and opened in LTLMoP.

Out: a table, one row a project: ours, LTLMoP's on the original, LTLMoP's on the export, whether the
export keeps our verdict, how many of the user's region names the export keeps and how many sentences
it rewrites; the totals: how many projects get a verdict from us, how many the expected one (LTLMoP's
where it gives one, else the name's: unreal / unsynth / unsat in it means unrealizable), how many
exports keep our verdict. An export whose LTLMoP verdict differs from ours but equals LTLMoP's on the
original is counted apart: the difference is the import's (docs/ltlmop.md, Verdicts), not the export's.
Written to `--output` (bench/results/ltlmop-round-trip.md) with the command line. Exits 1 when an
export's verdict differs from ours and from LTLMoP's on the original.

The tool: $HINDSIGHT_LTLMOP_VERDICT, else ../shared/tools/ltlmop-reference/ltlmop-verdict beside the
checkout (compiler/ltlmop/reference.py). Each verdict runs with a time limit (`--timeout`, 300 s):
LTLMoP's decomposition is 2^n.
"""

from __future__ import annotations

import argparse
import re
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
from hindsight.compiler.ltlmop import reference  # noqa: E402
from hindsight.compiler.ltlmop.detect import is_ltlmop_spec  # noqa: E402
from hindsight.compiler.ltlmop.exporter import export_mission  # noqa: E402
from hindsight.compiler.ltlmop.project import compile_project, imported_files, translate_project  # noqa: E402
from hindsight.compiler.ltlmop.regions_file import read_regions  # noqa: E402
from hindsight.compiler.ltlmop.spec_file import read_project  # noqa: E402
from hindsight.compiler.pipeline import Compilation, compile_file  # noqa: E402
from hindsight.compiler.source import Source  # noqa: E402

SOLVED = ("realizable", "unrealizable")


@dataclass(frozen=True, slots=True)
class Row:
    name: str
    ours: str  # realizable / unrealizable, or why there is none: no-import, compile-failed, skipped
    original: str  # LTLMoP's verdict on the LTLMoP project; "-" for a mission
    theirs: str  # LTLMoP's verdict on the export; "-" when nothing was exported
    expected: str  # LTLMoP's verdict where it gives one, else the name's; "-" for a mission
    names_kept: int
    names_total: int
    rewritten: int
    sentences: int
    seconds: float

    @property
    def exported(self) -> bool:
        return self.theirs != "-"

    @property
    def kept(self) -> bool:
        return self.exported and self.ours == self.theirs

    @property
    def as_original(self) -> bool:
        """LTLMoP reads the export as it reads the original, which is not as we read it."""
        return self.exported and not self.kept and self.theirs == self.original


def expected_verdict(spec: Path, original: str) -> str:
    """LTLMoP's verdict where it gives one; else its test set's rule: unreal/unsynth/unsat fail."""
    if original in SOLVED:
        return original
    return "unrealizable" if re.search(r"unreal|unsynth|unsat", spec.name, re.IGNORECASE) else "realizable"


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


def our_verdict_on_project(spec: Path) -> tuple[str, Compilation | None]:
    """Return our verdict on an LTLMoP project compiled in place, and the compilation."""
    try:
        compilation = compile_project(Source(str(spec), spec.read_text(encoding="utf-8")))
    except CompileError:
        return "compile-failed", None
    except (OSError, UnicodeDecodeError):
        return "no-import", None
    return our_verdict(compilation), compilation


def export_row(
    name: str, mission: Path, original: Path | None, work: Path, timeout: float
) -> tuple[str, str, int, int, int, int, float] | None:
    """Export a mission and open it in LTLMoP: (ours, LTLMoP's, names kept, names, rewritten, sentences,
    seconds); None when it is not LTLMoP's to say (a compile error, or a sentence LTLMoP has not)."""
    try:
        compilation = compile_file(mission)
    except (CompileError, OSError):
        return None
    exported = export_mission(compilation, mission.stem)
    if original is None and not exported.same_meaning:
        return None  # a sentence LTLMoP's structured English does not have, or the memory dialect
    ours = our_verdict(compilation)
    project = work / "export" / re.sub(r"\W", "_", name)
    project.mkdir(parents=True)
    (project / f"{mission.stem}.spec").write_text(exported.spec, encoding="utf-8")
    (project / f"{mission.stem}.regions").write_text(exported.regions, encoding="utf-8")
    started = time.monotonic()
    theirs = reference.verdict(project / f"{mission.stem}.spec", timeout)
    seconds = time.monotonic() - started
    written = sentences_of(exported.spec, str(project / f"{mission.stem}.spec"))
    exported_regions = read_regions(Source("x.regions", exported.regions), Diagnostics())
    exported_names = set(exported_regions.names) if exported_regions is not None else set()
    if original is not None:
        users = user_region_names(original)
        before = sentences_of(original.read_text(encoding="utf-8"), str(original))
    else:
        world = compilation.unit.world
        users = [region.name for region in world.regions] if world is not None else []
        before = written
    rewritten = sum(1 for a, b in zip(before, written, strict=False) if a != b) + abs(
        len(before) - len(written)
    )
    kept = sum(1 for n in users if n in exported_names)
    return ours, theirs, kept, len(users), rewritten, len(before), seconds


def project_row(name: str, spec: Path, work: Path, index: int, timeout: float) -> Row:
    """An LTLMoP project: LTLMoP's verdict, ours on the import, and the export's round trip."""
    original = reference.verdict(spec, timeout)
    ours, _ = our_verdict_on_project(spec)
    expected = expected_verdict(spec, original)
    mission = import_mission(spec, work / "import" / str(index)) if ours in SOLVED else None
    found = export_row(name, mission, spec, work, timeout) if mission is not None else None
    if found is None:
        return Row(name, ours, original, "-", expected, 0, 0, 0, 0, 0.0)
    _, theirs, kept, users, rewritten, sentences, seconds = found
    return Row(name, ours, original, theirs, expected, kept, users, rewritten, sentences, seconds)


def mission_row(name: str, spec: Path, work: Path, timeout: float) -> Row | None:
    found = export_row(name, spec, None, work, timeout)
    if found is None:
        return None
    ours, theirs, kept, users, rewritten, sentences, seconds = found
    return Row(name, ours, "-", theirs, "-", kept, users, rewritten, sentences, seconds)


def is_structured(text: str) -> bool:
    """An LTLMoP project in structured English: its parser option is absent or `structured`."""
    found = re.search(r"^parser:[ \t]*(\S+)", text, re.MULTILINE)
    return is_ltlmop_spec(text) and (found is None or found[1] == "structured")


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
            if is_structured(spec.read_text(encoding="utf-8", errors="replace")):
                found.append((f"example {spec.relative_to(folder)}", spec, True))
    return found


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--examples", type=Path, action="append", default=[], metavar="DIR")
    parser.add_argument("--only", metavar="REGEX", help="only the projects whose row name matches")
    parser.add_argument("--timeout", type=float, default=300.0, metavar="S")
    parser.add_argument("--output", type=Path, default=ROOT / "bench" / "results" / "ltlmop-round-trip.md")
    args = parser.parse_args()
    problem = reference.why_not_runnable()
    if problem is not None:
        sys.stderr.write(f"ltlmop_round_trip: {problem}\n")
        return 2
    rows: list[Row] = []
    skipped: list[str] = []
    with tempfile.TemporaryDirectory() as scratch:
        work = Path(scratch)
        todo = [c for c in candidates(args.examples) if args.only is None or re.search(args.only, c[0])]
        for index, (name, spec, is_project) in enumerate(todo, 1):
            sys.stderr.write(f"[{index}/{len(todo)}] {name}\n")
            row = project_row(name, spec, work, index, args.timeout) if is_project else None
            if not is_project:
                row = mission_row(name, spec, work, args.timeout)
            if row is None:
                skipped.append(name)
                continue
            rows.append(row)
            sys.stderr.write(
                f"    ours {row.ours}, LTLMoP {row.original} on the original, {row.theirs} on the export\n"
            )
    command = " ".join(["python", "bench/ltlmop_round_trip.py", *sys.argv[1:]])
    text = table(rows, skipped, command)
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(text, encoding="utf-8")
    sys.stdout.write(text)
    return 0 if all(row.kept or row.as_original for row in rows if row.exported) else 1


def table(rows: list[Row], skipped: list[str], command: str) -> str:
    lines = [
        "# LTLMoP both ways, against real LTLMoP",
        "",
        f"Command: `{command}` (LTLMoP's verdicts by `ltlmop-verdict`: its own compiler and JTLV).",
        "",
        "| project | ours | LTLMoP on the original | expected | LTLMoP on the export | export keeps ours "
        "| region names kept | sentences rewritten | s |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        same = (
            "-" if not row.exported else "yes" if row.kept else "as original" if row.as_original else "**no**"
        )
        lines.append(
            f"| {row.name} | {row.ours} | {row.original} | {row.expected} | {row.theirs} | {same} | "
            f"{row.names_kept}/{row.names_total} | {row.rewritten}/{row.sentences} | {row.seconds:.1f} |"
        )
    lines.append("")
    for kind in ("fixture", "example"):
        projects = [r for r in rows if r.name.startswith(kind)]
        if projects:
            verdicts = sum(r.ours in SOLVED for r in projects)
            right = sum(r.ours == r.expected for r in projects)
            lines.append(
                f"- {kind}s (LTLMoP projects imported): {len(projects)}; **{verdicts}** get a verdict from "
                f"us, **{right}** the expected one."
            )
    if not any(r.name.startswith("example") for r in rows):
        lines.append(
            "- examples: none (no `--examples DIR`, or no structured LTLMoP project below it; LTLMoP's "
            "`src/examples` are not part of the reference tool's tree)."
        )
    differ = [r for r in rows if r.ours in SOLVED and r.expected in SOLVED and r.ours != r.expected]
    if differ:
        lines.append(
            "- ours differs from the expected verdict: "
            + ", ".join(f"{r.name} (ours {r.ours}, expected {r.expected})" for r in differ)
            + " (docs/ltlmop.md, Verdicts, says why for each fixture)."
        )
    exported = [r for r in rows if r.exported]
    kept = sum(r.kept for r in exported)
    apart = sum(r.as_original for r in exported)
    names = sum(r.names_kept for r in exported), sum(r.names_total for r in exported)
    rewritten = sum(r.rewritten for r in exported), sum(r.sentences for r in exported)
    lines.append(
        f"- exports opened in LTLMoP: {len(exported)}; **{kept}** keep our verdict, {apart} get LTLMoP's "
        f"verdict on the original (which differs from ours), {len(exported) - kept - apart} neither. "
        f"Region names kept: {names[0]} of {names[1]}; sentences rewritten: {rewritten[0]} of "
        f"{rewritten[1]}."
    )
    if skipped:
        lines += [
            "",
            "Missions not exported (a compile error, or sentences LTLMoP's structured English has not): "
            + ", ".join(skipped)
            + ".",
        ]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    sys.exit(main())
