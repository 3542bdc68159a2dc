"""The one analysis both editors answer from (`hindsight.analysis`): the command line's diagnostics,
sentence templates that compile, fixes only where a hint names one, and Studio's live check built on it.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from hindsight.analysis import queries
from hindsight.analysis.document import analyze, analyze_scenario, analyze_spec
from hindsight.analysis.templates import PLACEHOLDER, TEMPLATES, Template, templates_for
from hindsight.compiler.diagnostics import CompileError, Diagnostic
from hindsight.compiler.header import HEADER_KEYS
from hindsight.compiler.pipeline import compile_source
from hindsight.compiler.source import Source
from hindsight.studio.analysis import check_map, check_mission, compile_text, confined_reader
from hindsight.studio.files import Folder

SPECS = Path(__file__).resolve().parent.parent / "specs"
FIREFIGHTING = (SPECS / "firefighting.spec").read_text(encoding="utf-8")
HEADER = (
    "map: maps/firefighting.map.yaml\n"
    "sensors: [person, fire]\n"
    "actions: [pick_up, drop]\n"
    "customs: [carrying_item]\n"
    "dialect: {dialect}\n"
    "---\n"
    "Group Rooms is kitchen, bedroom\n"
)
FILL = {
    "region": "kitchen",
    "sensor": "person",
    "action": "pick_up",
    "custom": "carrying_item",
    "group": "Rooms",
    "Name": "Wing",
    "false": "false",
}
BROKEN = (
    FIREFIGHTING.replace("Visit deck", "Visit dek"),  # an unknown name, with a hint
    FIREFIGHTING.replace("Visit deck", "Visit deck twice"),  # a sentence that does not parse
    FIREFIGHTING.replace("sensors: [person,", "sensors: [person, person,"),  # declared twice
    FIREFIGHTING.replace("maps/firefighting.map.yaml", "maps/nowhere.map.yaml"),  # the map is missing
    FIREFIGHTING.replace("dialect: classic", "dialect: kitchen"),  # a header value
)


def cli_diagnostics(path: Path, text: str) -> tuple[Diagnostic, ...]:
    """What `hindsight compile` reports for the text as the file `path`."""
    try:
        return compile_source(Source(str(path), text)).diagnostics
    except CompileError as error:
        return error.diagnostics


@pytest.mark.parametrize("text", BROKEN, ids=["unknown", "syntax", "twice", "no-map", "header"])
def test_diagnostics_are_the_command_lines(text: str) -> None:
    path = SPECS / "edited.spec"
    expected = cli_diagnostics(path, text)
    assert expected and any(d.severity == "error" for d in expected)
    assert analyze(str(path), text).diagnostics == expected


def test_names_and_the_map_are_known_while_a_sentence_is_wrong() -> None:
    analysis = analyze_spec(str(SPECS / "edited.spec"), BROKEN[1])
    assert analysis.compilation is None and analysis.world is not None
    names = queries.completion_names(analysis)
    assert names["regions"] == ["porch", "deck", "living", "kitchen", "bedroom", "hallway"]
    assert names["sensors"] == ["person", "fire", "hazardous_item"]
    assert names["actions"] == ["pick_up", "drop", "radio", "extinguish", "carrying_item", "alarm"]
    at = BROKEN[1].index("Visit deck twice") + 2
    hover = queries.hover(analysis, at)
    assert hover is not None and hover.markdown.startswith("**Visit deck twice**")
    assert "does not compile yet" in hover.markdown


@pytest.mark.parametrize("template", TEMPLATES, ids=[t.label for t in TEMPLATES])
def test_every_template_compiles_in_its_dialects(template: Template) -> None:
    assert {kind for _, kind in PLACEHOLDER.findall(template.snippet)} <= set(FILL)
    for dialect in template.dialects:
        text = HEADER.format(dialect=dialect) + template.plain(FILL) + "\n"
        compile_source(Source(str(SPECS / "template.spec"), text))  # raises on an error


def test_the_classic_dialect_is_offered_only_its_forms() -> None:
    classic = {t.label for t in templates_for("classic")}
    memory = {t.label for t in templates_for("memory")}
    assert classic < memory
    text = HEADER.format(dialect="classic") + "Visit kitchen\n"
    analysis = analyze_spec(str(SPECS / "template.spec"), text)
    offered = {
        c.label for c in queries.completions(analysis, text.index("Visit kitchen")) if c.kind == "template"
    }
    assert offered == classic


def test_a_fix_only_where_the_hint_names_one() -> None:
    text = BROKEN[0]
    analysis = analyze_spec(str(SPECS / "edited.spec"), text)
    at = text.index("Visit dek") + len("Visit ")
    [fix] = queries.fixes(analysis, at, at)
    assert (fix.replacement, text[fix.span.start : fix.span.end]) == ("deck", "dek")
    assert queries.fixes(analysis, 0, 10) == []  # the header has no problem
    twice = analyze_spec(str(SPECS / "edited.spec"), BROKEN[2])
    assert twice.diagnostics and queries.fixes(twice, 0, len(BROKEN[2])) == []  # no 'did you mean'


def test_a_scenario_is_checked_as_run_checks_it() -> None:
    text = (SPECS / "firefighting.scenario.yaml").read_text(encoding="utf-8")
    path = str(SPECS / "firefighting.scenario.yaml")
    assert [d for d in analyze_scenario(path, text).diagnostics if d.severity == "error"] == []
    broken = text.replace("start: porch", "start: cellar")
    [diagnostic] = [d for d in analyze(path, broken).diagnostics if d.severity == "error"]
    assert diagnostic.span is not None and broken[diagnostic.span.start : diagnostic.span.end] == "cellar"
    names = queries.completion_names(analyze(path, broken))
    assert "kitchen" in names["regions"] and names["sensors"] == ["person", "fire", "hazardous_item"]


def test_studios_check_is_the_analysis(tmp_path: Path) -> None:
    shutil.copytree(SPECS / "maps", tmp_path / "maps")
    folder = Folder.at(tmp_path)
    # a mission that compiles, with no conditional goal (whose vacuity check would solve a game)
    valid = HEADER.format(dialect="memory") + "Robot starts in porch\nVisit all Rooms\nAlways do pick_up\n"
    for text in (valid, *BROKEN):
        analysis = analyze_spec("mission.spec", text, confined_reader(folder))
        studio = check_mission(folder, "mission.spec", text)
        assert studio["ok"] == (analysis.compilation is not None)
        assert [d["code"] for d in studio["diagnostics"]] == [d.code for d in analysis.diagnostics]
        assert [d["message"] for d in studio["diagnostics"]] == [d.message for d in analysis.diagnostics]
        assert studio["names"] == queries.completion_names(analysis)
        assert studio["keywords"] == queries.keywords()
        if "nowhere.map.yaml" not in text:  # the map is drawn even while a sentence is wrong
            assert studio["map"]["regions"][0]["name"] == "porch"
        compilation, diagnostics = compile_text(folder, "mission.spec", text)
        assert (compilation is None) == (not studio["ok"]) and diagnostics == analysis.diagnostics
        if studio["ok"]:
            parsed = [s for s in analysis.sentences if s.index is not None]
            places = [(p["index"], p["start"], p["end"]) for p in studio["sentences"]]
            assert places == [(s.index, s.span.start, s.span.end) for s in parsed] and len(places) == 4
    assert check_mission(folder, "mission.spec", valid)["ok"]
    broken_map = check_map("maps/broken.map.yaml", "regions:\n  - name: a\n    points: [[0, 0], [1, 0]]\n")
    assert not broken_map["ok"] and [d["code"] for d in broken_map["diagnostics"]] == ["too-few-points"]


@pytest.mark.parametrize(
    ("written", "first"),
    [
        ("If you are sensing ", "sensor"),
        ("If you are sensing person then do ", "action"),
        ("If you are sensing person then do not pi", "action"),
        ("Always sense not f", "sensor"),
        ("Visit ki", "region"),
        ("If you were in ", "region"),
        ("", "region"),  # a sentence's start: the names in declaration order, the map's first
    ],
)
def test_the_names_the_words_before_ask_for_come_first(written: str, first: str) -> None:
    text = HEADER.format(dialect="memory") + written
    analysis = analyze_spec(str(SPECS / "template.spec"), text)
    offered = queries.completions(analysis, len(text))
    assert offered[0].kind == first
    names = [c for c in offered if c.kind not in ("template", "keyword")]
    assert {c.label for c in names} == {d.name for d in analysis.declarations}  # every name is offered


def test_a_header_setting_hovers_with_what_it_does() -> None:
    analysis = analyze_spec(str(SPECS / "firefighting.spec"), FIREFIGHTING)
    dialect_line = FIREFIGHTING.index("dialect: classic")
    for at in (dialect_line + 1, dialect_line + len("dialect: c")):  # the key, then its value
        found = queries.hover(analysis, at)
        assert found is not None and found.markdown.startswith("**dialect**: `memory`: an unconditional")
        assert found.markdown.endswith("(one of memory, classic; the first is the default)")
    person = queries.hover(analysis, FIREFIGHTING.index("person"))
    assert person is not None and person.markdown.startswith("**person**: sensor")  # a name: its declaration
    assert set(queries.SETTINGS) == set(HEADER_KEYS)
