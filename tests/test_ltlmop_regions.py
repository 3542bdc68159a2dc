"""LTLMoP .regions files: both layouts read, located diagnostics, and the readers fuzzed (no traceback)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hindsight.compiler.diagnostics import Diagnostics, render_all
from hindsight.compiler.ltlmop import codes
from hindsight.compiler.ltlmop.regions_file import RegionsFile, read_regions
from hindsight.compiler.ltlmop.spec_file import read_project
from hindsight.compiler.ltlmop.units import DEFAULT_SCALE, scaled
from hindsight.compiler.source import Source

FIXTURES = Path(__file__).resolve().parent.parent / "specs" / "ltlmop"


def read(text: str, path: str = "x.regions") -> tuple[RegionsFile | None, Diagnostics]:
    diagnostics = Diagnostics()
    return read_regions(Source(path, text), diagnostics), diagnostics


def fixture(name: str) -> str:
    return (FIXTURES / name).read_text(encoding="utf-8")


def test_json_layout_gives_absolute_pixel_points_and_transitions() -> None:
    regions, diagnostics = read(fixture("firefighting/firefighting.regions"))
    assert regions is not None and not diagnostics.items
    assert regions.layout == "json"
    assert regions.names == ("boundary", "porch", "deck", "bedroom", "living", "hallway", "kitchen")
    deck = regions.regions[2]
    assert deck.points == ((160, 200), (290, 200), (290, 300), (160, 300))
    assert [(t.first, t.second) for t in regions.transitions][:2] == [
        ("porch", "living"),
        ("porch", "hallway"),
    ]
    assert regions.transitions[0].faces == (((0, 200), (140, 200)),)


def test_tab_layout_reads_rect_and_relative_poly_points() -> None:
    regions, diagnostics = read(fixture("compat/compat.regions"))
    assert regions is not None and not diagnostics.items
    assert regions.layout == "tab"
    assert regions.names == ("boundary", "r1", "r2", "r3")
    assert regions.regions[2].points == (
        (200, 0),
        (300, 0),
        (300, 200),
        (200, 200),
    )  # rect from position/size
    assert regions.regions[3].points == ((300, 0), (400, 0), (400, 200), (300, 200))  # relative to position


def test_topology_only_regions_have_no_points() -> None:
    regions, _ = read(fixture("topology/topology.regions"))
    assert regions is not None and regions.topology_only
    assert len(regions.transitions) == 6


def test_pixels_become_metres_with_y_flipped() -> None:
    transform = scaled(DEFAULT_SCALE, [(0, 0), (0, 400)])
    assert transform.apply((140, 300)) == (1.4, 1.0)
    assert transform.apply((0, 400)) == (0.0, 0.0)
    assert scaled(0.05, [(0, 100)]).apply((20, 0)) == (1.0, 5.0)


BAD_JSON = """Regions: # Stored as JSON string
[
    {"name": "a", "type": "poly", "position": [0, 0], "size": [1, 1], "points": [[0, 0], [1, 0], [1, 1]],}
]
"""


def test_bad_json_is_located_where_the_reader_stopped() -> None:
    regions, diagnostics = read(BAD_JSON)
    assert regions is None
    (item,) = diagnostics.items
    assert item.code == codes.REGIONS_SYNTAX.code
    text = render_all(diagnostics.items)
    assert text.startswith("x.regions:3:105: error: the Regions section is not valid JSON: a comma before")
    assert "^" in text and "hint:" in text


def test_schema_errors_point_at_the_region_name() -> None:
    text = 'Regions:\n[\n  {"name": "hall", "type": "circle", "points": []}\n]\n'
    regions, diagnostics = read(text)
    assert regions is None
    (item,) = diagnostics.items
    assert item.code == codes.REGIONS_SCHEMA.code
    assert render_all(diagnostics.items).startswith(
        "x.regions:3:12: error: region 'hall' has type \"circle\""
    )


def test_unknown_names_in_obstacles_and_transitions_get_did_you_mean() -> None:
    text = fixture("firefighting/firefighting.regions").replace("porch\thallway", "porch\thalway")
    text = text.replace("Obstacles: # Names of regions to treat as obstacles\n", "Obstacles:\nkitchn\n")
    regions, diagnostics = read(text)
    assert regions is None
    messages = [(d.code, d.message, d.hint) for d in diagnostics.items]
    assert (
        codes.UNKNOWN_REGION.code,
        "Obstacles names region 'kitchn', which the file does not define",
        "did you mean 'kitchen'?",
    ) in messages
    assert any(m[1].startswith("a transition names region 'halway'") for m in messages)


def test_a_bad_number_in_the_tab_layout_is_underlined() -> None:
    text = "Regions:\nr1\tpoly\t0\t0\t2\t2\t1\t1\t1\t0\t0\t2\tx0\t2\t2\n"
    regions, diagnostics = read(text)
    assert regions is None
    rendered = render_all(diagnostics.items)
    assert rendered.startswith("x.regions:2:29: error: 'x0' in region 'r1' is not a number")
    assert "^^" in rendered


def test_a_file_without_regions_is_an_error() -> None:
    regions, diagnostics = read("Background:\nNone\n")
    assert regions is None and diagnostics.items[0].code == codes.REGIONS_SYNTAX.code


# ---------------------------------------------------------------- fuzzing


def _check_no_traceback(text: str) -> None:
    diagnostics = Diagnostics()
    result = read_regions(Source("f.regions", text), diagnostics)
    rendered = render_all(diagnostics.items)
    if result is None:
        assert diagnostics.has_errors and "f.regions" in rendered
    spec_diagnostics = Diagnostics()
    project = read_project(Source("f.spec", text), spec_diagnostics)
    if project is None:
        assert spec_diagnostics.has_errors
    render_all(spec_diagnostics.items)


SEEDS = [
    fixture(name)
    for name in (
        "firefighting/firefighting.regions",
        "compat/compat.regions",
        "topology/topology.regions",
        "firefighting/firefighting.spec",
        "compat/compat.spec",
    )
]
JSON_VALUES = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=True) | st.text(max_size=5),
    lambda inner: (
        st.lists(inner, max_size=4)
        | st.dictionaries(
            st.sampled_from(["name", "type", "position", "size", "points", "holeList", "color"]),
            inner,
            max_size=6,
        )
    ),
    max_leaves=20,
)


@st.composite
def mutated(draw: st.DrawFn) -> str:
    text = draw(st.sampled_from(SEEDS))
    lines = text.splitlines(keepends=True)
    for _ in range(draw(st.integers(0, 4))):
        if not lines:
            break
        index = draw(st.integers(0, len(lines) - 1))
        action = draw(st.sampled_from(["drop", "dup", "garble", "insert", "tab"]))
        if action == "drop":
            del lines[index]
        elif action == "dup":
            lines.insert(index, lines[index])
        elif action == "garble":
            lines[index] = draw(st.text(max_size=30)) + "\n"
        elif action == "tab":
            lines[index] = lines[index].replace("\t", draw(st.sampled_from([" ", "\t\t", ",", ""])))
        else:
            lines.insert(index, json.dumps(draw(JSON_VALUES)) + "\n")
    return "".join(lines)


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated())
def test_readers_never_raise_on_mutated_files(text: str) -> None:
    _check_no_traceback(text)


@settings(max_examples=60, deadline=None)
@given(st.lists(JSON_VALUES, max_size=4))
def test_json_regions_of_any_shape_give_diagnostics_not_tracebacks(items: list[object]) -> None:
    _check_no_traceback("Regions:\n" + json.dumps(items) + "\n")


@pytest.mark.fuzz
@settings(max_examples=5000, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated())
def test_readers_never_raise_on_mutated_files_long(text: str) -> None:
    _check_no_traceback(text)
