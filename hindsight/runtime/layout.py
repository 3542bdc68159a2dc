"""Label placement: boxes of known sizes placed near their anchors so that no two of them overlap.

In: `Label`s (an anchor, the box's width and height, the box centres to try in order of preference and
optionally an area the box should stay in), the bounds every box must lie in, and points to keep
uncovered (markers). Out: one `Box` per label. Greedy, in the labels' order (the first placed keep
their best place): each label takes the first candidate that overlaps no placed box and lies in the
bounds, preferring one inside its area and covering fewest markers. Where every candidate overlaps,
the one with the least overlap is taken (`overlaps` tells). Pure and deterministic.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

from shapely import Polygon, box

Vector = tuple[float, float]

MAX_ROWS, MAX_COLUMNS = 16, 9  # candidate places of a name inside its region

DIRECTIONS = (  # unit steps round an anchor: right, up, left, down, then the diagonals
    (1.0, 0.0),
    (0.0, 1.0),
    (-1.0, 0.0),
    (0.0, -1.0),
    (1.0, 1.0),
    (-1.0, 1.0),
    (-1.0, -1.0),
    (1.0, -1.0),
)


@dataclass(frozen=True, slots=True)
class Box:
    """An axis-aligned box, (x0, y0) its lower left corner and (x1, y1) its upper right one."""

    x0: float
    y0: float
    x1: float
    y1: float

    @property
    def centre(self) -> Vector:
        return ((self.x0 + self.x1) / 2, (self.y0 + self.y1) / 2)

    def intersects(self, other: Box) -> bool:
        """Tell whether the two boxes share an area (touching edges do not count)."""
        return self.x0 < other.x1 and other.x0 < self.x1 and self.y0 < other.y1 and other.y0 < self.y1

    def overlap(self, other: Box) -> float:
        width = min(self.x1, other.x1) - max(self.x0, other.x0)
        height = min(self.y1, other.y1) - max(self.y0, other.y0)
        return max(0.0, width) * max(0.0, height)

    def inside(self, other: Box) -> bool:
        return other.x0 <= self.x0 and self.x1 <= other.x1 and other.y0 <= self.y0 and self.y1 <= other.y1

    def covers(self, point: Vector) -> bool:
        return self.x0 <= point[0] <= self.x1 and self.y0 <= point[1] <= self.y1

    def as_polygon(self) -> Polygon:
        return box(self.x0, self.y0, self.x1, self.y1)

    def nearest(self, point: Vector) -> Vector:
        """Return the point of the box nearest to `point` (where a leader line from it ends)."""
        return (min(max(point[0], self.x0), self.x1), min(max(point[1], self.y0), self.y1))


@dataclass(frozen=True, slots=True)
class Label:
    """A label to place: its anchor, its box's size, the centres to try and the area it belongs in."""

    anchor: Vector
    width: float
    height: float
    candidates: tuple[Vector, ...]
    area: Polygon | None = None  # preferably inside this (a region's name inside the region)


def centred(centre: Vector, width: float, height: float) -> Box:
    """Return the box of the given size centred on a point."""
    return Box(centre[0] - width / 2, centre[1] - height / 2, centre[0] + width / 2, centre[1] + height / 2)


def around(anchor: Vector, width: float, height: float, gaps: Sequence[float]) -> tuple[Vector, ...]:
    """Return box centres round an anchor: for each gap, the box that far away in each direction."""
    centres: list[Vector] = []
    for gap in gaps:
        for dx, dy in DIRECTIONS:
            centres.append((anchor[0] + dx * (gap + width / 2), anchor[1] + dy * (gap + height / 2)))
    return tuple(centres)


def within(area: Polygon, width: float, height: float, step: float) -> tuple[Vector, ...]:
    """Return centres of boxes inside an area, from its top down, each row centre first then outwards
    (at most MAX_ROWS x MAX_COLUMNS of them: the step grows in a large area)."""
    x0, y0, x1, y1 = area.bounds
    inset = step / 2
    across, down = x1 - x0 - width - 2 * inset, y1 - y0 - height - 2 * inset
    step_x, step_y = max(step, across / (MAX_COLUMNS - 1)), max(step, down / (MAX_ROWS - 1))
    rows = max(1, math.floor(down / step_y + 1e-9) + 1)
    columns = max(1, math.floor(across / step_x + 1e-9) + 1)
    middle = (x0 + x1) / 2
    spread = sorted(range(columns), key=lambda k: (abs(k - (columns - 1) / 2), k))
    left = middle - (columns - 1) * step_x / 2
    centres = []
    for row in range(rows):
        y = y1 - inset - height / 2 - row * step_y
        for k in spread:
            centre = (left + k * step_x, y)
            if area.contains(centred(centre, width, height).as_polygon()):
                centres.append(centre)
    return tuple(centres)


def place(labels: Sequence[Label], bounds: Box, markers: Sequence[Vector] = ()) -> tuple[Box, ...]:
    """Place every label (in order); return their boxes."""
    placed: list[Box] = []
    for label in labels:
        best: tuple[tuple[float, ...], Box] | None = None
        for index, centre in enumerate(label.candidates or (label.anchor,)):
            candidate = centred(centre, label.width, label.height)
            clash = sum(candidate.overlap(other) for other in placed)
            outside = 0.0 if candidate.inside(bounds) else 1.0
            astray = 0.0
            if label.area is not None and not label.area.contains(candidate.as_polygon()):
                astray = 1.0
            covered = sum(candidate.covers(m) and m != label.anchor for m in markers)
            score = (float(clash > 0), outside, astray, float(covered), clash, float(index))
            if best is None or score < best[0]:
                best = (score, candidate)
        assert best is not None
        placed.append(best[1])
    return tuple(placed)


def overlaps(boxes: Sequence[Box]) -> list[tuple[int, int]]:
    """Return the pairs of boxes that overlap (none, when the layout succeeded)."""
    return [(i, j) for (i, a), (j, b) in itertools.combinations(enumerate(boxes), 2) if a.intersects(b)]
