"""Map files: adjacency (shared edge, corner touch, partial overlap), diagnostics with carets, examples."""

from __future__ import annotations

import itertools
import math
import re
from collections import deque
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hindsight.compiler.diagnostics import Diagnostic, Diagnostics, render
from hindsight.compiler.map_reader import load_map
from hindsight.compiler.maps import Map, Region, add_region, build_map, code
from hindsight.compiler.passes.encode_regions import EncodingKind, region_encoding
from hindsight.compiler.source import Source, Span

ROOT = Path(__file__).resolve().parent.parent
MAPS = ROOT / "specs" / "maps"
ERROR_MAPS = ROOT / "specs" / "errors" / "maps"
ERROR_CODES = (
    "map-syntax",
    "map-schema",
    "bad-region-name",
    "duplicate-region",
    "too-few-points",
    "self-intersecting-region",
    "overlapping-regions",
    "empty-map",
)


def load(text: str, path: str = "test.map.yaml") -> tuple[Map | None, tuple[Diagnostic, ...]]:
    diagnostics = Diagnostics()
    world = load_map(Source(path, text), diagnostics)
    return world, diagnostics.items


def load_file(path: Path) -> tuple[Map | None, tuple[Diagnostic, ...]]:
    return load(path.read_text(), str(path.relative_to(ROOT)))


def rect(name: str, x0: float, y0: float, x1: float, y1: float) -> str:
    return f"  - name: {name}\n    points: [[{x0}, {y0}], [{x1}, {y0}], [{x1}, {y1}], [{x0}, {y1}]]\n"


def regions(*entries: str) -> str:
    return "regions:\n" + "".join(entries)


def underlined(rendered: str) -> str:
    """Return the text above the first caret run of a rendered diagnostic."""
    lines = rendered.split("\n")
    for above, below in itertools.pairwise(lines):
        carets = re.search(r"\^+", below)
        if carets and below.startswith("       | "):
            text = above.split(" | ", 1)[1]
            offset = len("       | ")
            return text[carets.start() - offset : carets.end() - offset]
    raise AssertionError(f"no carets in:\n{rendered}")


def errors(items: tuple[Diagnostic, ...]) -> list[Diagnostic]:
    return [item for item in items if item.severity == "error"]


# ---------------------------------------------------------------- adjacency


def test_regions_sharing_an_edge_are_adjacent() -> None:
    world, items = load(regions(rect("a", 0, 0, 4, 3), rect("b", 4, 0, 8, 3)))
    assert world is not None and items == ()
    assert world.adjacency == (("b",), ("a",))


def test_regions_touching_at_a_corner_are_not_adjacent() -> None:
    text = regions(rect("a", 0, 0, 4, 3), rect("b", 4, 3, 8, 6), rect("c", 4, 0, 8, 3))
    world, _ = load(text)
    assert world is not None
    assert world.neighbours("a") == ("c",)
    assert world.neighbours("b") == ("c",)
    assert world.neighbours("c") == ("a", "b")


def test_partly_overlapping_collinear_edges_are_adjacent() -> None:
    # a's top edge runs x 0..6, b's bottom edge x 2..10: no vertex of one lies on a vertex of the other.
    world, items = load(regions(rect("a", 0, 0, 6, 3), rect("b", 2, 3, 10, 5)))
    assert world is not None and items == ()
    assert world.adjacency == (("b",), ("a",))


def test_a_t_junction_makes_both_small_regions_adjacent_to_the_long_one() -> None:
    text = regions(rect("hall", 0, 0, 10, 2), rect("left", 0, 2, 5, 5), rect("right", 5, 2, 10, 5))
    world, _ = load(text)
    assert world is not None
    assert world.neighbours("hall") == ("left", "right")
    assert world.neighbours("left") == ("hall", "right")


def test_parallel_edges_with_a_gap_are_not_adjacent() -> None:
    world, items = load(regions(rect("a", 0, 0, 4, 3), rect("b", 4.01, 0, 8, 3)))
    assert world is not None
    assert world.adjacency == ((), ())
    assert [item.code for item in items] == ["isolated-region", "isolated-region"]


def test_edges_that_differ_only_by_rounding_are_adjacent() -> None:
    x = 0.1 + 0.2  # 0.30000000000000004
    world, _ = load(regions(rect("a", 0, 0, 0.3, 1), rect("b", x, 0, 1, 1)))
    assert world is not None
    assert world.adjacency == (("b",), ("a",))


def test_a_shared_edge_shorter_than_a_tenth_of_a_millimetre_is_a_corner() -> None:
    world, _ = load(regions(rect("a", 0, 0, 4, 3), rect("b", 4, 2.99999, 8, 6)))
    assert world is not None
    assert world.adjacency == ((), ())


def test_adjacency_lists_are_sorted_by_name_and_symmetric() -> None:
    text = regions(
        rect("m", 0, 0, 2, 2), rect("z", 2, 0, 4, 2), rect("a", -2, 0, 0, 2), rect("k", 0, 2, 2, 4)
    )
    world, _ = load(text)
    assert world is not None
    assert world.neighbours("m") == ("a", "k", "z")
    for region in world.names:
        for other in world.neighbours(region):
            assert region in world.neighbours(other)


def test_a_thousand_regions_load_and_grid_corners_do_not_count() -> None:
    side = 32  # how fast: bench/map_load.py (speed is measured in benchmarks, not asserted here)
    text = regions(*(rect(f"c{i}_{j}", i, j, i + 1, j + 1) for i in range(side) for j in range(side)))
    world, items = load(text)
    assert world is not None and errors(items) == []
    assert len(world.regions) == side * side
    assert world.neighbours("c5_5") == ("c4_5", "c5_4", "c5_6", "c6_5")
    assert world.neighbours("c0_0") == ("c0_1", "c1_0")


# ---------------------------------------------------------------- the Map type


def test_map_helpers_follow_file_order() -> None:
    text = regions(rect("porch", 0, 0, 4, 3), rect("deck", 4, 0, 8, 2.5))
    text += "obstacles:\n" + rect("pillar", 1, 1, 1.5, 1.5)
    world, items = load(text)
    assert world is not None and items == ()
    assert world.names == ("porch", "deck")
    assert world.index("deck") == 1
    assert world.area("porch") == pytest.approx(12.0)
    assert world.area("deck") == pytest.approx(10.0)
    assert world.neighbours("porch") == ("deck",)
    assert [o.name for o in world.obstacles] == ["pillar"]
    assert world.regions[0].points == ((0.0, 0.0), (4.0, 0.0), (4.0, 3.0), (0.0, 3.0))


def test_region_span_is_the_name_in_the_file() -> None:
    text = regions(rect("porch", 0, 0, 4, 3), rect("deck", 4, 0, 8, 3))
    world, _ = load(text)
    assert world is not None
    for region in world.regions:
        assert text[region.span.start : region.span.end] == region.name


def test_regions_compare_without_spans() -> None:
    points = ((0.0, 0.0), (1.0, 0.0), (1.0, 1.0))
    assert Region("a", points, Span(0, 1)) == Region("a", points, Span(5, 6))


def test_build_map_computes_adjacency_for_new_regions() -> None:
    square = ((0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0))
    right = tuple((x + 1, y) for x, y in square)
    world = build_map(Source("m", ""), [Region("a", square, Span(0, 0)), Region("b", right, Span(0, 0))])
    assert world.adjacency == (("b",), ("a",))


def test_add_region_appends_after_the_file_regions_and_recomputes_adjacency() -> None:
    square = ((0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0))
    world = build_map(Source("m", ""), [Region("a", square, Span(0, 0))])
    grown = add_region(world, Region("b", tuple((x, y + 1) for x, y in square), Span(0, 0)))
    assert grown.names == ("a", "b") and grown.adjacency == (("b",), ("a",)) and world.names == ("a",)


@pytest.mark.parametrize("kind", ["binary", "one-hot"])
def test_code_and_decode_are_inverse_over_the_region_encoding(kind: EncodingKind) -> None:
    world, _ = load(regions(*(rect(f"r{i}", i, 0, i + 1, 1) for i in range(5))))
    assert world is not None
    encoding = region_encoding(world, kind)
    for name in world.names:
        bits = code(encoding, name)
        assert set(bits) == set(encoding.bits) and encoding.decode(bits) == name
    assert encoding.decode({bit: True for bit in encoding.bits}) is None  # 111 and all-on name no region


def test_numbers_may_be_ints_floats_or_exponents_and_a_closing_point_is_allowed() -> None:
    text = "regions:\n  - name: a\n    points: [[0, 0], [1e1, 0.0], [10, 1_0], [0, 10], [0, 0]]\n"
    world, items = load(text)
    assert world is not None and items == ()
    assert world.area("a") == pytest.approx(100.0)


@pytest.mark.parametrize("bad", ["'1'", ".inf", "true", "[1]", "null"])
def test_a_coordinate_must_be_a_finite_number(bad: str) -> None:
    text = f"regions:\n  - name: a\n    points: [[0, 0], [{bad}, 0], [1, 1]]\n"
    world, items = load(text)
    assert world is None
    assert [(i.code, i.message) for i in items] == [
        ("map-schema", "a point of region 'a' is not a pair of finite numbers")
    ]
    assert underlined(render(items[0])) == f"[{bad}, 0]"


# ---------------------------------------------------------------- the example maps


def connected(world: Map) -> bool:
    seen, todo = {world.names[0]}, deque([world.names[0]])
    while todo:
        for other in world.neighbours(todo.popleft()):
            if other not in seen:
                seen.add(other)
                todo.append(other)
    return len(seen) == len(world.regions)


@pytest.mark.parametrize("path", sorted(MAPS.glob("*.map.yaml")), ids=lambda p: p.name)
def test_example_maps_load_cleanly_and_every_region_is_reachable(path: Path) -> None:
    world, items = load_file(path)
    assert world is not None
    assert items == ()
    assert connected(world)


def test_firefighting_house() -> None:
    world, _ = load_file(MAPS / "firefighting.map.yaml")
    assert world is not None
    assert world.names == ("porch", "deck", "living", "kitchen", "bedroom", "hallway")
    assert world.adjacency == (
        ("living",),
        ("kitchen",),
        ("hallway", "kitchen", "porch"),
        ("deck", "hallway", "living"),
        ("hallway",),
        ("bedroom", "kitchen", "living"),
    )
    # living and deck touch at a corner only
    corner = set(world.regions[world.index("living")].points) & set(world.regions[world.index("deck")].points)
    assert corner == {(6.0, 3.0)}
    assert [o.name for o in world.obstacles] == ["fireplace"]


def test_restaurant() -> None:
    world, _ = load_file(MAPS / "restaurant.map.yaml")
    assert world is not None
    assert world.names == ("entrance", "check_in_desk", "loading_dock", "kitchen", "room1", "room2", "room3")
    assert world.neighbours("entrance") == ("check_in_desk",)
    assert world.neighbours("loading_dock") == ("kitchen",)
    assert world.neighbours("check_in_desk") == ("entrance", "kitchen", "room1", "room2", "room3")


def test_classroom() -> None:
    world, _ = load_file(MAPS / "classroom.map.yaml")
    assert world is not None
    assert world.names == ("hall1", "hall2", "classroom1", "classroom2", "office1")
    assert world.adjacency == (
        ("classroom1", "hall2", "office1"),
        ("classroom2", "hall1"),
        ("hall1",),
        ("hall2",),
        ("hall1",),
    )


def test_example1_has_the_thesis_adjacency() -> None:
    world, _ = load_file(MAPS / "example1.map.yaml")
    assert world is not None
    assert world.names == ("r0", "r1", "r2", "r3")
    edges = {frozenset((a, b)) for a in world.names for b in world.neighbours(a)}
    assert edges == {frozenset(pair) for pair in (("r0", "r2"), ("r1", "r2"), ("r2", "r3"))}


# ---------------------------------------------------------------- diagnostics

# For each error map: the code, the start of the first error's message, the text under its carets.
ERROR_CASES = {
    "map-syntax": (
        "the map is not valid YAML: expected ',' or ']', but got '-' (while parsing a flow sequence that "
        "starts on line 4)",
        "-",
    ),
    "map-schema": ("unknown key 'point' in a region", "point"),
    "bad-region-name": (
        "region name 'living room' is not a single word of letters, digits and '_' starting with a letter "
        "or '_'",
        "living room",
    ),
    "duplicate-region": ("region 'kitchen' is defined twice", "kitchen"),
    "too-few-points": ("region 'wall' has 2 distinct points, a polygon needs at least 3", "[[4, 0], [4, 3]]"),
    "self-intersecting-region": (
        "the boundary of region 'deck' crosses or touches itself at (6, 1.5)",
        "[[4, 0], [8, 3], [8, 0], [4, 3]]",
    ),
    "overlapping-regions": ("regions 'living' and 'kitchen' overlap (4 m²)", "kitchen"),
    "empty-map": ("the map has no regions", "[]"),
}


def test_there_is_one_error_map_per_code() -> None:
    assert sorted(p.name.removesuffix(".map.yaml") for p in ERROR_MAPS.glob("*.map.yaml")) == sorted(
        ERROR_CODES
    )
    assert sorted(ERROR_CASES) == sorted(ERROR_CODES)


@pytest.mark.parametrize("code", ERROR_CODES)
def test_each_error_map_reports_its_code_at_the_right_place(code: str) -> None:
    world, items = load_file(ERROR_MAPS / f"{code}.map.yaml")
    assert world is None
    found = errors(items)
    assert {item.code for item in found} == {code}
    message, under = ERROR_CASES[code]
    rendered = render(found[0])
    assert rendered.startswith(f"specs/errors/maps/{code}.map.yaml:")
    assert f"error: {message} [{code}]" in rendered
    assert underlined(rendered) == under
    assert found[0].hint


def test_map_schema_reports_every_problem_of_the_file_and_suggests_the_key() -> None:
    _, items = load_file(ERROR_MAPS / "map-schema.map.yaml")
    assert [(i.code, i.message, i.hint) for i in items] == [
        ("map-schema", "unknown key 'point' in a region", "did you mean 'points'?"),
        (
            "map-schema",
            "a point of region 'deck' is not a pair of finite numbers",
            "write each point as [x, y] in metres, for example [2.5, 0]",
        ),
    ]


def test_bad_region_names_all_reported() -> None:
    _, items = load_file(ERROR_MAPS / "bad-region-name.map.yaml")
    assert [underlined(render(i)) for i in items] == ["living room", "not"]
    assert items[1].message == "region name 'not' is the reserved word 'not'"


@pytest.mark.parametrize(
    ("name", "problem"),
    [
        ("2nd_floor", "is not a single word"),
        ("TRUE", "is the reserved word 'true'"),
        ("Or", "is the reserved word 'or'"),
        ("bit3", "is reserved for the binary region encoding"),
        ("porch-2", "is not a single word"),
        ("Visit", "is the reserved word 'visit'"),  # the spec's words, not only the operators
        ("stay", "is the reserved word 'stay'"),
    ],
)
def test_bad_region_name_variants(name: str, problem: str) -> None:
    _, items = load(regions(rect(name, 0, 0, 1, 1)))
    assert [i.code for i in items] == ["bad-region-name"]
    assert items[0].message.startswith(f"region name '{name}' {problem}")
    assert underlined(render(items[0])) == name


def test_an_obstacle_may_not_take_a_region_name() -> None:
    text = regions(rect("porch", 0, 0, 4, 3)) + "obstacles:\n" + rect("porch", 1, 1, 2, 2)
    _, items = load(text)
    assert [(i.code, i.message) for i in items] == [("duplicate-region", "obstacle 'porch' is defined twice")]
    assert items[0].hint == "the first 'porch' is the region on line 2; rename one of them"
    assert underlined(render(items[0])) == "porch"
    assert items[0].span == Span(text.rindex("porch"), text.rindex("porch") + 5)


def test_obstacles_may_lie_inside_regions() -> None:
    text = regions(rect("porch", 0, 0, 4, 3)) + "obstacles:\n" + rect("pillar", 1, 1, 2, 2)
    world, items = load(text)
    assert world is not None and items == ()


def test_overlap_by_containment_names_both_regions() -> None:
    _, items = load(regions(rect("big", 0, 0, 10, 10), rect("small", 2, 2, 3, 3)))
    assert [(i.code, i.message) for i in items] == [
        ("overlapping-regions", "regions 'big' and 'small' overlap (1 m²)")
    ]
    assert underlined(render(items[0])) == "small"


def test_every_error_of_a_file_is_reported_in_one_run() -> None:
    text = regions(
        rect("a", 0, 0, 4, 4),
        rect("b", 2, 0, 6, 4),  # overlaps a
        rect("a", 10, 0, 11, 1),  # duplicate
        "  - name: line\n    points: [[20, 0], [21, 0]]\n",  # too few points
        rect("and", 30, 0, 31, 1),  # reserved
    )
    world, items = load(text)
    assert world is None
    assert [i.code for i in items] == [
        "overlapping-regions",
        "duplicate-region",
        "too-few-points",
        "bad-region-name",
    ]


def test_collinear_points_enclose_no_area() -> None:
    _, items = load("regions:\n  - name: a\n    points: [[0, 0], [1, 0], [2, 0]]\n")
    assert [(i.code, i.message) for i in items] == [
        ("self-intersecting-region", "region 'a' encloses no area (its points lie on one line)")
    ]


@pytest.mark.parametrize(
    ("text", "message", "under"),
    [
        ("regions: 3\n", "'regions' must be a list of regions", "3"),
        ("region:\n" + rect("a", 0, 0, 1, 1), "unknown key 'region' in the map", "region"),
        ("obstacles: []\n", "the map has no 'regions' list", "obstacles"),
        ("regions:\n  - porch\n", "a region must be a mapping with 'name' and 'points'", "porch"),
        ("regions:\n  - points: [[0, 0], [1, 0], [1, 1]]\n", "a region has no 'name'", "points"),
        ("regions:\n  - name: a\n", "region 'a' has no 'points'", "a"),
        (
            "regions:\n  - name: a\n    points: 5\n",
            "the points of region 'a' must be a list of [x, y] pairs",
            "5",
        ),
        ("regions:\n  - name: [a]\n    points: [[0, 0], [1, 0], [1, 1]]\n", "a region needs a name", "[a]"),
        (
            "regions:\n  - name: a\n    name: b\n    points: [[0, 0], [1, 0], [1, 1]]\n",
            "key 'name' appears twice in a region",
            "name",
        ),
    ],
)
def test_schema_errors_point_at_the_offending_node(text: str, message: str, under: str) -> None:
    world, items = load(text)
    assert world is None
    assert [i.code for i in items] == ["map-schema"]
    assert items[0].message.startswith(message)
    assert underlined(render(items[0])).startswith(under)


def test_an_unknown_key_suggests_the_right_one() -> None:
    _, items = load("regoins:\n" + rect("a", 0, 0, 1, 1))
    assert [(i.message, i.hint) for i in items] == [
        ("unknown key 'regoins' in the map", "did you mean 'regions'?")
    ]


@pytest.mark.parametrize(("text", "under"), [("", ""), ("# nothing here\n", "#"), ("regions:\n", "")])
def test_an_empty_file_or_list_is_an_empty_map(text: str, under: str) -> None:
    world, items = load(text)
    assert world is None
    assert [i.code for i in items] == ["empty-map"]
    assert underlined(render(items[0])) == under


def test_a_character_yaml_rejects_is_a_syntax_error() -> None:
    _, items = load("regions:\n  - name: a\x07b\n")
    assert [(i.code, i.message) for i in items] == [
        ("map-syntax", "the map is not valid YAML: a character that YAML does not allow (#x0007)")
    ]
    assert items[0].span == Span(20, 21)


def test_nonconvex_regions_load_without_a_warning() -> None:
    """The runtime's planner crosses any shape, so an L-shaped region is an ordinary region."""
    text = "regions:\n  - name: ell\n    points: [[0, 0], [4, 0], [4, 1], [1, 1], [1, 4], [0, 4]]\n"
    world, items = load(text)
    assert world is not None and "ell" in world.names
    assert not items


def test_isolated_regions_warn_but_a_single_region_map_does_not() -> None:
    _, items = load(regions(rect("a", 0, 0, 1, 1), rect("b", 1, 0, 2, 1), rect("c", 5, 5, 6, 6)))
    assert [(i.code, i.message) for i in items] == [
        ("isolated-region", "region 'c' shares no edge with another region")
    ]
    assert underlined(render(items[0])) == "c"
    _, alone = load(regions(rect("a", 0, 0, 1, 1)))
    assert alone == ()


def test_diagnostics_are_added_to_an_existing_log() -> None:
    diagnostics = Diagnostics()
    diagnostics.error("unknown-name", "earlier problem", None, None)
    world = load_map(Source("m.map.yaml", regions(rect("a", 0, 0, 1, 1))), diagnostics)
    assert world is not None  # an earlier error elsewhere does not fail this map


# ---------------------------------------------------------------- random floor plans against an oracle

Box = tuple[int, int, int, int]  # x0, y0, x1, y1


@st.composite
def floor_plans(draw: st.DrawFn, most: int) -> list[Box]:
    """Cut a rectangle by random guillotine cuts into rooms, then knock out a few rooms."""
    boxes: list[Box] = [(0, 0, draw(st.integers(4, 40)), draw(st.integers(4, 40)))]
    for _ in range(draw(st.integers(0, most - 1))):
        index = draw(st.integers(0, len(boxes) - 1))
        x0, y0, x1, y1 = boxes[index]
        vertical = draw(st.booleans())
        low, high = (x0, x1) if vertical else (y0, y1)
        if high - low < 2:
            continue
        cut = draw(st.integers(low + 1, high - 1))
        first, second = (
            ((x0, y0, cut, y1), (cut, y0, x1, y1)) if vertical else ((x0, y0, x1, cut), (x0, cut, x1, y1))
        )
        boxes[index : index + 1] = [first, second]
    keep = draw(st.lists(st.booleans(), min_size=len(boxes), max_size=len(boxes)))
    kept = [box for box, kept in zip(boxes, keep, strict=True) if kept or len(boxes) == 1]
    return kept or boxes[:1]


def boxes_adjacent(a: Box, b: Box) -> bool:
    """Exact integer oracle: a common vertical or horizontal side of positive length."""
    ax0, ay0, ax1, ay1 = a
    bx0, by0, bx1, by1 = b
    side_by_side = (ax1 == bx0 or bx1 == ax0) and min(ay1, by1) - max(ay0, by0) > 0
    stacked = (ay1 == by0 or by1 == ay0) and min(ax1, bx1) - max(ax0, bx0) > 0
    return side_by_side or stacked


def plan_text(boxes: list[Box], rotations: list[int], angle: float = 0.0) -> str:
    """Write the rooms as a map, each polygon starting at a different corner and some clockwise.

    The whole plan is turned by `angle` (radians), which keeps the adjacency but makes every shared
    edge a pair of floating-point segments that agree only up to rounding.
    """
    cos, sin = math.cos(angle), math.sin(angle)
    items = []
    for i, ((x0, y0, x1, y1), turn) in enumerate(zip(boxes, rotations, strict=True)):
        corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
        corners = corners[turn % 4 :] + corners[: turn % 4]
        if turn >= 4:
            corners.reverse()
        turned = [(x * cos - y * sin, x * sin + y * cos) for x, y in corners] if angle else corners
        points = ", ".join(f"[{x!r}, {y!r}]" for x, y in turned)
        items.append(f"  - name: room{i}\n    points: [{points}]\n")
    return regions(*items)


def check_plan(boxes: list[Box], rotations: list[int], angle: float = 0.0) -> None:
    world, items = load(plan_text(boxes, rotations, angle))
    assert world is not None and errors(items) == []
    for i, a in enumerate(boxes):
        expected = tuple(sorted(f"room{j}" for j, b in enumerate(boxes) if j != i and boxes_adjacent(a, b)))
        assert world.neighbours(f"room{i}") == expected


@settings(max_examples=40, deadline=None)
@given(st.data())
def test_random_floor_plans_match_the_exact_adjacency(data: st.DataObject) -> None:
    boxes = data.draw(floor_plans(12))
    rotations = data.draw(st.lists(st.integers(0, 7), min_size=len(boxes), max_size=len(boxes)))
    check_plan(boxes, rotations, data.draw(st.sampled_from([0.0, 0.3, math.pi / 7, 1.0])))


@pytest.mark.fuzz
@settings(max_examples=2000, deadline=None)
@given(st.data())
def test_random_floor_plans_match_the_exact_adjacency_at_length(data: st.DataObject) -> None:
    boxes = data.draw(floor_plans(60))
    rotations = data.draw(st.lists(st.integers(0, 7), min_size=len(boxes), max_size=len(boxes)))
    check_plan(boxes, rotations, data.draw(st.sampled_from([0.0, 0.3, math.pi / 7, 1.0])))


def test_thin_neighbours_on_a_turned_plan_share_an_edge_and_do_not_overlap() -> None:
    # Without a fixed-precision overlay, GEOS returns the whole first room as the intersection.
    world, items = load(plan_text([(1, 4, 2, 20), (2, 2, 3, 20)], [1, 3], 0.4487989505128276))
    assert world is not None and items == ()
    assert world.adjacency == (("room1",), ("room0",))
