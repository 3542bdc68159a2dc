"""Locative regions (`near A`, `within D of A`, `between A and B`) built with shapely, for the overlay.

In: the locatives the sentences use, the user regions and the obstacles in metres (a locative may name
an obstacle, as in LTLMoP), the boundary and the pixel transform (LTLMoP's distances are in map units,
pixels). Out: one `Shape` per locative: `near A` and `within D of A` are A grown by the distance (A
included), `between A and B` is the convex hull of both minus both; each is clipped to the boundary. An
unknown region is a located error in the .spec.
"""

from __future__ import annotations

from collections.abc import Sequence

import shapely

from hindsight.compiler.diagnostics import Diagnostics, did_you_mean
from hindsight.compiler.locative_regions import locative_shape
from hindsight.compiler.ltlmop import codes
from hindsight.compiler.ltlmop.decompose import GRID, MIN_AREA, Shape, _polygonal
from hindsight.compiler.ltlmop.sentences import Locative, describe
from hindsight.compiler.ltlmop.units import PixelTransform
from hindsight.compiler.source import Source, Span
from hindsight.compiler.syntax import LocativeKind


def build_locatives(
    locatives: Sequence[tuple[Span, Locative]],
    users: Sequence[Shape],
    boundary: Shape | None,
    transform: PixelTransform,
    source: Source,
    diagnostics: Diagnostics,
    notes: list[str],
    obstacles: Sequence[Shape] = (),
) -> list[Shape] | None:
    """Return the locative regions in metres, or None when one names an unknown region.

    A locative may name an obstacle (`between Tree and Wall`), as in LTLMoP: its shape is the obstacle's,
    and the overlay subtracts the obstacles from the region it makes."""
    by_name = {shape.name: shape for shape in (*obstacles, *users)}
    shapes: list[Shape] = []
    failed = False
    for span, locative in locatives:
        missing = [name for name in locative.regions if name not in by_name]
        if missing:
            diagnostics.error(
                codes.UNKNOWN_REGION,
                f"'{locative.phrase}' names region '{missing[0]}', which the map does not have",
                source,
                span,
                did_you_mean(missing[0], by_name) or f"the regions are {', '.join(sorted(by_name))}",
            )
            failed = True
            continue
        parts = [by_name[name].geometry for name in locative.regions]
        kind: LocativeKind = "between" if locative.kind == "between" else "within"
        geometry = locative_shape(kind, parts, locative.distance * transform.unit, GRID)
        if boundary is not None:
            geometry = shapely.intersection(geometry, boundary.geometry, grid_size=GRID)
        polygonal = _polygonal(shapely.set_precision(geometry, GRID))
        if polygonal.is_empty or polygonal.area < MIN_AREA:
            notes.append(f"locative {locative.name} ({describe(locative)}) is empty: it is written false")
            continue
        notes.append(f"locative {locative.name}: {describe(locative)}, {polygonal.area:.6g} m²")
        shapes.append(Shape(locative.name, polygonal, span))
    return None if failed else shapes
