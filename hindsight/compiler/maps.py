"""The map domain: regions, obstacles, adjacency and the region encoding, apart from any file format.

In: named simple polygons in metres (from a map file, an LTLMoP project, a scenario or a discovery).
Out: a `Map` of regions in order, obstacles and adjacency (two regions are adjacent when their
boundaries share a segment of positive length), and `code`/`decode` between a region's name and the
values of its encoding variables. The geometry constants say when shapes touch or overlap. Region
order is the order given; the binary region encoding numbers regions by it. Readers with diagnostics
live elsewhere (`map_reader.py` for map files).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import shapely
from shapely import Polygon, STRtree

from hindsight.compiler.gr1 import RegionEncoding
from hindsight.compiler.names import BIT_PATTERN, NAME_PATTERN, RESERVED, RESYNTHESIZE
from hindsight.compiler.source import Source, Span

Point = tuple[float, float]

# Metres. Boundaries closer than TOLERANCE count as touching, so coordinates that differ only by
# floating-point rounding still share their edge; a shared stretch shorter than MIN_SHARED_LENGTH
# is a corner touch, not a doorway; an intersection smaller than MIN_OVERLAP_AREA is rounding.
TOLERANCE = 1e-7
MIN_SHARED_LENGTH = 1e-4
MIN_OVERLAP_AREA = 1e-6
# Intersections are computed on a nanometre grid: GEOS's floating-point overlay can return a whole
# polygon as the intersection of two thin neighbours whose shared edge is not axis-aligned (found
# by the random floor-plan test); with a fixed precision the overlay is robust.
GRID_SIZE = 1e-9


# ---------------------------------------------------------------- the map


@dataclass(frozen=True, slots=True)
class Region:
    """A named simple polygon; `span` is where its name is written in the file that described it."""

    name: str
    points: tuple[Point, ...]
    span: Span = field(compare=False)

    @property
    def polygon(self) -> Polygon:
        return Polygon(self.points)


@dataclass(frozen=True, slots=True)
class Map:
    """Regions in order, obstacles (geometry only, no variable), and sorted neighbour names."""

    source: Source
    regions: tuple[Region, ...]
    obstacles: tuple[Region, ...]
    adjacency: tuple[tuple[str, ...], ...]  # adjacency[i]: the neighbours of regions[i], sorted
    _index: dict[str, int] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        assert len(self.adjacency) == len(self.regions), "one neighbour list per region"
        object.__setattr__(self, "_index", {region.name: i for i, region in enumerate(self.regions)})

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(region.name for region in self.regions)

    def index(self, name: str) -> int:
        """Return the position of a region in the map (its number in the binary encoding)."""
        return self._index[name]

    def neighbours(self, name: str) -> tuple[str, ...]:
        """Return the sorted names of the regions adjacent to a region."""
        return self.adjacency[self._index[name]]

    def area(self, name: str) -> float:
        """Return the area of a region in square metres."""
        return float(self.regions[self._index[name]].polygon.area)


def build_map(source: Source, regions: Sequence[Region], obstacles: Sequence[Region] = ()) -> Map:
    """Return the map of already checked regions, with adjacency computed from their polygons."""
    return Map(source, tuple(regions), tuple(obstacles), compute_adjacency(regions))


def add_region(world: Map, region: Region) -> Map:
    """Return the map with an already checked region appended after the others (a discovery)."""
    return build_map(world.source, (*world.regions, region), world.obstacles)


def name_problem(name: str) -> str | None:
    """Return why a name cannot name a region (as the end of a sentence), or None when it can."""
    if NAME_PATTERN.match(name) is None:
        return "is not a single word of letters, digits and '_' starting with a letter or '_'"
    if name.lower() in RESERVED:
        return f"is the reserved word '{name.lower()}'"
    if BIT_PATTERN.match(name):
        return "is reserved for the binary region encoding (bit0, bit1, ...)"
    if name.lower() == RESYNTHESIZE:
        return "is the name of the re-synthesize action, which the compiler declares itself"
    return None


# ---------------------------------------------------------------- geometry


def compute_adjacency(regions: Sequence[Region]) -> tuple[tuple[str, ...], ...]:
    """Return, for each region, the sorted names of the regions whose boundary shares a segment with it."""
    polygons = [region.polygon for region in regions]
    pairs = candidate_pairs(polygons)
    neighbours: list[set[str]] = [set() for _ in regions]
    if pairs:
        boundaries = shapely.boundary(polygons)
        near = shapely.buffer(boundaries, TOLERANCE, quad_segs=1)
        shared = shapely.length(
            shapely.intersection(
                [boundaries[i] for i, _ in pairs], [near[j] for _, j in pairs], grid_size=GRID_SIZE
            )
        )
        for (i, j), length in zip(pairs, shared, strict=True):
            if length > MIN_SHARED_LENGTH:
                neighbours[i].add(regions[j].name)
                neighbours[j].add(regions[i].name)
    return tuple(tuple(sorted(names)) for names in neighbours)


def shared_boundary_length(a: Polygon, b: Polygon) -> float:
    """Return the length of a's boundary that lies on b's boundary (within TOLERANCE)."""
    near = b.boundary.buffer(TOLERANCE, quad_segs=1)
    return float(shapely.intersection(a.boundary, near, grid_size=GRID_SIZE).length)


def overlap_area(a: Polygon, b: Polygon) -> float:
    """Return the area two polygons share (overlap when above MIN_OVERLAP_AREA)."""
    return float(shapely.area(shapely.intersection(a, b, grid_size=GRID_SIZE)))


def candidate_pairs(polygons: Sequence[Polygon]) -> list[tuple[int, int]]:
    """Return the index pairs i < j whose polygons come within TOLERANCE, found with an STRtree."""
    if len(polygons) < 2:
        return []
    found = STRtree(polygons).query(polygons, predicate="dwithin", distance=TOLERANCE)
    return sorted({(int(i), int(j)) for i, j in zip(found[0], found[1], strict=True) if i < j})


# ---------------------------------------------------------------- the region encoding


def code(encoding: RegionEncoding, region: str) -> dict[str, bool]:
    """Return the values of the encoding variables that mean `region`."""
    return dict(zip(encoding.bits, encoding.codes[encoding.regions.index(region)], strict=True))
