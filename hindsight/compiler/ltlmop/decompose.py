"""The decomposition of an LTLMoP map into pieces, as a planar overlay with shapely.

In: a `RegionsFile` (pixels), a `PixelTransform`, the locative regions to add and the `decompose` /
`convexify` options. Out: a `Decomposition`: pieces (simple polygons in metres, each named) that the
map loader reads as regions, the obstacles, the mapping from each user region to its pieces (so the
mission keeps the user's names), and a note for every change. Polygons that touch or cross themselves
are repaired with make_valid; with `decompose` the free space `others` is the boundary minus the
regions minus the obstacles, and the regions are split where they overlap (one overlay of all the
boundaries, not LTLMoP's 2^n subsets); pieces with holes are cut into pieces without, and convexify
cuts each non-convex piece into convex parts (triangles merged greedily, Hertel-Mehlhorn).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

import shapely
from shapely import Geometry, LineString, MultiPolygon, Polygon
from shapely.geometry.polygon import orient
from shapely.ops import split

from hindsight.compiler.diagnostics import Diagnostics
from hindsight.compiler.ltlmop import codes
from hindsight.compiler.ltlmop.regions_file import RegionsFile, RegionShape
from hindsight.compiler.ltlmop.units import MAX_METRES, PixelTransform
from hindsight.compiler.source import Span

OTHERS = "others"
GRID = 1e-6  # metres: the overlay is computed on a micrometre grid (the precision of written maps)
MIN_AREA = 1e-6  # m²: pieces smaller than this are rounding slivers and are dropped
SLIVER = 1e-7  # LTLMoP drops pieces below 1e-7 of the largest piece's area; so do we
CONVEX_SLACK = 1e-9  # m²: hull area minus area below this counts as convex


@dataclass(frozen=True, slots=True)
class Shape:
    """A region in metres, after repair: a user region, a locative region, the boundary or an obstacle."""

    name: str
    geometry: Polygon | MultiPolygon
    span: Span | None


@dataclass(frozen=True, slots=True)
class Piece:
    """A region of the written map: a simple polygon, and the user regions it lies in."""

    name: str
    polygon: Polygon
    covers: tuple[str, ...]


@dataclass(frozen=True, slots=True)
class Decomposition:
    pieces: tuple[Piece, ...]
    obstacles: tuple[tuple[str, Polygon], ...]
    mapping: tuple[tuple[str, tuple[str, ...]], ...]  # user region -> its pieces, in file order
    notes: tuple[str, ...]

    def pieces_of(self, region: str) -> tuple[str, ...]:
        return dict(self.mapping).get(region, ())


# ---------------------------------------------------------------- metres and repair


def to_shapes(
    regions: RegionsFile, transform: PixelTransform, diagnostics: Diagnostics, notes: list[str]
) -> list[Shape] | None:
    """Convert every region with points to metres; repair invalid polygons, saying what changed.

    None when a region lies outside the map's range in metres (an error each, at the region).
    """
    shapes: list[Shape] = []
    outside = False
    for region in regions.regions:
        if len(region.points) == 0:
            continue
        if not _in_range(region, transform, regions, diagnostics):
            outside = True
            continue
        shape = _shape(region, transform, regions, diagnostics, notes)
        if shape is not None:
            shapes.append(shape)
    return None if outside else shapes


def _in_range(
    region: RegionShape, transform: PixelTransform, regions: RegionsFile, diagnostics: Diagnostics
) -> bool:
    """Tell whether the region's points in metres lie within the map's range; report it when not."""
    points = [transform.apply(p) for p in (*region.points, *(p for hole in region.holes for p in hole))]
    if all(abs(x) <= MAX_METRES and abs(y) <= MAX_METRES for x, y in points):  # false for nan and inf
        return True
    diagnostics.error(
        codes.REGIONS_SCHEMA,
        f"region '{region.name}' lies outside the map's range (|x|, |y| <= {MAX_METRES:,.0f} m)"
        f" at {transform.description}",
        regions.source,
        region.span,
        "a smaller --scale, or coordinates nearer the drawing's origin, bring it into range",
    )
    return False


def _shape(
    region: RegionShape,
    transform: PixelTransform,
    regions: RegionsFile,
    diagnostics: Diagnostics,
    notes: list[str],
) -> Shape | None:
    shell = [transform.apply(p) for p in region.points]
    holes = [[transform.apply(p) for p in hole] for hole in region.holes if len(hole) >= 3]
    if len(set(shell)) < 3:
        diagnostics.warning(
            codes.EMPTY_REGION,
            f"region '{region.name}' has fewer than 3 distinct points and is left out",
            regions.source,
            region.span,
            "draw it as a polygon, or give it no points and list its Transitions (topology-only)",
        )
        notes.append(f"region '{region.name}': fewer than 3 distinct points, left out")
        return None
    polygon = Polygon(shell, holes)
    if polygon.is_valid and polygon.area > 0:
        return Shape(region.name, polygon, region.span)
    reason = shapely.is_valid_reason(polygon)
    repaired = _polygonal(shapely.make_valid(polygon))
    before = abs(Polygon(shell).area) - sum(abs(Polygon(h).area) for h in holes)
    if repaired.is_empty or repaired.area < MIN_AREA:
        diagnostics.warning(
            codes.EMPTY_REGION,
            f"region '{region.name}' encloses no area ({reason}) and is left out",
            regions.source,
            region.span,
            "its points lie on one line",
        )
        notes.append(f"region '{region.name}': encloses no area ({reason}), left out")
        return None
    parts = len(repaired.geoms) if isinstance(repaired, MultiPolygon) else 1
    result = f"{parts} polygon{'s' if parts != 1 else ''} of {_area(repaired.area)} m² in all"
    result += f" (the points enclosed {_area(before)} m² by the shoelace formula)"
    if parts == 1 and abs(repaired.area - abs(before)) < MIN_AREA:
        result = f"one polygon of the same area ({_area(repaired.area)} m²): a spike of no width was dropped"
    change = f"region '{region.name}' is not a simple polygon ({_reason(reason)}); make_valid made {result}"
    diagnostics.warning(
        codes.REPAIRED_POLYGON,
        change,
        regions.source,
        region.span,
        "redraw it without the self-touching corner to silence this",
    )
    notes.append(change)
    return Shape(region.name, repaired, region.span)


def _reason(reason: str) -> str:
    """Turn shapely's 'Ring Self-intersection[2 2]' into words with the point '(2, 2)'."""
    found = re.search(r"\[(\S+) (\S+)\]", reason)
    if found is None:
        return reason
    where = f"({float(found[1]):g}, {float(found[2]):g})"
    if "intersection" in reason.lower():
        return f"its boundary touches or crosses itself at {where}"
    return f"{reason[: found.start()].strip().lower()} at {where}"


def _area(value: float) -> str:
    return f"{abs(value):.6g}"


def _polygonal(geometry: Geometry) -> Polygon | MultiPolygon:
    """Keep the polygons of a geometry (make_valid may add the lines it cut off)."""
    parts = [part for part in shapely.get_parts(geometry) if isinstance(part, Polygon) and not part.is_empty]
    multi = [g for part in shapely.get_parts(geometry) if isinstance(part, MultiPolygon) for g in part.geoms]
    polygons = [*parts, *multi]
    if not polygons:
        return Polygon()
    union = shapely.union_all(polygons, grid_size=GRID)
    return union if isinstance(union, Polygon | MultiPolygon) else _polygonal(union)


# ---------------------------------------------------------------- the overlay


def decompose(
    regions: Sequence[Shape],
    boundary: Shape | None,
    obstacles: Sequence[Shape],
    *,
    decompose_map: bool,
    convexify: bool,
    notes: list[str],
) -> Decomposition:
    """Return the pieces of the map; `regions` are the user and locative regions in file order."""
    obstacle_union = shapely.union_all([o.geometry for o in obstacles], grid_size=GRID) if obstacles else None
    order = {shape.name: i for i, shape in enumerate(regions)}
    groups: dict[tuple[str, ...], list[Polygon]] = {}
    if decompose_map:
        for cover, face in _faces(regions, boundary):
            groups.setdefault(cover, []).append(face)
    else:
        for shape in regions:
            groups.setdefault((shape.name,), []).extend(_parts(shape.geometry))
    pieces: list[tuple[tuple[str, ...], Polygon]] = []
    for cover, faces in groups.items():
        area = shapely.union_all(faces, grid_size=GRID)
        if obstacle_union is not None and decompose_map:
            area = shapely.difference(area, obstacle_union, grid_size=GRID)
        for part in _parts(area):
            pieces.extend((cover, simple) for simple in _without_holes(part, cover, notes))
    largest = max((p.area for _, p in pieces), default=0.0)
    kept = [(c, p) for c, p in pieces if p.area >= max(MIN_AREA, SLIVER * largest)]
    if len(kept) < len(pieces):
        notes.append(f"{len(pieces) - len(kept)} sliver piece(s) below 1e-7 of the largest piece dropped")
    if convexify:
        kept = _convexify(kept, notes)
    kept.sort(key=lambda item: _piece_order(item[0], order))
    kept = _apart(kept)
    named = _name_pieces(kept, [shape.name for shape in regions])
    mapping = tuple(
        (name, tuple(piece.name for piece in named if name in piece.covers))
        for name in [
            *(shape.name for shape in regions),
            *((OTHERS,) if any(not p.covers for p in named) else ()),
        ]
    )
    mapping = tuple(
        (name, pieces_) if name != OTHERS else (name, tuple(p.name for p in named if not p.covers))
        for name, pieces_ in mapping
    )
    obstacle_pieces = tuple((o.name, part) for o in obstacles for part in _parts(o.geometry))
    return Decomposition(tuple(named), obstacle_pieces, mapping, tuple(notes))


def _apart(pieces: list[tuple[tuple[str, ...], Polygon]]) -> list[tuple[tuple[str, ...], Polygon]]:
    """Return the pieces with their shared edges node for node: each snapped to its neighbours' corners.

    On the micrometre grid a corner of one piece can sit up to half a grid step beside the edge of its
    neighbour (the overlay does not always split an edge at a node that rounding moved off it). On a
    large map (1 m per pixel) the sliver between them along a long edge has an area of about 1e-5 m²,
    which the map reader takes for an overlap. Snapping puts that corner into the neighbour's edge
    (GEOS inserts a reference vertex into a segment within the tolerance); a piece that snapping would
    make invalid is kept as it was. Only pieces that share area are snapped: the others' edges stay as
    the overlay made them."""
    if len(pieces) < 2:
        return pieces
    polygons = [polygon for _, polygon in pieces]
    tree = shapely.STRtree(polygons)
    result: list[tuple[tuple[str, ...], Polygon]] = []
    for index, (cover, polygon) in enumerate(pieces):
        near = [
            polygons[j]
            for j in tree.query(polygon, predicate="intersects")
            if j != index and _shared_area(polygon, polygons[j]) > 0
        ]
        if near:
            corners = shapely.MultiPoint([c for other in near for c in other.exterior.coords[:-1]])
            snapped = shapely.snap(polygon, corners, GRID)
            if isinstance(snapped, Polygon) and snapped.is_valid and not snapped.is_empty:
                polygon = snapped
        result.append((cover, polygon))
    return result


def _shared_area(first: Polygon, second: Polygon) -> float:
    """The area two pieces share, exactly; both ways round, since the floating-point overlay can find a
    sliver one way and not the other."""
    return float(max(shapely.intersection(first, second).area, shapely.intersection(second, first).area))


def _piece_order(cover: tuple[str, ...], order: dict[str, int]) -> tuple[int, int, tuple[int, ...]]:
    if not cover:
        return (len(order) + 1, 0, ())
    indexes = tuple(order[name] for name in cover)
    return (min(indexes), len(cover), indexes)


def _faces(regions: Sequence[Shape], boundary: Shape | None) -> list[tuple[tuple[str, ...], Polygon]]:
    """Return the faces of the overlay of every boundary, each with the regions that cover it."""
    outlines = [shape.geometry.boundary for shape in regions]
    if boundary is not None:
        outlines.append(boundary.geometry.boundary)
    if not outlines:
        return []
    noded = shapely.union_all(outlines, grid_size=GRID)
    faces = [face for face in shapely.get_parts(shapely.polygonize(shapely.get_parts(noded)))]
    found: list[tuple[tuple[str, ...], Polygon]] = []
    for face in faces:
        if not isinstance(face, Polygon) or face.area < MIN_AREA:
            continue
        inside = face.representative_point()
        cover = tuple(shape.name for shape in regions if shape.geometry.contains(inside))
        if boundary is not None and not boundary.geometry.contains(inside):
            continue
        if not cover and boundary is None:
            continue
        found.append((cover, face))
    return found


def _parts(geometry: Geometry) -> list[Polygon]:
    return [
        part for part in shapely.get_parts(geometry) if isinstance(part, Polygon) and part.area >= MIN_AREA
    ]


def _without_holes(polygon: Polygon, cover: tuple[str, ...], notes: list[str]) -> list[Polygon]:
    """Cut a polygon with holes along vertical lines through its holes until no part has one."""
    if not polygon.interiors:
        return [polygon]
    hole = Polygon(polygon.interiors[0])
    x = hole.representative_point().x
    _, miny, _, maxy = polygon.bounds
    cut = LineString([(x, miny - 1), (x, maxy + 1)])
    halves = _parts(split(polygon, cut))
    where = " and ".join(cover) if cover else OTHERS
    notes.append(f"the part of {where} around a hole was cut at x = {x:.6g} m (map regions have no holes)")
    return [part for half in halves for part in _without_holes(half, cover, notes)]


def is_convex(polygon: Polygon) -> bool:
    return bool(polygon.convex_hull.area - polygon.area <= max(CONVEX_SLACK, 1e-9 * polygon.area))


def _convexify(
    pieces: list[tuple[tuple[str, ...], Polygon]], notes: list[str]
) -> list[tuple[tuple[str, ...], Polygon]]:
    result: list[tuple[tuple[str, ...], Polygon]] = []
    for cover, polygon in pieces:
        if is_convex(polygon):
            result.append((cover, polygon))
            continue
        parts = convex_parts(polygon)
        where = " and ".join(cover) if cover else OTHERS
        notes.append(f"convexify: the non-convex piece of {where} was cut into {len(parts)} convex parts")
        result.extend((cover, part) for part in parts)
    return result


def convex_parts(polygon: Polygon) -> list[Polygon]:
    """Cut a simple polygon into convex parts: constrained triangles, merged while the union stays convex."""
    triangles = [t for t in shapely.get_parts(shapely.constrained_delaunay_triangles(polygon)) if t.area > 0]
    parts: list[Polygon] = [shapely.set_precision(t, GRID) for t in triangles]
    merged = True
    while merged:
        merged = False
        for i in range(len(parts)):
            for j in range(i + 1, len(parts)):
                shared = parts[i].boundary.intersection(parts[j].boundary).length
                if shared <= 0:
                    continue
                union = shapely.union(parts[i], parts[j], grid_size=GRID)
                if isinstance(union, Polygon) and not union.interiors and is_convex(union):
                    parts[i] = union
                    del parts[j]
                    merged = True
                    break
            if merged:
                break
    return sorted(parts, key=lambda p: (round(p.bounds[0], 6), round(p.bounds[1], 6)))


def _name_pieces(pieces: list[tuple[tuple[str, ...], Polygon]], users: list[str]) -> list[Piece]:
    """Name each piece by the regions it lies in; a region that is one whole piece gives it its name."""
    count: dict[tuple[str, ...], int] = {}
    pieces_per_region: dict[str, int] = {}
    for cover, _ in pieces:
        count[cover] = count.get(cover, 0) + 1
        for name in cover:
            pieces_per_region[name] = pieces_per_region.get(name, 0) + 1
    taken: set[str] = set()
    named: list[Piece] = []
    seen: dict[tuple[str, ...], int] = {}
    for cover, polygon in pieces:
        seen[cover] = seen.get(cover, 0) + 1
        whole = next((name for name in cover if pieces_per_region[name] == 1 and name not in taken), None)
        if not cover:
            base = OTHERS
        elif whole is not None:
            base = whole
        else:
            base = "_".join(cover) + ("_only" if len(cover) == 1 else "")
        name = base if whole is not None or (count[cover] == 1) else f"{base}_{seen[cover]}"
        while name in taken or (name in users and name != whole):
            name += "_"
        taken.add(name)
        named.append(Piece(name, _oriented(polygon), cover))
    return named


def _oriented(polygon: Polygon) -> Polygon:
    """Return the polygon counter-clockwise, starting at its lowest-leftmost corner (byte-stable output)."""
    ring = list(orient(polygon).exterior.coords)[:-1]
    start = min(range(len(ring)), key=lambda i: (ring[i][1], ring[i][0]))
    return Polygon(ring[start:] + ring[:start])
