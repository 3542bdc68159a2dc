"""The decomposition: free space, overlaps split, holes cut, convexify, repairs, topology-only plans."""

from __future__ import annotations

from pathlib import Path

import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely import Polygon, box

from hindsight.compiler import map_reader, maps
from hindsight.compiler.diagnostics import Diagnostics
from hindsight.compiler.ltlmop import codes
from hindsight.compiler.ltlmop.decompose import Decomposition, Shape, convex_parts, decompose, is_convex
from hindsight.compiler.ltlmop.importer import Imported, import_project
from hindsight.compiler.ltlmop.topology import synthetic_plan
from hindsight.compiler.source import Source

FIXTURES = Path(__file__).resolve().parent.parent / "specs" / "ltlmop"


def imported(name: str) -> tuple[Imported, Diagnostics]:
    path = FIXTURES / name
    diagnostics = Diagnostics()
    result = import_project(
        Source(str(path), path.read_text(encoding="utf-8")),
        lambda p: Path(p).read_text(encoding="utf-8"),
        diagnostics,
        map_name="x.map.yaml",
    )
    assert result is not None, diagnostics.items
    return result, diagnostics


def loaded(result: Imported) -> maps.Map:
    diagnostics = Diagnostics()
    world = map_reader.load_map(Source("x.map.yaml", result.map_text), diagnostics)
    assert world is not None and not diagnostics.has_errors, diagnostics.items
    return world


def test_pixel_gaps_are_crossed_through_the_free_space_others() -> None:
    result, diagnostics = imported("gaps/gaps.spec")
    world = loaded(result)
    free = result.decomposition.pieces_of("others")
    assert world.names == ("office", "lab", "store", *free)
    assert len(free) > 1 and all(name.startswith("others_") for name in free)  # convexify: True
    for room in ("office", "lab", "store"):  # 4 px apart: no room shares an edge with another
        assert world.neighbours(room) and set(world.neighbours(room)) <= set(free)
    mismatches = [d for d in diagnostics.items if d.code == codes.TRANSITION_MISMATCH.code]
    assert [d.message.split(",")[0] for d in mismatches] == [
        "Transitions lists lab-office",
        "Transitions lists lab-store",
    ]
    # The pillar is an obstacle: out of the free space, kept as geometry for the runtime.
    others = shapely.union_all([r.polygon for r in world.regions if r.name in free])
    assert world.obstacles[0].name == "pillar"
    assert others.intersection(world.obstacles[0].polygon).area < 1e-9
    assert all(is_convex(r.polygon) for r in world.regions)


def test_free_space_is_the_boundary_minus_regions_minus_obstacles() -> None:
    result, _ = imported("gaps/gaps.spec")
    world = loaded(result)
    total = sum(r.polygon.area for r in world.regions) + sum(o.polygon.area for o in world.obstacles)
    assert abs(total - 6.0 * 3.0) < 1e-6


def test_self_touching_wall_and_spike_are_repaired_and_said() -> None:
    result, diagnostics = imported("walls/walls.spec")
    repaired = [d for d in diagnostics.items if d.code == codes.REPAIRED_POLYGON.code]
    assert len(repaired) == 2
    wall = next(d for d in repaired if "'wall'" in d.message)
    assert "make_valid made 2 polygons" in wall.message and "(2, 2)" in wall.message
    assert "east" in result.report and "make_valid" in result.report
    world = loaded(result)
    assert len(world.obstacles) == 2  # the figure eight is two triangles touching at a point
    free = result.decomposition.pieces_of("others")
    assert world.names == ("west", "east", *free)
    neighbours = {name for piece in free for name in world.neighbours(piece)}
    assert {"west", "east"} <= neighbours and world.neighbours("west")[0].startswith("others")


def square(name: str, x: float, y: float, w: float, h: float) -> Shape:
    return Shape(name, box(x, y, x + w, y + h), None)


def test_overlapping_regions_are_split_and_keep_their_names_through_the_mapping() -> None:
    notes: list[str] = []
    result = decompose(
        [square("a", 0, 0, 2, 2), square("b", 1, 0, 2, 2)],
        square("boundary", 0, 0, 4, 2),
        [],
        decompose_map=True,
        convexify=False,
        notes=notes,
    )
    assert [(p.name, p.covers, round(p.polygon.area, 6)) for p in result.pieces] == [
        ("a_only", ("a",), 2.0),
        ("a_b", ("a", "b"), 2.0),
        ("b_only", ("b",), 2.0),
        ("others", (), 2.0),
    ]
    assert result.pieces_of("a") == ("a_only", "a_b") and result.pieces_of("others") == ("others",)


def test_a_piece_with_a_hole_is_cut_into_pieces_without() -> None:
    notes: list[str] = []
    result = decompose(
        [square("room", 1, 1, 1, 1)],
        square("boundary", 0, 0, 3, 3),
        [],
        decompose_map=True,
        convexify=False,
        notes=notes,
    )
    others = [p for p in result.pieces if not p.covers]
    assert len(others) == 2 and all(not p.polygon.interiors for p in others)
    assert abs(sum(p.polygon.area for p in others) - 8.0) < 1e-9
    assert any("cut at x" in note for note in notes)


def test_convexify_cuts_an_l_shaped_room_into_convex_parts() -> None:
    ell = Polygon([(0, 0), (3, 0), (3, 1), (1, 1), (1, 3), (0, 3)])
    parts = convex_parts(ell)
    assert all(is_convex(p) for p in parts) and len(parts) == 2
    assert abs(sum(p.area for p in parts) - ell.area) < 1e-9
    assert abs(shapely.union_all(parts).symmetric_difference(ell).area) < 1e-9


def test_topology_only_maps_get_geometry_with_exactly_the_listed_adjacency() -> None:
    result, _ = imported("topology/topology.spec")
    world = loaded(result)
    assert world.names == ("hall", "office", "lab", "storage", "kitchen")
    assert dict(zip(world.names, world.adjacency, strict=True)) == {
        "hall": ("kitchen", "lab", "office", "storage"),
        "office": ("hall", "lab"),
        "lab": ("hall", "kitchen", "office"),
        "storage": ("hall",),
        "kitchen": ("hall", "lab"),
    }
    assert "synthetic geometry" in result.report


def test_a_non_planar_topology_cannot_be_drawn() -> None:
    names = ["a", "b", "c", "d", "e"]
    assert synthetic_plan(names, [(x, y) for x in names for y in names if x < y]) is None


@settings(max_examples=25, deadline=None)
@given(
    st.lists(
        st.tuples(st.integers(0, 8), st.integers(0, 8), st.integers(1, 4), st.integers(1, 4)),
        min_size=1,
        max_size=5,
    ),
    st.booleans(),
)
def test_pieces_tile_the_boundary_and_each_region_is_its_pieces(
    rectangles: list[tuple[int, int, int, int]], convexify: bool
) -> None:
    shapes = [square(f"r{i}", x, y, w, h) for i, (x, y, w, h) in enumerate(rectangles)]
    boundary = square("boundary", 0, 0, 12, 12)
    result: Decomposition = decompose(shapes, boundary, [], decompose_map=True, convexify=convexify, notes=[])
    polygons = [p.polygon for p in result.pieces]
    assert abs(sum(p.area for p in polygons) - 144.0) < 1e-6
    for i, first in enumerate(polygons):
        assert first.is_valid and not first.interiors
        for second in polygons[i + 1 :]:
            assert first.intersection(second).area < 1e-6
    by_name = {p.name: p.polygon for p in result.pieces}
    for shape in shapes:
        pieces = shapely.union_all([by_name[name] for name in result.pieces_of(shape.name)])
        assert shapely.symmetric_difference(pieces, shape.geometry).area < 1e-6
    diagnostics = Diagnostics()
    text = "regions:\n" + "".join(
        f"  - name: {p.name}\n    points: {[list(c) for c in list(p.polygon.exterior.coords)[:-1]]}\n"
        for p in result.pieces
    )
    assert map_reader.load_map(Source("m.map.yaml", text), diagnostics) is not None, diagnostics.items
