"""LTLMoP `.regions` files in both layouts: JSON regions (2011 on) and the older tab-separated lines.

In: a Source (the file's text). Out: a `RegionsFile` in LTLMoP's own pixel coordinates (origin top-left,
y down, points absolute), or None after located diagnostics (path:line:col, caret, code, hint). The
headers are `Background:`, `Thumbnail:`, `CalibrationPoints:`, `Obstacles:`, `Regions:` and
`Transitions:`; the geometry is left to `decompose.py`, which converts pixels to metres.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass
from typing import Literal

from hindsight.compiler.diagnostics import Diagnostics, did_you_mean
from hindsight.compiler.errorcodes import TOO_DEEP, ErrorCode
from hindsight.compiler.ltlmop import codes
from hindsight.compiler.ltlmop.sections import Line, Section, read_sections
from hindsight.compiler.ltlmop.units import MAX_PIXEL
from hindsight.compiler.nesting import MAX_NESTING, json_too_deep
from hindsight.compiler.source import Source, Span

Point = tuple[float, float]
Layout = Literal["json", "tab"]
KNOWN_HEADERS = ("Background", "Thumbnail", "CalibrationPoints", "Obstacles", "Regions", "Transitions")


@dataclass(frozen=True, slots=True)
class RegionShape:
    """One region as the file gives it: absolute pixel points (empty for a topology-only region)."""

    name: str
    kind: Literal["poly", "rect"]
    points: tuple[Point, ...]
    holes: tuple[tuple[Point, ...], ...]
    span: Span

    @property
    def is_boundary(self) -> bool:
        return self.name.lower() == "boundary"


@dataclass(frozen=True, slots=True)
class Transition:
    """A `Transitions:` line: two regions and the faces (segments) they share, in pixels."""

    first: str
    second: str
    faces: tuple[tuple[Point, Point], ...]
    span: Span


@dataclass(frozen=True, slots=True)
class RegionsFile:
    source: Source
    layout: Layout
    regions: tuple[RegionShape, ...]
    obstacles: tuple[tuple[str, Span], ...]
    transitions: tuple[Transition, ...]
    background: str | None

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(region.name for region in self.regions)

    @property
    def topology_only(self) -> bool:
        """Tell whether no region has a polygon (only Transitions say how regions connect)."""
        return all(len(region.points) == 0 for region in self.regions if not region.is_boundary)


class _Report:
    def __init__(self, source: Source, diagnostics: Diagnostics) -> None:
        self.source, self.diagnostics, self.errors = source, diagnostics, 0

    def error(
        self, code: ErrorCode, message: str, span: Span, hint: str | None = None, *, quote: bool = True
    ) -> None:
        self.errors += 1
        self.diagnostics.error(code, message, self.source, span, hint, quote=quote)

    def warning(self, code: ErrorCode, message: str, span: Span, hint: str | None = None) -> None:
        self.diagnostics.warning(code, message, self.source, span, hint)


def read_regions(source: Source, diagnostics: Diagnostics) -> RegionsFile | None:
    """Read a .regions file in either layout; report every problem; return None after an error."""
    report = _Report(source, diagnostics)
    sections = {section.name: section for section in read_sections(source) if section.name}
    for section in sections.values():
        if section.name not in KNOWN_HEADERS:
            close = did_you_mean(section.name, KNOWN_HEADERS)
            report.warning(
                codes.UNKNOWN_SETTING,
                f"unknown .regions section '{section.name}:' (ignored)",
                section.span,
                close or f"the sections are {', '.join(h + ':' for h in KNOWN_HEADERS)}",
            )
    regions_section = sections.get("Regions")
    if regions_section is None:  # not a .regions file at all: named, never printed
        report.error(
            codes.REGIONS_SYNTAX,
            "the file is not an LTLMoP .regions file: it has no 'Regions:' section",
            Span(0, min(1, len(source.text))),
            "list the regions under a line 'Regions:' (JSON, or one tab-separated line each)",
            quote=False,
        )
        return None
    json_layout = bool(regions_section.lines) and regions_section.lines[0].text.lstrip().startswith("[")
    layout: Layout = "json" if json_layout else "tab"
    if json_layout:
        regions = _read_json_regions(regions_section, report)
    else:
        regions = [r for line in regions_section.lines if (r := _read_tab_region(line, report)) is not None]
    regions = _drop_duplicates(regions, report)
    names = [region.name for region in regions]
    obstacles = _read_obstacles(sections.get("Obstacles"), names, report)
    transitions = _read_transitions(sections.get("Transitions"), names, report)
    background_section = sections.get("Background")
    background = (
        background_section.lines[0].text.strip() if background_section and background_section.lines else None
    )
    if report.errors:
        return None
    return RegionsFile(
        source,
        layout,
        tuple(regions),
        tuple(obstacles),
        tuple(transitions),
        None if background in (None, "None") else background,
    )


# ---------------------------------------------------------------- JSON layout


def _trailing_comma(text: str, at: int) -> tuple[int, int] | None:
    """Return (the comma, the bracket it precedes) when json stopped at a comma before a closing bracket.

    json stops at the comma itself (Python 3.13 on) or at the bracket after it (3.11, 3.12)."""
    before = at - 1
    while before >= 0 and text[before] in " \t\r\n":
        before -= 1
    after = at + 1 if at < len(text) and text[at] == "," else at
    while after < len(text) and text[after] in " \t\r\n":
        after += 1
    if at < len(text) and text[at] == "," and after < len(text) and text[after] in "}]":
        return at, after
    if at < len(text) and text[at] in "}]" and before >= 0 and text[before] == ",":
        return before, at
    return None


def _read_json_regions(section: Section, report: _Report) -> list[RegionShape]:
    text, offset = section.raw(report.source)
    deep = json_too_deep(text)
    if deep is not None:  # json.loads recurses: measured first, without recursion
        report.error(
            TOO_DEEP,
            f"the Regions section nests more than {MAX_NESTING} levels deep",
            Span(offset + deep, offset + deep + 1),
            "a region's points are [[x, y], ...] and its holeList [[[x, y], ...], ...] (4 levels)",
        )
        return []
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        comma = _trailing_comma(text, error.pos)
        if comma is not None:  # Python's json words and places this one differently from 3.13 on
            report.error(
                codes.REGIONS_SYNTAX,
                f"the Regions section is not valid JSON: a comma before the closing '{text[comma[1]]}'",
                Span(offset + comma[0], offset + comma[0] + 1),
                "JSON allows no comma after the last item of a list or an object: remove it",
            )
            return []
        report.error(
            codes.REGIONS_SYNTAX,
            f"the Regions section is not valid JSON: {error.msg}",
            Span(offset + error.pos, offset + error.pos + 1),
            "newer .regions files hold a JSON list of objects with name, type, position, size, points",
        )
        return []
    except ValueError as error:  # a number of more digits than int() reads
        report.error(
            codes.REGIONS_SYNTAX,
            f"the Regions section holds a number of too many digits ({error})",
            Span(offset, offset + 1),
            f"coordinates are numbers of pixels, |x|, |y| <= {MAX_PIXEL:g}",
        )
        return []
    if not isinstance(data, list):
        report.error(
            codes.REGIONS_SCHEMA,
            "the Regions section must be a JSON list of regions",
            Span(offset, offset + 1),
            'write [ {"name": ..., "type": "poly", ...}, ... ]',
        )
        return []
    regions: list[RegionShape] = []
    cursor = 0
    for index, item in enumerate(data):
        span, cursor = _item_span(text, offset, cursor, item)
        region = _json_region(item, index, span, report)
        if region is not None:
            regions.append(region)
    return regions


def _item_span(text: str, offset: int, cursor: int, item: object) -> tuple[Span, int]:
    """Find the written name of the next region (the caret's place); fall back to the next '{'."""
    if isinstance(item, dict) and isinstance(item.get("name"), str):
        pattern = re.compile(r'"name"\s*:\s*(' + re.escape(json.dumps(item["name"])) + ")")
        found = pattern.search(text, cursor)
        if found is not None:
            return Span(offset + found.start(1), offset + found.end(1)), found.end()
    brace = text.find("{", cursor)
    if brace < 0:
        return Span(offset, offset + 1), cursor
    return Span(offset + brace, offset + brace + 1), brace + 1


def _json_region(item: object, index: int, span: Span, report: _Report) -> RegionShape | None:
    where = f"region {index + 1}"
    if not isinstance(item, dict):
        report.error(codes.REGIONS_SCHEMA, f"{where} is not a JSON object", span, "each region is {...}")
        return None
    name = item.get("name")
    if not isinstance(name, str) or not name.strip():
        report.error(codes.REGIONS_SCHEMA, f"{where} has no name", span, 'give it "name": "NAME"')
        return None
    where = f"region '{name}'"
    kind = item.get("type", "poly")
    if kind not in ("poly", "rect"):
        report.error(
            codes.REGIONS_SCHEMA, f"{where} has type {json.dumps(kind)}", span, 'the type is "poly" or "rect"'
        )
        return None
    position = _pair(item.get("position", [0, 0]))
    size = _pair(item.get("size", [0, 0]))
    if position is None or size is None:
        report.error(
            codes.REGIONS_SCHEMA,
            f"{where} has a position or size that is not a pair of numbers of at most {MAX_PIXEL:g} pixels",
            span,
            'write "position": [x, y] and "size": [w, h] in pixels',
        )
        return None
    if kind == "rect" and not item.get("points"):
        points = _rectangle(position, size)
    else:
        points_or_none = _points(item.get("points", []), position)
        if points_or_none is None:
            report.error(
                codes.REGIONS_SCHEMA,
                f"the points of {where} are not a list of [x, y] pairs of at most {MAX_PIXEL:g} pixels",
                span,
                'write "points": [[x1, y1], [x2, y2], ...], relative to "position"',
            )
            return None
        points = points_or_none
    holes: list[tuple[Point, ...]] = []
    hole_list = item.get("holeList", [])
    if not isinstance(hole_list, list):
        hole_list = None
    for hole in hole_list or []:
        hole_points = _points(hole, position)
        if hole_points is None:
            hole_list = None
            break
        holes.append(hole_points)
    if hole_list is None:
        report.error(
            codes.REGIONS_SCHEMA,
            f"the holeList of {where} is not a list of point lists",
            span,
            'write "holeList": [] or [[[x, y], ...], ...]',
        )
        return None
    return RegionShape(name.strip(), kind, points, tuple(holes), span)


def _number(value: object) -> float | None:
    """A JSON number within the pixel range (finite, |value| <= MAX_PIXEL), else None."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    if isinstance(value, int) and abs(value) > MAX_PIXEL:  # float() of a 400-digit int overflows
        return None
    number = float(value)
    return number if in_pixel_range(number) else None


def in_pixel_range(number: float) -> bool:
    """Tell whether a pixel coordinate is finite and at most MAX_PIXEL from 0 (false for nan)."""
    return abs(number) <= MAX_PIXEL


def _pair(value: object) -> Point | None:
    if not isinstance(value, list | tuple) or len(value) != 2:
        return None
    x, y = _number(value[0]), _number(value[1])
    return None if x is None or y is None else (x, y)


def _points(value: object, position: Point) -> tuple[Point, ...] | None:
    if not isinstance(value, list):
        return None
    points: list[Point] = []
    for item in value:
        pair = _pair(item)
        if pair is None:
            return None
        points.append((position[0] + pair[0], position[1] + pair[1]))
    return tuple(points)


def _rectangle(position: Point, size: Point) -> tuple[Point, ...]:
    (x, y), (w, h) = position, size
    if w == 0 or h == 0:
        return ()
    return ((x, y), (x + w, y), (x + w, y + h), (x, y + h))


# ---------------------------------------------------------------- tab-separated layout (compat mode)


def _fields(line: Line) -> list[tuple[str, Span]]:
    """Split a line on tabs (and runs of blanks after the name), keeping each field's span."""
    fields: list[tuple[str, Span]] = []
    for found in re.finditer(r"[^\t]+", line.text):
        parts = [found] if not fields else list(re.finditer(r"\S+", found[0]))
        for part in parts:
            start = line.start + found.start() + (part.start() if part is not found else 0)
            value = part[0] if part is not found else found[0]
            if value.strip():
                fields.append((value.strip(), Span(start, start + len(value))))
    return fields


def _read_tab_region(line: Line, report: _Report) -> RegionShape | None:
    fields = _fields(line)
    if len(fields) < 9:
        report.error(
            codes.REGIONS_SYNTAX,
            f"a region line has {len(fields)} fields, a tab-separated region needs at least 9",
            line.span,
            "compat layout: name, type, x, y, width, height, red, green, blue, then x1, y1, x2, y2, ...",
        )
        return None
    (name, name_span), (kind, kind_span) = fields[0], fields[1]
    kind = kind.lower()
    if kind not in ("poly", "rect"):
        report.error(codes.REGIONS_SCHEMA, f"region '{name}' has type '{kind}'", kind_span, "poly or rect")
        return None
    numbers: list[float] = []
    for value, span in fields[2:]:
        try:
            number = float(value)
        except ValueError:
            number = math.nan
        if math.isnan(number):
            report.error(
                codes.REGIONS_SYNTAX,
                f"'{value}' in region '{name}' is not a number",
                span,
                "positions, sizes, colours and points are numbers separated by tabs",
            )
            return None
        if not in_pixel_range(number):
            report.error(
                codes.REGIONS_SCHEMA,
                f"'{value}' in region '{name}' is outside the range of a drawing (|x|, |y| <= {MAX_PIXEL:g})",
                span,
                "positions, sizes and points are pixels of LTLMoP's region editor",
            )
            return None
        numbers.append(number)
    position, size = (numbers[0], numbers[1]), (numbers[2], numbers[3])
    coordinates = numbers[7:]
    if len(coordinates) % 2:
        report.error(
            codes.REGIONS_SYNTAX,
            f"region '{name}' has an odd number of coordinates ({len(coordinates)})",
            fields[-1][1],
            "each point is an x and a y",
        )
        return None
    pairs = tuple(
        (position[0] + coordinates[i], position[1] + coordinates[i + 1])
        for i in range(0, len(coordinates), 2)
    )
    if kind == "rect" and not pairs:
        pairs = _rectangle(position, size)
    return RegionShape(name, "rect" if kind == "rect" else "poly", pairs, (), name_span)


# ---------------------------------------------------------------- shared sections


def _drop_duplicates(regions: list[RegionShape], report: _Report) -> list[RegionShape]:
    seen: dict[str, RegionShape] = {}
    for region in regions:
        if region.name in seen:
            line = report.source.line_col(seen[region.name].span.start)[0]
            report.error(
                codes.REGIONS_SCHEMA,
                f"region '{region.name}' is defined twice",
                region.span,
                f"the first '{region.name}' is on line {line}; rename one of them",
            )
        else:
            seen[region.name] = region
    return list(seen.values())


def _known(name: str, span: Span, names: list[str], where: str, report: _Report) -> bool:
    if name in names:
        return True
    report.error(
        codes.UNKNOWN_REGION,
        f"{where} names region '{name}', which the file does not define",
        span,
        did_you_mean(name, names) or f"the regions are {', '.join(names) or 'none'}",
    )
    return False


def _read_obstacles(section: Section | None, names: list[str], report: _Report) -> list[tuple[str, Span]]:
    if section is None:
        return []
    found: list[tuple[str, Span]] = []
    for line in section.lines:
        for value, span in _fields(line):
            if _known(value, span, names, "Obstacles", report):
                found.append((value, span))
    return found


def _read_transitions(section: Section | None, names: list[str], report: _Report) -> list[Transition]:
    if section is None:
        return []
    transitions: list[Transition] = []
    for line in section.lines:
        fields = _fields(line)
        if len(fields) < 2:
            report.error(
                codes.REGIONS_SYNTAX,
                "a transition names two regions",
                line.span,
                "write REGION_A<TAB>REGION_B<TAB>x1 y1 x2 y2 ... (the faces they share)",
            )
            continue
        (first, first_span), (second, second_span) = fields[0], fields[1]
        known = _known(first, first_span, names, "a transition", report)
        known = _known(second, second_span, names, "a transition", report) and known
        numbers: list[float] = []
        for value, span in fields[2:]:
            try:
                number = float(value)
            except ValueError:
                number = math.nan
            if not in_pixel_range(number):
                report.error(
                    codes.REGIONS_SYNTAX,
                    f"'{value}' is not a number of at most {MAX_PIXEL:g} pixels",
                    span,
                    "faces are x1 y1 x2 y2",
                )
                known = False
                break
            numbers.append(number)
        if known and len(numbers) % 4:
            report.error(
                codes.REGIONS_SYNTAX,
                f"the faces of {first}-{second} have {len(numbers)} numbers, not a multiple of 4",
                line.span,
                "each face is x1 y1 x2 y2",
            )
            known = False
        if known:
            faces = tuple(
                ((numbers[i], numbers[i + 1]), (numbers[i + 2], numbers[i + 3]))
                for i in range(0, len(numbers), 4)
            )
            transitions.append(Transition(first, second, faces, line.span))
    return transitions
