"""Shortest paths for the robot's centre through free space: a visibility graph over its corners.

In: the free space (where the centre may be: the regions it may cross, shrunk by a clearance from the
walls, minus the obstacles grown by it), a slack space around it, a goal inside it and the robot's
position. Out: the next point to head for on the shortest path (the goal itself once it is in sight),
or None when the goal cannot be reached. A shortest path in a polygon bends only at its corners
(Lozano-Pérez and Wesley 1979), so L- and U-shaped rooms, rooms with obstacles and any other
non-convex free space are crossed without leaving it. Pure: a `Space` is built once and the distances
to a goal are cached on it.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass, field

import shapely
from shapely import LineString, Point
from shapely.geometry.polygon import orient
from shapely.ops import nearest_points

Vector = tuple[float, float]

TOLERANCE = 1e-6  # metres: a segment along the free space's boundary still lies in it


@dataclass(frozen=True, eq=False)
class Space:
    """Free space prepared for planning: its corners and which corners see each other.

    `area` is where the path runs; `slack` (containing it) is where the robot itself may start from,
    so that a robot pushed a little towards a wall still plans from where it is.
    """

    area: shapely.Geometry
    slack: shapely.Geometry
    corners: tuple[Vector, ...]
    sight: tuple[tuple[tuple[int, float], ...], ...]  # per corner: (other corner, distance) in view
    _distances: dict[Vector, tuple[float, ...]] = field(default_factory=dict, repr=False)


def build_space(area: shapely.Geometry, slack: shapely.Geometry | None = None) -> Space:
    """Prepare free space for planning (its corners and their visibility graph)."""
    closed = area.buffer(TOLERANCE, join_style="mitre")
    shapely.prepare(closed)
    loose = closed if slack is None else shapely.union(slack, closed)
    shapely.prepare(loose)
    corners = _corners(area)
    sight: list[list[tuple[int, float]]] = [[] for _ in corners]
    for i, a in enumerate(corners):
        for j in range(i + 1, len(corners)):
            b = corners[j]
            if _sees(closed, a, b):
                length = math.dist(a, b)
                sight[i].append((j, length))
                sight[j].append((i, length))
    return Space(closed, loose, corners, tuple(tuple(row) for row in sight))


def contains(space: Space, point: Vector) -> bool:
    """Tell whether a point lies in the free space (boundary included)."""
    return bool(shapely.contains_xy(space.area, point[0], point[1]))


def next_point(space: Space, pose: Vector, goal: Vector) -> Vector | None:
    """Return the next point of the shortest path from pose to goal, or None if the goal is cut off.

    A robot outside the slack space is first brought back to the nearest point of the free space.
    """
    if shapely.contains_xy(space.slack, pose[0], pose[1]):
        return _step(space, pose, goal)
    near, _ = nearest_points(space.area, Point(pose))
    back = (float(near.x), float(near.y))
    return back if _step(space, back, goal) is not None else None


def path(space: Space, start: Vector, goal: Vector) -> tuple[Vector, ...] | None:
    """Return the whole shortest path from start to goal (both included), or None if cut off."""
    points = [start]
    for _ in range(len(space.corners) + 2):
        step = next_point(space, points[-1], goal)
        if step is None:
            return None
        points.append(step)
        if step == goal:
            return tuple(points)
    return None  # a cycle would be a bug in the distances; no path rather than a loop


def _step(space: Space, pose: Vector, goal: Vector) -> Vector | None:
    """Return the goal if pose sees it, else the corner in view that starts the shortest way."""
    if _sees(space.slack, pose, goal):
        return goal
    distances = _distances_to(space, goal)
    best: tuple[float, float, int] | None = None
    for index, corner in enumerate(space.corners):
        rest = distances[index]
        if math.isinf(rest) or corner == pose:
            continue
        total = math.dist(pose, corner) + rest
        # ties go to the corner further along the path, so a robot at a corner moves on
        if (best is None or (total, rest, index) < best) and _sees(space.slack, pose, corner):
            best = (total, rest, index)
    return None if best is None else space.corners[best[2]]


def _distances_to(space: Space, goal: Vector) -> tuple[float, ...]:
    """Return each corner's shortest distance to the goal inside the free space (Dijkstra)."""
    known = space._distances.get(goal)
    if known is not None:
        return known
    distances = [math.inf] * len(space.corners)
    queue: list[tuple[float, int]] = []
    for index, corner in enumerate(space.corners):
        if _sees(space.area, corner, goal):
            distances[index] = math.dist(corner, goal)
            queue.append((distances[index], index))
    heapq.heapify(queue)
    while queue:
        distance, index = heapq.heappop(queue)
        if distance > distances[index]:
            continue
        for other, length in space.sight[index]:
            if distance + length < distances[other]:
                distances[other] = distance + length
                heapq.heappush(queue, (distances[other], other))
    result = tuple(distances)
    space._distances[goal] = result
    return result


def _corners(area: shapely.Geometry) -> tuple[Vector, ...]:
    """Return the corners of every ring of the free space where a shortest path can bend (the reflex
    ones: the free space turns away from the path there), in ring order."""
    corners: list[Vector] = []
    for part in getattr(area, "geoms", (area,)):
        if part.is_empty or part.geom_type != "Polygon":
            continue
        polygon = orient(part, sign=1.0)  # exterior counter-clockwise, holes clockwise: free space left
        for ring in (polygon.exterior, *polygon.interiors):
            points = [(float(x), float(y)) for x, y in ring.coords[:-1]]
            for k, here in enumerate(points):
                before, after = points[k - 1], points[(k + 1) % len(points)]
                turn = (here[0] - before[0]) * (after[1] - here[1]) - (here[1] - before[1]) * (
                    after[0] - here[0]
                )
                if turn < -1e-12:  # a right turn with the free space on the left: a reflex corner
                    corners.append(here)
    return tuple(corners)


def _sees(area: shapely.Geometry, a: Vector, b: Vector) -> bool:
    if a == b:
        return bool(shapely.contains_xy(area, a[0], a[1]))
    return bool(shapely.covers(area, LineString((a, b))))
