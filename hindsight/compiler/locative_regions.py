"""The shapes of locative phrases (`near A`, `within D of A`, `between A and B`) and the regions they reach.

In: a locative's kind, the polygons it names and its distance (in the map's units). Out: its shape
(`locative_shape`: A grown by the distance, A included; or the convex hull of A and B minus both, as
LTLMoP's parseLP builds them), and, on one of our maps, the regions a robot may stand in to be there
(`locative_regions`: each region with part of its area inside the shape, in map order). The LTLMoP
importer (compiler/ltlmop/locatives.py) cuts the shape out of its overlay instead.
"""

from __future__ import annotations

from collections.abc import Sequence

import shapely
from shapely import Geometry, Polygon

from hindsight.compiler import maps
from hindsight.compiler import syntax as s

QUAD_SEGMENTS = 2  # a grown region's rounded corners: 2 segments a quarter circle (the importer's too)


def locative_shape(kind: s.LocativeKind, parts: Sequence[Geometry], distance: float, grid: float) -> Geometry:
    """Return the points a locative names: A grown by `distance` (near, within), or between A and B."""
    if kind == "between":
        both = shapely.union_all(list(parts), grid_size=grid)
        return shapely.difference(shapely.convex_hull(both), both, grid_size=grid)
    return shapely.buffer(parts[0], distance, quad_segs=QUAD_SEGMENTS)


def locative_regions(locative: s.Locative, world: maps.Map) -> tuple[str, ...]:
    """Return the map regions with part of their area in the locative's shape, in map order.

    A robot's position is known by region, so `near A` holds in each region that comes within the
    distance of A (A itself included) and `between A and B` in each region that reaches into the
    hull of both (A and B left out). Names the map lacks are check_names' to report; they reach nothing.
    """
    polygons: dict[str, Polygon] = {region.name: region.polygon for region in world.regions}
    parts = [polygons[name.name] for name in locative.regions if name.name in polygons]
    if len(parts) != len(locative.regions):
        return ()
    shape = locative_shape(locative.kind, parts, locative.distance, maps.GRID_SIZE)
    named = {name.name for name in locative.regions}
    reached: list[str] = []
    for region in world.regions:
        if locative.kind == "between" and region.name in named:
            continue
        inside = shapely.intersection(polygons[region.name], shape, grid_size=maps.GRID_SIZE)
        if inside.area > maps.MIN_OVERLAP_AREA:
            reached.append(region.name)
    return tuple(reached)
