"""Synthetic floor plans for topology-only maps: polygons whose shared edges are exactly the Transitions.

In: region names (file order) and the adjacent pairs. Out: one simple polygon per region, in metres,
such that two polygons share an edge exactly when the pair is listed, or None when the graph is not
planar (no floor plan can have it). The graph is drawn without crossings on an integer grid
(networkx's planar embedding, Chrobak-Payne positions); each region is a small disc at its vertex plus
the half of each of its edges that ends at the edge's midpoint, as thick strips that meet there, cap to
cap. The strips are thinner than a third of the smallest gap between two regions' parts, so regions
that are not listed never touch.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import shapely
from shapely import LineString, Point, Polygon

UNIT = 4.0  # metres between neighbouring grid points of the drawing
GRID = 1e-6
Coordinate = tuple[float, float]


def synthetic_plan(names: Sequence[str], pairs: Sequence[tuple[str, str]]) -> dict[str, Polygon] | None:
    """Return a polygon per region realizing exactly the adjacency `pairs`, or None if not planar."""
    if not names:  # every region is the boundary or an obstacle: the map reader says the map is empty
        return {}
    import networkx  # only topology-only LTLMoP maps need it, and it takes 0.1-0.2 s to import

    # networkx works on integer nodes: with names its sets would follow the string hash seed, and the
    # drawing (so the written map) would change from run to run.
    number = {name: i for i, name in enumerate(names)}
    graph = networkx.Graph()
    graph.add_nodes_from(range(len(names)))
    graph.add_edges_from(sorted({tuple(sorted((number[a], number[b]))) for a, b in pairs if a != b}))
    planar, embedding = networkx.check_planarity(graph)
    if not planar:
        return None
    raw = networkx.combinatorial_embedding_to_pos(embedding) if len(names) > 1 else {0: (0, 0)}
    where: dict[str, Coordinate] = {
        name: (UNIT * raw[number[name]][0], UNIT * raw[number[name]][1]) for name in names
    }
    edges = [(names[a], names[b]) for a, b in sorted(graph.edges())]
    halves: dict[str, list[LineString]] = {name: [] for name in names}
    for a, b in edges:
        middle = _midpoint(where[a], where[b])
        halves[a].append(LineString([where[a], middle]))
        halves[b].append(LineString([where[b], middle]))
    thickness = _thickness(names, where, halves, edges)
    polygons: dict[str, Polygon] = {}
    for name in names:
        parts: list[Polygon] = [
            Point(where[name]).buffer(thickness * (0.5 if halves[name] else 1.0), quad_segs=2)
        ]
        parts.extend(_strip(half, thickness) for half in halves[name])
        union = shapely.union_all([shapely.set_precision(p, GRID) for p in parts], grid_size=GRID)
        assert isinstance(union, Polygon), "a star of strips around one vertex is one polygon"
        polygons[name] = union
    # Shift the plan onto x, y >= 0 (by a grid multiple, so caps that coincide still coincide).
    left = min(p.bounds[0] for p in polygons.values())
    bottom = min(p.bounds[1] for p in polygons.values())
    dx, dy = round(-left, 6), round(-bottom, 6)
    return {
        name: Polygon([(round(x + dx, 6), round(y + dy, 6)) for x, y in polygon.exterior.coords])
        for name, polygon in polygons.items()
    }


def _midpoint(a: Coordinate, b: Coordinate) -> Coordinate:
    return ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)


def _thickness(
    names: Sequence[str],
    where: dict[str, Coordinate],
    halves: dict[str, list[LineString]],
    edges: Sequence[tuple[str, str]],
) -> float:
    """Return a strip width below a third of the closest approach of two different regions' parts."""
    parts = {name: [Point(where[name]), *halves[name]] for name in names}
    closest = UNIT
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            touching = (a, b) in edges or (b, a) in edges
            for first in parts[a]:
                for second in parts[b]:
                    halves_of_one_edge = (
                        touching
                        and isinstance(first, LineString)
                        and isinstance(second, LineString)
                        and first.coords[-1] == second.coords[-1]
                    )
                    if halves_of_one_edge:
                        continue  # they meet, cap to cap, at the edge's midpoint
                    closest = min(closest, first.distance(second))
    return round(min(closest / 3, UNIT / 4), 6)


def _strip(half: LineString, thickness: float) -> Polygon:
    """Return the strip along a half edge, with corners rounded so both halves share the cap exactly."""
    (x1, y1), (x2, y2) = half.coords[0], half.coords[-1]
    length = math.hypot(x2 - x1, y2 - y1)
    nx, ny = -(y2 - y1) / length * thickness / 2, (x2 - x1) / length * thickness / 2
    # The cap at the midpoint is written the same way from both halves: the offset along the edge's
    # normal, sign-normalized, so that both strips end on the same two (rounded) corners.
    if (nx, ny) < (0.0, 0.0):
        nx, ny = -nx, -ny
    corners = [(x1 + nx, y1 + ny), (x2 + nx, y2 + ny), (x2 - nx, y2 - ny), (x1 - nx, y1 - ny)]
    return Polygon([(round(x, 6), round(y, 6)) for x, y in corners])
