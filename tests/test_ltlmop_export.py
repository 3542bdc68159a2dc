"""export-ltlmop: our mission out as an LTLMoP project; import, export, import gives the same mission."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from hindsight.compiler.diagnostics import Diagnostics, render_all
from hindsight.compiler.gr1 import Conjunct, Const, Not
from hindsight.compiler.ltlmop.exporter import export_mission
from hindsight.compiler.ltlmop.project import imported_files, translate_project
from hindsight.compiler.ltlmop.regions_file import read_regions
from hindsight.compiler.pipeline import compile_file, compile_source
from hindsight.compiler.source import Source

REPO = Path(__file__).resolve().parent.parent
# Every fixture with sentences (a raw LTL project, parser: ltl, has no mission to export).
PROJECTS = sorted(
    spec.parent.name
    for spec in (REPO / "specs" / "ltlmop").glob("*/*.spec")
    if spec.parent.name != "errors" and not re.search(r"^parser:\s*ltl\s*$", spec.read_text(), re.MULTILINE)
)


def import_into(spec: Path, directory: Path) -> dict[str, str]:
    diagnostics = Diagnostics()
    translation = translate_project(
        Source(str(spec), spec.read_text(encoding="utf-8")),
        lambda p: Path(p).read_text(encoding="utf-8"),
        diagnostics,
    )
    assert translation is not None, render_all(diagnostics.items)
    files = imported_files(translation.imported, spec.stem)
    directory.mkdir(parents=True, exist_ok=True)
    for name, text in files.items():
        (directory / name).write_text(text, encoding="utf-8")
    return files


def without_comments(text: str) -> list[str]:
    return [line for line in text.splitlines() if line.strip() and not line.lstrip().startswith("#")]


def formulas(conjuncts: tuple[Conjunct, ...]) -> list[object]:
    """Return the formulas of conjuncts that say something (`not false` is left out, as on export)."""
    return [c.formula for c in conjuncts if c.formula not in (Const(True), Not(Const(False)))]


def without_obstacles(lines: list[str]) -> list[str]:
    """Return a map's lines without its obstacles: the export leaves them out (the regions exclude them)."""
    kept: list[str] = []
    skipping = False
    for line in lines:
        if not line.startswith(" "):
            skipping = line.startswith("obstacles:")
        if not skipping:
            kept.append(line)
    return kept


@pytest.mark.parametrize("name", PROJECTS)
def test_import_export_import_gives_the_same_mission(name: str, tmp_path: Path) -> None:
    first = import_into(REPO / "specs" / "ltlmop" / name / f"{name}.spec", tmp_path / "first")
    compilation = compile_file(tmp_path / "first" / f"{name}.spec")
    exported = export_mission(compilation, name)
    project = tmp_path / "project"
    project.mkdir()
    (project / f"{name}.spec").write_text(exported.spec, encoding="utf-8")
    (project / f"{name}.regions").write_text(exported.regions, encoding="utf-8")
    second = import_into(project / f"{name}.spec", tmp_path / "second")
    # 'Always not false' (an obstacle's sentence) says nothing and LTLMoP cannot read it: a comment
    said = [line for line in without_comments(first[f"{name}.spec"]) if line != "Always not false"]
    assert without_comments(second[f"{name}.spec"]) == said
    first_map = without_obstacles(without_comments(first[f"{name}.map.yaml"]))
    assert without_comments(second[f"{name}.map.yaml"]) == first_map
    again = compile_file(tmp_path / "second" / f"{name}.spec")
    assert formulas(again.spec.part("sys_safety")) == formulas(compilation.spec.part("sys_safety"))


def test_every_fixture_with_sentences_takes_the_round_trip() -> None:
    fixtures = {p.parent.name for p in (REPO / "specs" / "ltlmop").glob("*/*.spec")} - {"errors"}
    assert fixtures - set(PROJECTS) == {"raw_ltl", "raw_ltl_unreal"}


def test_the_exported_regions_are_ltlmop_json_with_transitions(tmp_path: Path) -> None:
    compilation = compile_file(REPO / "specs" / "firefighting.spec")
    exported = export_mission(compilation, "firefighting")
    diagnostics = Diagnostics()
    regions = read_regions(Source("firefighting.regions", exported.regions), diagnostics)
    assert regions is not None and not diagnostics.items
    # decompose: False, so LTLMoP takes every region in the file for a place: no boundary, no obstacles
    assert regions.layout == "json" and "boundary" not in regions.names and "fireplace" not in regions.names
    world = compilation.unit.world
    assert world is not None and list(regions.names) == [r.name for r in world.regions]
    assert not regions.obstacles
    assert any("obstacles are not exported (fireplace)" in note for note in exported.notes)
    pairs = {frozenset((t.first, t.second)) for t in regions.transitions}
    assert frozenset(("living", "kitchen")) in pairs and frozenset(("living", "deck")) not in pairs
    assert "======== SETTINGS ========" in exported.spec and "decompose: False" in exported.spec
    assert re.search(r"^Sensors:.*\nperson, 1\nfire, 1\nhazardous_item, 1$", exported.spec, re.MULTILINE)


def test_the_memory_dialect_is_flagged_on_export() -> None:
    compilation = compile_source(
        Source(
            str(REPO / "specs" / "x.spec"),
            "map: maps/firefighting.map.yaml\nsensors: [fire]\n---\nVisit porch\nAfter each time you have "
            "sensed fire, visit deck\n",
        )
    )
    notes = export_mission(compilation, "x").notes
    assert any("memory dialect" in note for note in notes)
    assert any("After each time" in note for note in notes)


def test_a_goal_goes_out_with_bare_names_as_ltlmop_reads_it() -> None:
    # LTLMoP's 'Infinitely often' takes a bare condition: 'you were in living' there is a compile error
    compilation = compile_file(REPO / "specs" / "firefighting.spec")
    exported = export_mission(compilation, "firefighting")
    assert "Infinitely often (living or kitchen)\n" in exported.spec
    assert "you were in living" not in exported.spec
    assert any("LTLMoP's goals take bare names" in note for note in exported.notes)
    assert exported.same_meaning
