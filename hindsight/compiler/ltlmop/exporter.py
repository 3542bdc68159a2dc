"""Our mission and map out as an LTLMoP project (`hindsight export-ltlmop`), for users of its GUI.

In: a compiled mission (`Compilation`: its header, sentences and map). Out: an `Exported` with the
`.spec` text (SETTINGS with every proposition enabled, `decompose: False` since our regions never
overlap, the encoding, the JTLV synthesizer; SPECIFICATION with the sentences), the `.regions` text
(JSON layout, pixels at DEFAULT_SCALE with y flipped, Transitions with the shared faces), and notes on
what LTLMoP cannot read. Without decomposition LTLMoP takes every region of the file for a place the
robot may be, so the file has the map's regions alone: no boundary and no obstacles (a note names the
obstacles left out). Importing the result gives the same mission.
"""

from __future__ import annotations

import itertools
import json
import re
from dataclasses import dataclass
from pathlib import Path

import shapely
from shapely import Polygon

from hindsight.compiler import maps
from hindsight.compiler.diagnostics import Diagnostics
from hindsight.compiler.ltlmop.units import DEFAULT_SCALE
from hindsight.compiler.parse import parse
from hindsight.compiler.pipeline import Compilation

_COLOURS = (
    (255, 170, 100),
    (100, 200, 255),
    (170, 255, 120),
    (255, 120, 200),
    (200, 170, 255),
    (255, 240, 120),
)
# Sentences of Hindsight's grammar that LTLMoP's structured English does not have.
_NOT_IN_LTLMOP = re.compile(
    r"^\s*(?:once|after|while|eventually|repeatedly|only\s+(?:once|after))\b|\beach\b|\b(?:have|has)\s+"
    r"(?:not\s+)?(?:sensed|activated|visited|been)\b|\bre-?synthesi[sz]e\b|\bat\s+least\s+once\b",
    re.IGNORECASE,
)


@dataclass(frozen=True, slots=True)
class Exported:
    spec: str
    regions: str
    notes: tuple[str, ...]


def export_mission(compilation: Compilation, stem: str, scale: float = DEFAULT_SCALE) -> Exported:
    """Return the LTLMoP project of a compiled mission; the regions file is `<stem>.regions`."""
    source = compilation.unit.source
    syntax = parse(source, Diagnostics())
    header = syntax.header
    world = compilation.unit.world
    notes: list[str] = []
    if header.dialect != "classic":
        notes.append(
            "the mission uses the memory dialect: LTLMoP reads a bare 'visit X' as a patrol, not 'at least "
            "once' (write 'dialect: classic' to export without a change of meaning)"
        )
    for sentence in syntax.sentences:
        if _NOT_IN_LTLMOP.search(sentence.text):
            notes.append(
                f"LTLMoP's structured English has no such sentence (kept as written): {sentence.text}"
            )
    sentences = [_for_ltlmop(line, notes) for line in _spec_lines(source.text)]
    if world is not None and world.obstacles:
        names = ", ".join(dict.fromkeys(o.name for o in world.obstacles))
        notes.append(
            f"obstacles are not exported ({names}): without decomposition LTLMoP would take them for "
            "regions the robot may enter; the regions already leave their area out"
        )
    regions_text = _regions_text(world, scale)
    options = {
        "convexify": "False",
        "decompose": "False",
        "fastslow": "True" if header.fastslow else "False",
        "parser": "structured",
        "symbolic": "False",
        # JTLV: LTLMoP's default, the only synthesizer it runs with fastslow, symbolic or its analysis.
        "synthesizer": "jtlv",
        "use_region_bit_encoding": "True" if header.encoding == "binary" else "False",
    }
    lines = [
        "# This is a specification definition file for the LTLMoP toolkit.",
        "# Format details are described at the beginning of each section below.",
        f"# Exported by hindsight export-ltlmop from {Path(source.path).name}.",
        "",
        "",
        "======== SETTINGS ========",
        "",
        "Actions: # List of action propositions and their state (enabled = 1, disabled = 0)",
        *(f"{a.name}, 1" for a in header.actions),
        "",
        "CompileOptions:",
        *(f"{key}: {value}" for key, value in options.items()),
        "",
        "Customs: # List of custom propositions",
        *(c.name for c in header.customs),
        "",
        "RegionFile: # Relative path of region description file",
        f"{stem}.regions",
        "",
        "Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)",
        *(f"{s.name}, 1" for s in header.sensors),
        "",
        "",
        "======== SPECIFICATION ========",
        "",
        "Spec: # Specification in structured English",
        *sentences,
    ]
    return Exported("\n".join(lines) + "\n", regions_text, tuple(notes))


def _spec_lines(text: str) -> list[str]:
    """Return the lines after '---', comments kept, each continued sentence joined onto one line."""
    body = re.split(r"^---[ \t]*$", text, maxsplit=1, flags=re.MULTILINE)[-1]
    lines: list[str] = []
    for line in body.strip("\n").splitlines():
        if line[:1] in (" ", "\t") and line.strip() and lines and not line.strip().startswith("#"):
            lines[-1] = f"{lines[-1].partition('#')[0].rstrip()} {line.strip()}"
        else:
            lines.append(line.rstrip())
    return lines


_ALWAYS_TRUE = re.compile(
    r"^\s*always\s+(?:not\s+\(?\s*false\s*\)?|\(?\s*true\s*\)?)\s*\.?\s*$", re.IGNORECASE
)


def _for_ltlmop(line: str, notes: list[str]) -> str:
    """Return a sentence as LTLMoP reads it: `Always not false` (an obstacle's or an empty region's
    word after an import) says nothing, and LTLMoP has no `false` there, so it becomes a comment."""
    body, _, comment = line.partition("#")
    if not _ALWAYS_TRUE.match(body):
        return line
    notes.append(f"'{body.strip()}' always holds and LTLMoP cannot read it: exported as a comment")
    return f"# {body.strip()} (always holds){'  # ' + comment.strip() if comment.strip() else ''}"


def _pixels(point: tuple[float, float], top: float, scale: float) -> list[float]:
    x, y = point
    return [_clean(x / scale), _clean((top - y) / scale)]


def _clean(value: float) -> float:
    rounded = round(value, 6)
    return int(rounded) if rounded == int(rounded) else rounded


def _regions_text(world: maps.Map | None, scale: float) -> str:
    shapes = [] if world is None else list(world.regions)
    # y is flipped about the highest point: the lowest pixel row is the map's lowest point, so importing
    # at the same scale gives the coordinates back exactly when the map starts at y = 0.
    top = max((y for shape in shapes for _, y in shape.points), default=0.0)
    entries = []
    # colours from the second on, as when the boundary came first (it kept the first)
    for index, (name, points) in enumerate(((shape.name, shape.points) for shape in shapes), start=1):
        pixels = [_pixels(point, top, scale) for point in points]
        x0 = min(p[0] for p in pixels)
        y0 = min(p[1] for p in pixels)
        entries.append(
            {
                "name": name,
                "color": list(_COLOURS[index % len(_COLOURS)]),
                "type": "poly",
                "position": [x0, y0],
                "size": [_clean(max(p[0] for p in pixels) - x0), _clean(max(p[1] for p in pixels) - y0)],
                "points": [[_clean(p[0] - x0), _clean(p[1] - y0)] for p in pixels],
                "holeList": [],
            }
        )
    lines = [
        "# This is a region definition file for the LTLMoP toolkit.",
        "# Format details are described at the beginning of each section below.",
        "# Note that all values are separated by *tabs*.",
        "",
        "Background: # Relative path of background image file",
        "None",
        "",
        "CalibrationPoints: # Vertices to use for map calibration: (vertex_region_name, vertex_index)",
        "",
        "Obstacles: # Names of regions to treat as obstacles",
        "",
        "Regions: # Stored as JSON string",
        json.dumps(entries, indent=4),
        "",
        "Transitions: # Region 1 Name, Region 2 Name, Bidirectional transition faces (face1_x1, face1_y1, "
        "face1_x2, face1_y2, face2_x1, ...)",
    ]
    if world is not None:
        for region, neighbours in zip(world.regions, world.adjacency, strict=True):
            for other in neighbours:
                if world.index(other) > world.index(region.name):
                    faces = _faces(region.polygon, world.regions[world.index(other)].polygon, top, scale)
                    lines.append("\t".join([region.name, other, *(str(v) for v in faces)]))
    return "\n".join(lines) + "\n"


def _faces(first: Polygon, second: Polygon, top: float, scale: float) -> list[float]:
    near = second.boundary.buffer(maps.TOLERANCE, quad_segs=1)
    shared = shapely.intersection(first.boundary, near, grid_size=maps.GRID_SIZE)
    values: list[float] = []
    for part in shapely.get_parts(shapely.line_merge(shared) if shared.geom_type != "LineString" else shared):
        coordinates = list(getattr(part, "coords", []))
        if len(coordinates) >= 2 and part.length > maps.MIN_SHARED_LENGTH:
            for start, end in itertools.pairwise(coordinates):
                values += _pixels(start, top, scale) + _pixels(end, top, scale)
    return values
