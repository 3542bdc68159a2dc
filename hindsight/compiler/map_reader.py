"""Map files: YAML named polygons in metres in, a checked `maps.Map` out, or diagnostics.

`load_map` composes the YAML into nodes (so every problem points at the offending name or points),
checks names and geometry with shapely and reports every error of the file in one run; the map
domain (`maps.py`) computes adjacency. `add_checked_region` appends a region discovered at run time
(re-synthesis) after the same checks.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Literal

import shapely
import yaml
from shapely import Polygon

from hindsight.compiler.diagnostics import Diagnostics
from hindsight.compiler.errorcodes import (
    BAD_REGION_NAME,
    DUPLICATE_REGION,
    EMPTY_MAP,
    ISOLATED_REGION,
    MAP_SCHEMA,
    MAP_SYNTAX,
    OVERLAPPING_REGIONS,
    SELF_INTERSECTING_REGION,
    TOO_FEW_POINTS,
)
from hindsight.compiler.maps import (
    GRID_SIZE,
    MIN_OVERLAP_AREA,
    Map,
    Point,
    Region,
    add_region,
    build_map,
    candidate_pairs,
    name_problem,
    overlap_area,
)
from hindsight.compiler.source import Source, Span
from hindsight.compiler.yaml_reader import (
    YamlReader,
    error_offset,
    has_misspelt_key,
    is_empty,
    node_span,
    read_point,
)

_ROOT_KEYS = ("regions", "obstacles")
_REGION_KEYS = ("name", "points")

# ---------------------------------------------------------------- discovering


def add_checked_region(world: Map, region: Region, source: Source, diagnostics: Diagnostics) -> Map | None:
    """Return the map with a discovered region appended, checked as a region of a map file would be.

    `source` is where the region was described (its `span` points into it); every problem is
    reported there: a name that is not an identifier, is reserved or is taken, a polygon that is not
    simple, an overlap with a known region. Returns None when one of them was an error.
    """
    report = YamlReader(source, diagnostics, MAP_SCHEMA.code)
    check_region_name(report, "region", region.name, region.span)
    known = {known.name: known for known in (*world.regions, *world.obstacles)}
    if region.name in known:
        line = world.source.line_col(known[region.name].span.start)[0]
        report.error(
            DUPLICATE_REGION,
            f"the map already has a region or obstacle '{region.name}'",
            region.span,
            f"'{region.name}' is on line {line} of {world.source.path}; give the new region another name",
        )
    entry = _Entry("region", region.name, region.span, region.points, region.span)
    if any(not in_range(point) for point in region.points):
        report.error(
            MAP_SCHEMA,
            f"a point of region '{region.name}' lies outside the map's range {RANGE_TEXT}",
            region.span,
            "coordinates are metres from the map's origin (docs/maps.md)",
        )
        return None
    polygon = _check_geometry(entry, report)
    if polygon is not None:
        for other in world.regions:
            area = overlap_area(other.polygon, polygon)
            if area > MIN_OVERLAP_AREA:
                line = world.source.line_col(other.span.start)[0]
                report.error(
                    OVERLAPPING_REGIONS,
                    f"regions '{other.name}' and '{region.name}' overlap ({_number_text(round(area, 3))} m²)",
                    region.span,
                    f"'{other.name}' is on line {line} of {world.source.path}; "
                    "regions may share edges but not area",
                )
    if report.errors:
        return None
    return add_region(world, region)


# ---------------------------------------------------------------- loading


@dataclass(frozen=True, slots=True)
class _Entry:
    """A region or obstacle as read from the file, before its geometry is checked."""

    kind: Literal["region", "obstacle"]
    name: str
    name_span: Span
    points: tuple[Point, ...] | None  # None when the points were malformed (already reported)
    points_span: Span


def load_map(source: Source, diagnostics: Diagnostics) -> Map | None:
    """Read a map file; report every problem to `diagnostics`; return None when one was an error."""
    report = YamlReader(source, diagnostics, MAP_SCHEMA.code)
    root = _compose(source, report)
    if root is None:
        return None
    entries = _read_root(root, report)
    _check_names(entries, report)
    shapes = [(entry, shape) for entry in entries if (shape := _check_geometry(entry, report)) is not None]
    _check_overlaps([(entry, shape) for entry, shape in shapes if entry.kind == "region"], report)
    if report.errors:
        return None
    regions = [_region(entry) for entry in entries if entry.kind == "region"]
    obstacles = [_region(entry) for entry in entries if entry.kind == "obstacle"]
    world = build_map(source, regions, obstacles)
    _warn_isolated(world, report)
    return world


def _region(entry: _Entry) -> Region:
    assert entry.points is not None, "only checked entries become regions"
    return Region(entry.name, entry.points, entry.name_span)


def _compose(source: Source, report: YamlReader) -> yaml.Node | None:
    """Compose the YAML text into a node tree; report map-syntax or empty-map when there is none."""
    if report.too_deep(
        "the map", "a map is 'regions:' with '- name: NAME' and 'points: [[x, y], ...]' items (4 levels)"
    ):
        return None
    try:
        root = report.compose(fast=True)
    except yaml.YAMLError as error:
        report.error(
            MAP_SYNTAX,
            f"the map is not valid YAML: {_yaml_problem(error, report)}",
            Span(error_offset(error), error_offset(error) + 1),
            "a map is YAML: 'regions:' followed by '- name: NAME' and 'points: [[x, y], ...]' items",
        )
        return None
    if root is None:
        report.error(EMPTY_MAP, "the map file is empty", Span(0, 1), "list the regions under 'regions:'")
    return root


MAX_COORDINATE = 1e6  # metres; past it shapely's adjacency tests lose their precision (docs/maps.md)
RANGE_TEXT = f"(|x|, |y| <= {MAX_COORDINATE:,.0f} m)"


def in_range(point: Point) -> bool:
    """Tell whether a point's coordinates are finite and within MAX_COORDINATE metres of the origin."""
    return abs(point[0]) <= MAX_COORDINATE and abs(point[1]) <= MAX_COORDINATE  # false for nan too


def _yaml_problem(error: yaml.YAMLError, report: YamlReader) -> str:
    """Return the YAML problem in words, with the construct it was reading and where that started."""
    if not isinstance(error, yaml.MarkedYAMLError):
        character = getattr(error, "character", None)
        code = f" (#x{character:04x})" if isinstance(character, int) else ""
        return f"a character that YAML does not allow{code}"
    problem = error.problem or error.context or "unreadable YAML"
    if error.problem and error.context and error.context_mark is not None:
        line = report.line(Span(error.context_mark.index, error.context_mark.index))
        return f"{problem} ({error.context} that starts on line {line})"
    return problem


def _read_root(root: yaml.Node, report: YamlReader) -> list[_Entry]:
    """Read the top-level mapping: the regions list and the optional obstacles list."""
    if not isinstance(root, yaml.MappingNode) or report.knows_no_key(root, _ROOT_KEYS):
        what = "a list" if isinstance(root, yaml.SequenceNode) else "text"
        why = f"its top level is {what}, not a mapping with a 'regions' list"
        if isinstance(root, yaml.MappingNode):
            why = "none of its keys is 'regions' or 'obstacles'"
        report.not_this_kind(
            MAP_SCHEMA,
            "a map",
            why,
            "a map file starts with 'regions:', then '- name: NAME' and 'points: [[x, y], ...]' items",
        )
        return []
    keys = report.keys(root, _ROOT_KEYS, "the map")
    entries: list[_Entry] = []
    if "regions" not in keys:
        if not has_misspelt_key(root, "regions"):
            report.error(
                MAP_SCHEMA,
                "the map has no 'regions' list",
                node_span(root.value[0][0]) if root.value else node_span(root),
                "list the regions under 'regions:'",
            )
    else:
        regions = _read_list(keys["regions"], "region", report)
        if is_empty(keys["regions"], yaml.SequenceNode):
            report.error(
                EMPTY_MAP,
                "the map has no regions",
                node_span(keys["regions"]),
                "a map needs at least one region: '- name: NAME' with 'points: [[x, y], ...]'",
            )
        entries.extend(regions)
    if "obstacles" in keys:
        entries.extend(_read_list(keys["obstacles"], "obstacle", report))
    return entries


def _read_list(node: yaml.Node, kind: Literal["region", "obstacle"], report: YamlReader) -> list[_Entry]:
    """Read a list of regions or obstacles; an empty value is an empty list."""
    if is_empty(node, yaml.SequenceNode):
        return []
    if not isinstance(node, yaml.SequenceNode):
        report.error(
            MAP_SCHEMA,
            f"'{kind}s' must be a list of {kind}s",
            node_span(node),
            f"write each {kind} as an item '- name: NAME' with 'points: [[x, y], ...]'",
        )
        return []
    entries = (_read_entry(item, kind, report) for item in node.value)
    return [entry for entry in entries if entry is not None]


def _read_entry(node: yaml.Node, kind: Literal["region", "obstacle"], report: YamlReader) -> _Entry | None:
    """Read one '- name: ..., points: ...' item, or report why it cannot be read."""
    if not isinstance(node, yaml.MappingNode):
        report.error(
            MAP_SCHEMA,
            f"a {kind} must be a mapping with 'name' and 'points'",
            node_span(node),
            f"write the {kind} as '- name: NAME' with 'points: [[x, y], ...]' on the next line",
        )
        return None
    where = f"a {kind}"
    keys = report.keys(node, _REGION_KEYS, where)
    name_node, points_node = keys.get("name"), keys.get("points")
    name = None
    if name_node is None:
        if not has_misspelt_key(node, "name"):
            report.error(
                MAP_SCHEMA,
                f"{where} has no 'name'",
                node_span(node.value[0][0]) if node.value else node_span(node),
            )
    elif not isinstance(name_node, yaml.ScalarNode) or not name_node.value:
        report.error(MAP_SCHEMA, f"{where} needs a name, a single word", node_span(name_node))
    else:
        name = str(name_node.value)
    shown = f"{kind} '{name}'" if name else where
    points = None
    if points_node is None:
        if not has_misspelt_key(node, "points"):
            report.error(
                MAP_SCHEMA,
                f"{shown} has no 'points'",
                node_span(name_node) if name_node is not None else node_span(node),
                "add 'points: [[x, y], ...]', the corners in order around the boundary",
            )
    else:
        points = _read_points(points_node, shown, report)
    if name is None or name_node is None or points_node is None:
        return None
    return _Entry(kind, name, node_span(name_node), points, node_span(points_node))


def _read_points(node: yaml.Node, shown: str, report: YamlReader) -> tuple[Point, ...] | None:
    """Read '[[x, y], ...]'; report each malformed point."""
    if not isinstance(node, yaml.SequenceNode):
        report.error(
            MAP_SCHEMA,
            f"the points of {shown} must be a list of [x, y] pairs",
            node_span(node),
            "write the points as [[x1, y1], [x2, y2], ...] in metres",
        )
        return None
    points: list[Point] = []
    for item in node.value:
        point = read_point(item)
        if point is None:
            report.error(
                MAP_SCHEMA,
                f"a point of {shown} is not a pair of finite numbers",
                node_span(item),
                "write each point as [x, y] in metres, for example [2.5, 0]",
            )
        elif not in_range(point):  # geometry loses its precision there
            report.error(
                MAP_SCHEMA,
                f"a point of {shown} lies outside the map's range {RANGE_TEXT}",
                node_span(item),
                "coordinates are metres from the map's origin (docs/maps.md)",
            )
        else:
            points.append(point)
    return tuple(points) if len(points) == len(node.value) else None


# ---------------------------------------------------------------- checks


def _check_names(entries: Iterable[_Entry], report: YamlReader) -> None:
    """Report names that are not identifiers or are reserved, and names given twice."""
    first: dict[str, _Entry] = {}
    for entry in entries:
        check_region_name(report, entry.kind, entry.name, entry.name_span)
        if entry.name in first:
            earlier = first[entry.name]
            report.error(
                DUPLICATE_REGION,
                f"{entry.kind} '{entry.name}' is defined twice",
                entry.name_span,
                f"the first '{entry.name}' is the {earlier.kind} on line {report.line(earlier.name_span)}; "
                "rename one of them",
            )
        else:
            first[entry.name] = entry


def check_region_name(report: YamlReader, kind: str, name: str, span: Span) -> bool:
    """Report a name that cannot name a region (`kind`: region, obstacle, hidden region); True when it can."""
    problem = name_problem(name)
    if problem is not None:
        report.error(
            BAD_REGION_NAME,
            f"{kind} name '{name}' {problem}",
            span,
            "a name is a letter or '_' followed by letters, digits or '_', and not a keyword",
        )
    return problem is None


def _check_geometry(entry: _Entry, report: YamlReader) -> Polygon | None:
    """Return the entry's polygon when it is a simple polygon, else report why and return None."""
    if entry.points is None:
        return None
    distinct = _distinct_corners(entry.points)
    if len(distinct) < 3:
        report.error(
            TOO_FEW_POINTS,
            f"{entry.kind} '{entry.name}' has {_count(len(distinct), 'distinct point')}, "
            "a polygon needs at least 3",
            entry.points_span,
            "list the corners of the polygon in order around its boundary",
        )
        return None
    polygon = Polygon(entry.points)
    if polygon.is_valid and polygon.area > 0:
        return polygon  # convex or not: the runtime's planner (runtime/planner.py) crosses any shape
    reason = shapely.is_valid_reason(polygon)
    where = _reason_location(reason)
    if polygon.convex_hull.area == 0:
        message = f"{entry.kind} '{entry.name}' encloses no area (its points lie on one line)"
    elif where is not None:
        message = f"the boundary of {entry.kind} '{entry.name}' crosses or touches itself at {where}"
    else:
        message = f"{entry.kind} '{entry.name}' is not a simple polygon ({reason})"
    report.error(
        SELF_INTERSECTING_REGION,
        message,
        entry.points_span,
        "list the corners in order around the boundary (clockwise or counter-clockwise), without crossings",
    )
    return None


def _count(number: int, noun: str) -> str:
    return f"{number} {noun}{'' if number == 1 else 's'}"


def _distinct_corners(points: Sequence[Point]) -> list[Point]:
    """Drop consecutive repeats and a closing point equal to the first."""
    corners: list[Point] = []
    for point in points:
        if not corners or corners[-1] != point:
            corners.append(point)
    while len(corners) > 1 and corners[-1] == corners[0]:
        corners.pop()
    return corners


def _reason_location(reason: str) -> str | None:
    """Turn shapely's 'Self-intersection[1 2]' into '(1, 2)'."""
    found = re.search(r"\[(\S+) (\S+)\]", reason)
    if found is None:
        return None
    return f"({_number_text(float(found[1]))}, {_number_text(float(found[2]))})"


def _number_text(value: float) -> str:
    return str(int(value)) if value == int(value) else f"{value:g}"


def _check_overlaps(checked: Sequence[tuple[_Entry, Polygon]], report: YamlReader) -> None:
    """Report each pair of regions whose interiors share positive area."""
    polygons = [polygon for _, polygon in checked]
    pairs = candidate_pairs(polygons)
    if not pairs:
        return
    # Vectorised over all pairs (shapely's functions take lists): first the cheap test whether the
    # interiors meet at all, then the area of those intersections, which may be rounding slivers.
    firsts, seconds = [polygons[i] for i, _ in pairs], [polygons[j] for _, j in pairs]
    meeting = shapely.relate_pattern(firsts, seconds, "T********")
    pairs = [pair for pair, meets in zip(pairs, meeting, strict=True) if meets]
    if not pairs:
        return
    areas = shapely.area(
        shapely.intersection(
            [polygons[i] for i, _ in pairs], [polygons[j] for _, j in pairs], grid_size=GRID_SIZE
        )
    )
    for (i, j), area in zip(pairs, areas, strict=True):
        if area > MIN_OVERLAP_AREA:
            first, second = checked[i][0], checked[j][0]
            report.error(
                OVERLAPPING_REGIONS,
                f"regions '{first.name}' and '{second.name}' overlap ({_number_text(round(area, 3))} m²)",
                second.name_span,
                f"'{first.name}' is on line {report.line(first.name_span)}; "
                "regions may share edges but not area: move the shared corners onto one line",
            )


def _warn_isolated(world: Map, report: YamlReader) -> None:
    """Warn about regions the robot can never leave or reach (a one-region map is exempt)."""
    if len(world.regions) < 2:
        return
    for region, neighbours in zip(world.regions, world.adjacency, strict=True):
        if not neighbours:
            report.warning(
                ISOLATED_REGION,
                f"region '{region.name}' shares no edge with another region",
                region.span,
                "the robot can neither reach nor leave it (a corner touch is not adjacency)",
            )
