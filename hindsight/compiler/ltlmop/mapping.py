"""The decomposed map written as our map YAML, Transitions checked against it, topology-only plans.

In: a `Decomposition` (or a `RegionsFile` with only Transitions). Out: the `*.map.yaml` text that
`compiler.maps.load_map` reads (pieces as regions in order, obstacles), the warnings where the file's
Transitions disagree with the adjacency computed from the polygons, and the synthetic polygons of a
topology-only map.
"""

from __future__ import annotations

from collections.abc import Sequence

from shapely import Polygon

from hindsight.compiler import maps
from hindsight.compiler.diagnostics import Diagnostics
from hindsight.compiler.ltlmop import codes
from hindsight.compiler.ltlmop.decompose import Decomposition, Shape
from hindsight.compiler.ltlmop.regions_file import RegionsFile
from hindsight.compiler.ltlmop.topology import synthetic_plan
from hindsight.compiler.source import Span


def number_text(value: float) -> str:
    """Write a coordinate in metres: at most 6 decimals, no trailing zeros, no '-0'."""
    text = f"{value:.6f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def points_text(polygon: Polygon) -> str:
    coordinates = list(polygon.exterior.coords)[:-1]
    return "[" + ", ".join(f"[{number_text(x)}, {number_text(y)}]" for x, y in coordinates) + "]"


def map_yaml(decomposition: Decomposition, origin: str) -> str:
    """Return our map file for the pieces of a decomposition."""
    lines = [f"# Made by hindsight import-ltlmop from {origin}"]
    for region, pieces in decomposition.mapping:
        if pieces != (region,):
            lines.append(f"# {region} = {', '.join(pieces) if pieces else '(nothing: no area left)'}")
    lines.append("regions:")
    for piece in decomposition.pieces:
        lines.append(f"  - name: {piece.name}")
        lines.append(f"    points: {points_text(piece.polygon)}")
    if decomposition.obstacles:
        lines.append("obstacles:")
        counts: dict[str, int] = {}
        for name, polygon in decomposition.obstacles:
            counts[name] = counts.get(name, 0) + 1
            lines.append(f"  - name: {name if counts[name] == 1 else f'{name}_{counts[name]}'}")
            lines.append(f"    points: {points_text(polygon)}")
    return "\n".join(lines) + "\n"


def adjacency_notes(
    regions: RegionsFile, shapes: Sequence[Shape], diagnostics: Diagnostics, notes: list[str]
) -> None:
    """Warn where the file's Transitions and the polygons disagree about which regions touch."""
    if not regions.transitions:
        return
    obstacles = {name for name, _ in regions.obstacles}
    users = [s for s in shapes if s.name.lower() != "boundary" and s.name not in obstacles]
    computed: set[frozenset[str]] = set()
    for i, first in enumerate(users):
        for second in users[i + 1 :]:
            if first.geometry.distance(second.geometry) > maps.TOLERANCE:
                continue
            shared = maps.shared_boundary_length(first.geometry, second.geometry)
            if shared > maps.MIN_SHARED_LENGTH:
                computed.add(frozenset((first.name, second.name)))
    listed = {frozenset((t.first, t.second)): t.span for t in regions.transitions if t.first != t.second}
    by_name = {s.name: s for s in users}
    for pair, span in listed.items():
        if pair in computed or not pair <= by_name.keys():
            continue
        a, b = sorted(pair)
        gap = by_name[a].geometry.distance(by_name[b].geometry)
        message = f"Transitions lists {a}-{b}, but their polygons share no edge (closest {gap:.6g} m apart)"
        diagnostics.warning(
            codes.TRANSITION_MISMATCH,
            message,
            regions.source,
            span,
            "the decomposition's free space 'others' connects them when both touch it; "
            "without decompose the robot cannot cross",
        )
        notes.append(message)
    for pair in sorted(computed - listed.keys(), key=sorted):
        a, b = sorted(pair)
        message = f"{a} and {b} share an edge that Transitions does not list; adjacency follows the polygons"
        diagnostics.warning(
            codes.TRANSITION_MISMATCH,
            message,
            regions.source,
            by_name[b].span or Span(0, 1),
            "LTLMoP's region editor recomputes Transitions when it saves the file",
        )
        notes.append(message)


def topology_only_shapes(
    regions: RegionsFile, diagnostics: Diagnostics, notes: list[str]
) -> list[Shape] | None:
    """Return synthetic polygons whose shared edges are exactly the Transitions, or None (not planar)."""
    names = [r.name for r in regions.regions if not r.is_boundary]
    obstacles = {name for name, _ in regions.obstacles}
    names = [n for n in names if n not in obstacles]
    pairs = [(t.first, t.second) for t in regions.transitions if t.first in names and t.second in names]
    plan = synthetic_plan(names, pairs)
    if plan is None:
        diagnostics.error(
            codes.NOT_PLANAR,
            "the Transitions of this topology-only map cannot be drawn as a floor plan (not a planar graph)",
            regions.source,
            regions.transitions[0].span if regions.transitions else Span(0, 1),
            "regions that share edges in a plane form a planar graph; draw the regions' polygons instead",
        )
        return None
    spans = {r.name: r.span for r in regions.regions}
    notes.append(
        "topology-only map (no polygons): each region gets synthetic geometry, a disc with a strip to each "
        "neighbour, so that the regions that share an edge are exactly the Transitions"
    )
    faceless = sum(1 for t in regions.transitions if not t.faces)
    if faceless:
        notes.append(
            f"{faceless} of the {len(regions.transitions)} Transitions list no faces: Hindsight takes each "
            "for a shared edge, but LTLMoP reads a line without faces as no transition (its robot then "
            "cannot move between those regions, and its verdict can differ); give each line a face to "
            "have LTLMoP agree"
        )
    return [Shape(name, plan[name], spans[name]) for name in names]
