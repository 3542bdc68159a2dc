"""export-ltlmop: our mission out as an LTLMoP project; import, export, import gives the same mission."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import pytest

from hindsight.compiler import gr1
from hindsight.compiler.diagnostics import Diagnostics, render_all
from hindsight.compiler.gr1 import Conjunct, Const, Not
from hindsight.compiler.ltlmop.exporter import export_mission
from hindsight.compiler.ltlmop.ltl_export import NotSayable, ltl_lines
from hindsight.compiler.ltlmop.project import compile_project, imported_files, translate_project
from hindsight.compiler.ltlmop.regions_file import read_regions
from hindsight.compiler.pipeline import compile_file, compile_source
from hindsight.compiler.source import Source
from tests.test_ltlmop_import import verdict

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
    exported = export_mission(compilation, name, form="structured")  # the sentences' round trip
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
    notes = export_mission(compilation, "x", form="structured").notes
    assert any("memory dialect" in note for note in notes)
    assert any("After each time" in note for note in notes)


def test_a_mission_its_english_cannot_say_goes_out_as_raw_ltl() -> None:
    compilation = compile_file(REPO / "specs" / "thesis" / "listing3_restaurant.spec")
    exported = export_mission(compilation, "listing3_restaurant")
    assert "parser: ltl\n" in exported.spec and exported.same_meaning
    assert any("exported as raw LTL" in note for note in exported.notes)
    body = exported.spec.split("Spec: # Specification in structured English\n")[1].splitlines()
    # each conjunct after the comment that says where it came from; regions by name, the robot's s.
    assert body[body.index("----") - 1] == "[]<>(TRUE)"
    assert "# s1 (line 7): Robot starts in entrance with false" in body
    assert "(entrance & !s.wear_tux)" in body
    assert "[]((next(s.m_truck) <-> (next(e.truck) | s.m_truck)))" in body
    assert not any("bit0" in line for line in body if not line.startswith("#"))
    customs = exported.spec.split("Customs: # List of custom propositions\n")[1].split("\n\n")[0]
    assert customs.splitlines() == [v.name for v in compilation.spec.variables if v.kind == "memory"]


def test_the_compilers_names_ltlmop_drops_are_renamed_in_a_raw_ltl_export() -> None:
    compilation = compile_file(REPO / "specs" / "ltlmop_forms.spec")
    exported = export_mission(compilation, "ltlmop_forms", form="ltl")
    assert "\nhs_add_to_Rooms\nhs_remove_from_Rooms\n" in exported.spec
    assert "[]((next(e.new_room) <-> next(s.hs_add_to_Rooms)))" in exported.spec
    assert "_add_to_Rooms" not in exported.spec.replace("hs_add_to_Rooms", "")


def test_a_goal_read_at_the_next_step_has_no_raw_ltl_and_the_sentences_go_out() -> None:
    spec = gr1.Spec(
        variables=(gr1.Variable("x", "sensor"), gr1.Variable("y", "action")),
        sys_liveness=(gr1.Conjunct(gr1.Next(gr1.Var("y")), gr1.Provenance("gr1")),),
    )
    with pytest.raises(NotSayable, match="next step"):
        ltl_lines(spec)
    assert ltl_lines(dataclasses.replace(spec, sys_liveness=())) == ["[]<>(TRUE)", "----", "[]<>(TRUE)"]


RAW_LTL_ROUND_TRIP = [
    "thesis/listing3_restaurant",
    "table-5.1/type4_until",
    "table-5.1/star2_env_eventually_only_once",
    "ltlmop_forms",
    "firefighting_unrealizable",
]


@pytest.mark.parametrize("name", RAW_LTL_ROUND_TRIP)
def test_a_raw_ltl_export_imports_back_with_the_same_verdict(name: str, tmp_path: Path) -> None:
    compilation = compile_file(REPO / "specs" / f"{name}.spec")
    stem = Path(name).name
    exported = export_mission(compilation, stem, form="ltl")
    assert "parser: ltl\n" in exported.spec
    (tmp_path / f"{stem}.spec").write_text(exported.spec, encoding="utf-8")
    (tmp_path / f"{stem}.regions").write_text(exported.regions, encoding="utf-8")
    again = compile_project(
        Source(str(tmp_path / f"{stem}.spec"), exported.spec), lambda p: Path(p).read_text(encoding="utf-8")
    )
    assert verdict(again.spec) == verdict(compilation.spec)


def test_a_goal_goes_out_with_bare_names_as_ltlmop_reads_it() -> None:
    # LTLMoP's 'Infinitely often' takes a bare condition: 'you were in living' there is a compile error
    compilation = compile_file(REPO / "specs" / "firefighting.spec")
    exported = export_mission(compilation, "firefighting")
    assert "Infinitely often (living or kitchen)\n" in exported.spec
    assert "you were in living" not in exported.spec
    assert any("LTLMoP's goals take bare names" in note for note in exported.notes)
    assert exported.same_meaning


def test_dynamic_groups_which_real_ltlmop_refuses_go_out_as_raw_ltl(tmp_path: Path) -> None:
    # LTLMoP's compiler refuses 'Add to Corners ...', 'remove from Corners' and 'always do X and do not Y'
    # (the groups fixture, as LTLMoP wrote it: compile-failed); the raw LTL of it LTLMoP solves
    import_into(REPO / "specs" / "ltlmop" / "groups" / "groups.spec", tmp_path)
    exported = export_mission(compile_file(tmp_path / "groups.spec"), "groups")
    assert "\nparser: ltl\n" in exported.spec and "hs_add_to_Corners" in exported.spec
