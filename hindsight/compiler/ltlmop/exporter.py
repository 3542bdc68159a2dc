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
from typing import Literal

import shapely
from shapely import Polygon
from shapely.geometry.polygon import orient

from hindsight.compiler import maps
from hindsight.compiler.diagnostics import Diagnostics
from hindsight.compiler.ltlmop.decompose import GRID
from hindsight.compiler.ltlmop.ltl_export import NotSayable, ltl_lines, ltlmop_names
from hindsight.compiler.ltlmop.units import DEFAULT_SCALE
from hindsight.compiler.parse import parse
from hindsight.compiler.pipeline import Compilation

Form = Literal["auto", "structured", "ltl"]
_COLOURS = (
    (255, 170, 100),
    (100, 200, 255),
    (170, 255, 120),
    (255, 120, 200),
    (200, 170, 255),
    (255, 240, 120),
)
# Sentences of Hindsight's grammar that LTLMoP's structured English does not have, or that real LTLMoP
# refuses although its documentation has them (dynamic groups, `always do X and do not Y`).
_NOT_IN_LTLMOP = re.compile(
    r"^\s*(?:once|after|while|eventually|repeatedly|only\s+(?:once|after))\b|\beach\b|\b(?:have|has)\s+"
    r"(?:not\s+)?(?:sensed|activated|visited|been)\b|\bre-?synthesi[sz]e\b|\bat\s+least\s+once\b"
    r"|\b(?:add\s+to|remove\s+from)\s+[A-Za-z_]|\balways\s+do\b.*\band\s+do\b",
    re.IGNORECASE,
)


@dataclass(frozen=True, slots=True)
class Exported:
    spec: str
    regions: str
    notes: tuple[str, ...]
    # every sentence means in LTLMoP what it means here (no sentence LTLMoP lacks, the classic dialect)
    same_meaning: bool = True


def export_mission(
    compilation: Compilation, stem: str, scale: float = DEFAULT_SCALE, form: Form = "auto"
) -> Exported:
    """Return the LTLMoP project of a compiled mission; the regions file is `<stem>.regions`.

    `form` "structured" writes the sentences, "ltl" the compiled GR(1) spec as raw LTL, and "auto" the
    sentences where LTLMoP's structured English says what they say here, else the raw LTL."""
    source = compilation.unit.source
    syntax = parse(source, Diagnostics())
    header = syntax.header
    world = compilation.unit.world
    notes: list[str] = []
    unsaid = [s.text for s in syntax.sentences if _NOT_IN_LTLMOP.search(s.text)]
    same_meaning = header.dialect == "classic" and not unsaid
    body: list[str] | None = None
    if form == "ltl" or (form == "auto" and not same_meaning):
        body = _raw_ltl(compilation, notes, asked=form == "ltl")
    if body is not None:
        if form == "auto":
            why = "the memory dialect" if header.dialect != "classic" else f"{len(unsaid)} sentence(s)"
            notes.append(
                f"LTLMoP's structured English cannot say {why} of this mission as it means here: exported "
                "as raw LTL (parser: ltl), the compiled GR(1) spec with each sentence in a comment "
                "(--form structured writes the sentences)"
            )
        places = [_Place(r.name, r.polygon, (r.name,)) for r in world.regions] if world is not None else []
        sentences = body
        same_meaning = True
    else:
        if header.dialect != "classic":
            notes.append(
                "the mission uses the memory dialect: LTLMoP reads a bare 'visit X' as a patrol, not 'at "
                "least once' (write 'dialect: classic' to export without a change of meaning)"
            )
        for text in unsaid:
            notes.append(f"LTLMoP's structured English has no such sentence (kept as written): {text}")
        sentences = [_for_ltlmop(line, notes) for line in _spec_lines(source.text)]
        places = _places(world, sentences) if world is not None else []
        sentences = [_with_region_names(line, places) for line in sentences]
    if world is not None and world.obstacles:
        names = ", ".join(dict.fromkeys(o.name for o in world.obstacles))
        notes.append(
            f"obstacles are not exported ({names}): without decomposition LTLMoP would take them for "
            "regions the robot may enter; the regions already leave their area out"
        )
    regions_text = _regions_text(world, places, scale)
    options = {
        "convexify": "False",
        "decompose": "False",
        "fastslow": "True" if header.fastslow else "False",
        "parser": "structured" if body is None else "ltl",
        "symbolic": "False",
        # JTLV: LTLMoP's default, the only synthesizer it runs with fastslow, symbolic or its analysis.
        "synthesizer": "jtlv",
        "use_region_bit_encoding": "True" if header.encoding == "binary" else "False",
    }
    if body is None:
        customs, sensors = tuple(c.name for c in header.customs), tuple(s.name for s in header.sensors)
    else:  # the raw LTL declares every variable it uses, under its name there
        written = ltlmop_names(compilation.spec)
        kinds = {v.name: v.kind for v in compilation.spec.variables}
        customs = tuple(written[n] for n, k in kinds.items() if k in ("custom", "memory", "resynthesize"))
        sensors = tuple(written[n] for n, k in kinds.items() if k in ("sensor", "env_memory"))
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
        *customs,
        "",
        "RegionFile: # Relative path of region description file",
        f"{stem}.regions",
        "",
        "Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)",
        *(f"{name}, 1" for name in sensors),
        "",
        "",
        "======== SPECIFICATION ========",
        "",
        "Spec: # Specification in structured English",
        *sentences,
    ]
    return Exported("\n".join(lines) + "\n", regions_text, tuple(notes), same_meaning)


def _raw_ltl(compilation: Compilation, notes: list[str], asked: bool) -> list[str] | None:
    """Return the raw LTL `Spec:` lines, or None (with a note) where the spec has no such form."""
    spec, world = compilation.spec, compilation.unit.world
    why = ""
    if spec.initial != "robotics":
        why = f"its initial semantics is {spec.initial}; LTLMoP's JTLV reads robotics"
    elif spec.regions is not None and (world is None or tuple(world.names) != spec.regions.regions):
        why = "its regions are not in the map's order"
    else:
        try:
            return ltl_lines(spec)
        except NotSayable as error:
            why = str(error)
    if asked:
        notes.append(f"not exported as raw LTL ({why}): the sentences are written instead")
    return None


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


_INFINITELY_OFTEN = re.compile(r"^\s*infinitely\s+often\b", re.IGNORECASE)
# a tense phrase before a name: LTLMoP's `Infinitely often` takes the bare condition
_PHRASE = re.compile(
    r"\b(?:you|the\s+robot|it)\s+(?:(?:were|are|was|is)\s+(not\s+)?(?:in|sensing|activating)"
    r"|(did\s+not\s+)(?:sense|activate)|(?:sensed|activated))\s+",
    re.IGNORECASE,
)


def _for_ltlmop(line: str, notes: list[str]) -> str:
    """Return a sentence as LTLMoP reads it.

    `Always not false` (an obstacle's or an empty region's word after an import) says nothing, and
    LTLMoP has no `false` there, so it becomes a comment. `Infinitely often` takes a bare condition in
    LTLMoP (`Infinitely often living or kitchen`): a goal has no tense, so the phrases `you were in`,
    `you are sensing`... are left out, and `not` kept."""
    body, _, comment = line.partition("#")
    if _INFINITELY_OFTEN.match(body) and _PHRASE.search(body):
        bare = _PHRASE.sub(lambda found: "not " if found[1] or found[2] else "", body).rstrip()
        notes.append(f"'{body.strip()}' is exported as '{bare.strip()}': LTLMoP's goals take bare names")
        return f"{bare}  # {comment.strip()}" if comment.strip() else bare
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


@dataclass(frozen=True, slots=True)
class _Place:
    """A region of the export: one of the map's, or the pieces an import made of one user region, whole
    again under the user's name."""

    name: str
    polygon: Polygon
    members: tuple[str, ...]  # the map regions it is made of


_PIECES_COMMENT = re.compile(r"^# ([A-Za-z_]\w*) = ([A-Za-z_]\w*(?:, [A-Za-z_]\w*)*)[ \t]*$", re.MULTILINE)


def _places(world: maps.Map, sentences: list[str]) -> list[_Place]:
    """Return the export's regions: the map's, with the pieces of a user region made whole again.

    A map that `import-ltlmop` wrote lists, in comments, the pieces it cut each user region into (where
    regions overlapped, for convexify or around a hole). LTLMoP without decomposition takes any simple
    polygon, so a region whose pieces are its own alone (no other region's), whose sentences name them
    only all together, and whose pieces join into one polygon without holes goes out whole under the
    user's name. Every other region goes out as the map has it."""
    names = set(world.names)
    groups = [
        (found[1], tuple(found[2].split(", ")))
        for found in _PIECES_COMMENT.finditer(world.source.text)
        if world.source.text.startswith("# Made by hindsight import-ltlmop")
    ]
    owners: dict[str, int] = {}
    for _, pieces in groups:
        for piece in pieces:
            owners[piece] = owners.get(piece, 0) + 1
    whole: dict[str, tuple[str, tuple[str, ...]]] = {}
    for name, pieces in groups:
        if name == "others" or name in names or not set(pieces) <= names:
            continue
        if any(owners[piece] > 1 for piece in pieces):
            continue  # a piece of two regions (an overlap): LTLMoP would need the decomposition
        restored = [_with_region_names(line, [_Place(name, Polygon(), pieces)]) for line in sentences]
        if any(re.search(rf"\b(?:{'|'.join(map(re.escape, pieces))})\b", line) for line in restored):
            continue  # a sentence names one piece alone
        union = shapely.union_all([world.regions[world.index(p)].polygon for p in pieces], grid_size=GRID)
        if isinstance(union, Polygon) and not union.interiors:
            for piece in pieces:
                whole[piece] = (name, pieces)
            whole[name] = (name, pieces)
    places: list[_Place] = []
    done: set[str] = set()
    for region in world.regions:
        if region.name not in whole:
            places.append(_Place(region.name, region.polygon, (region.name,)))
            continue
        name, pieces = whole[region.name]
        if name not in done:
            done.add(name)
            polygons = [world.regions[world.index(p)].polygon for p in pieces]
            union = shapely.union_all(polygons, grid_size=GRID)
            assert isinstance(union, Polygon)
            places.append(_Place(name, orient(union), pieces))
    return places


def _with_region_names(line: str, places: list[_Place]) -> str:
    """Return a sentence with each whole region's pieces written as its name: the disjunction the
    import wrote, `(p1 or p2)`, the list in a Group sentence, `p1, p2`, or the one piece's name."""
    for place in places:
        if place.members == (place.name,):
            continue
        pieces = place.members
        line = line.replace("(" + " or ".join(pieces) + ")", place.name)
        line = re.sub(rf"\b{re.escape(', '.join(pieces))}\b", place.name, line)
        if len(pieces) == 1:
            line = re.sub(rf"\b{re.escape(pieces[0])}\b", place.name, line)
    return line


def _regions_text(world: maps.Map | None, places: list[_Place], scale: float) -> str:
    shapes = places
    # y is flipped about the highest point: the lowest pixel row is the map's lowest point, so importing
    # at the same scale gives the coordinates back exactly when the map starts at y = 0.
    top = max((y for place in shapes for _, y in place.polygon.exterior.coords), default=0.0)
    entries = []
    # colours from the second on, as when the boundary came first (it kept the first)
    for index, place in enumerate(shapes, start=1):
        pixels = [_pixels(point, top, scale) for point in list(place.polygon.exterior.coords)[:-1]]
        x0 = min(p[0] for p in pixels)
        y0 = min(p[1] for p in pixels)
        entries.append(
            {
                "name": place.name,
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
        place_of = {member: i for i, place in enumerate(places) for member in place.members}
        pairs: list[tuple[int, int]] = []  # in the map's order: each region, then its neighbours
        for region, neighbours in zip(world.regions, world.adjacency, strict=True):
            for other in neighbours:
                first, second = place_of[region.name], place_of[other]
                if first < second and (first, second) not in pairs:
                    pairs.append((first, second))
        for first, second in sorted(pairs, key=lambda pair: pair[0]):
            faces = _faces(places[first].polygon, places[second].polygon, top, scale)
            lines.append("\t".join([places[first].name, places[second].name, *(str(v) for v in faces)]))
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
