"""The motion controller: where a holonomic robot steers to go from one region to an adjacent one.

In: a `Map`, the robot's position, the region it is in and the region to reach. Out: a velocity
(vx, vy), and whether the robot has arrived. As LTLMoP's vector controller, the robot leaves through
the longest boundary segment the two regions share (the exit face): it lines up in front of the face,
crosses it through its middle and heads a little into the target. Obstacles of the map are passed by
their corners. Pure functions (geometry is cached by coordinates); no clock, no simulator.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import shapely
from shapely import LineString, Point, Polygon

from compiler import maps

Vector = tuple[float, float]

APPROACH = 0.5  # metres in front of the exit face where the robot lines up before crossing
ENTRY = 0.6  # metres past the face, inside the target, where the robot heads once lined up
ARRIVAL_MARGIN = 0.05  # the robot has arrived when it is this far inside the target's boundary
CLEARANCE = 0.3  # metres kept from the ends of the exit face and from obstacles (robot radius + margin)
SLOWDOWN = 0.1  # metres before the aim point where the speed starts to drop


@dataclass(frozen=True, slots=True)
class Face:
    """The exit face from one region into another: a straight shared segment and its normal."""

    start: Vector
    end: Vector
    normal: Vector  # unit vector pointing into the target region

    @property
    def length(self) -> float:
        return math.dist(self.start, self.end)

    @property
    def midpoint(self) -> Vector:
        return ((self.start[0] + self.end[0]) / 2, (self.start[1] + self.end[1]) / 2)


def start_point(region: maps.Region) -> Vector:
    """Return where a robot starting in a region is placed: its centroid if inside, else a point inside."""
    polygon = region.polygon
    centroid = polygon.centroid
    point = centroid if polygon.contains(centroid) else polygon.representative_point()
    return (float(point.x), float(point.y))


def arrived(world: maps.Map, pose: Vector, target: str) -> bool:
    """Tell whether the robot is inside the target region, at least ARRIVAL_MARGIN from its boundary."""
    return bool(shapely.contains_xy(_inner(_points(world, target)), pose[0], pose[1]))


def velocity(world: maps.Map, pose: Vector, current: str, target: str, speed: float) -> Vector:
    """Return the velocity that takes the robot from `current` towards the adjacent region `target`."""
    if current == target:
        return (0.0, 0.0)
    aim = _aim(world, pose, current, target)
    aim = _around_obstacles(world, pose, aim, current, target)
    dx, dy = aim[0] - pose[0], aim[1] - pose[1]
    distance = math.hypot(dx, dy)
    if distance < 1e-9:
        return (0.0, 0.0)
    scale = speed * min(1.0, distance / SLOWDOWN) / distance
    return (dx * scale, dy * scale)


def exit_face(world: maps.Map, current: str, target: str) -> Face | None:
    """Return the longest straight boundary segment `current` shares with `target`, or None if none."""
    return _face(_points(world, current), _points(world, target))


# ---------------------------------------------------------------- steering


def _aim(world: maps.Map, pose: Vector, current: str, target: str) -> Vector:
    """Return the point to head for: in front of the face, or past it once the way through is clear."""
    face = exit_face(world, current, target)
    if face is None:  # not adjacent (the automaton never asks for it): head for the target itself
        return start_point(world.regions[world.index(target)])
    before, after = _waypoints(_points(world, current), _points(world, target))
    side = _dot(_minus(pose, face.midpoint), face.normal)
    if side >= 0 or _crosses_inside(face, pose, after):
        return after
    return before


def _crosses_inside(face: Face, pose: Vector, aim: Vector) -> bool:
    """Tell whether the straight line from pose to aim crosses the face away from its ends."""
    side_pose = _dot(_minus(pose, face.start), face.normal)
    side_aim = _dot(_minus(aim, face.start), face.normal)
    if side_pose >= 0 or side_aim <= 0:
        return False
    fraction = side_pose / (side_pose - side_aim)
    crossing = (pose[0] + (aim[0] - pose[0]) * fraction, pose[1] + (aim[1] - pose[1]) * fraction)
    along = _dot(_minus(crossing, face.start), _unit(_minus(face.end, face.start)))
    margin = min(CLEARANCE, face.length / 2)
    if not margin <= along <= face.length - margin:
        return False
    # the ends of the face are wall corners: a slanting line must pass them at CLEARANCE too
    nearest = min(_distance_to_segment(face.start, pose, aim), _distance_to_segment(face.end, pose, aim))
    return nearest >= margin


def _around_obstacles(world: maps.Map, pose: Vector, aim: Vector, current: str, target: str) -> Vector:
    """Return aim if the way there is free, else the obstacle corner on the shortest way round."""
    if not world.obstacles:
        return aim
    blocking, corners = _obstacle_geometry(tuple(o.points for o in world.obstacles))
    if not shapely.intersects(LineString((pose, aim)), blocking):
        return aim
    room = _room(_points(world, current), _points(world, target))
    best: tuple[float, Vector] | None = None
    for corner in corners:
        if corner == pose or not shapely.contains_xy(room, corner[0], corner[1]):
            continue
        if shapely.intersects(LineString((pose, corner)), blocking):
            continue
        length = math.dist(pose, corner) + math.dist(corner, aim)
        if best is None or length < best[0]:
            best = (length, corner)
    return aim if best is None else best[1]


# ---------------------------------------------------------------- geometry, cached by coordinates


def _points(world: maps.Map, name: str) -> tuple[maps.Point, ...]:
    return world.regions[world.index(name)].points


@lru_cache(maxsize=1024)
def _inner(points: tuple[maps.Point, ...]) -> shapely.Geometry:
    inner = Polygon(points).buffer(-ARRIVAL_MARGIN, join_style="mitre")
    shapely.prepare(inner)
    return inner


@lru_cache(maxsize=1024)
def _face(current: tuple[maps.Point, ...], target: tuple[maps.Point, ...]) -> Face | None:
    here, there = Polygon(current), Polygon(target)
    near = there.boundary.buffer(maps.TOLERANCE, quad_segs=1)
    shared = shapely.line_merge(shapely.intersection(here.boundary, near, grid_size=maps.GRID_SIZE))
    segments = [seg for line in _lines(shared) for seg in _straight_segments(line)]
    segments = [seg for seg in segments if math.dist(*seg) > maps.MIN_SHARED_LENGTH]
    if not segments:
        return None
    start, end = max(segments, key=lambda seg: (math.dist(*seg), seg))
    direction = _unit(_minus(end, start))
    normal = (-direction[1], direction[0])
    middle = ((start[0] + end[0]) / 2, (start[1] + end[1]) / 2)
    probe = (middle[0] + normal[0] * 1e-3, middle[1] + normal[1] * 1e-3)
    if not there.contains(Point(probe)):
        normal = (-normal[0], -normal[1])
    return Face(start, end, normal)


@lru_cache(maxsize=1024)
def _waypoints(current: tuple[maps.Point, ...], target: tuple[maps.Point, ...]) -> tuple[Vector, Vector]:
    """Return the point in front of the face (in current) and the point past it (inside target)."""
    face = _face(current, target)
    assert face is not None, "waypoints are asked for adjacent regions only"
    before = _inside(Polygon(current).buffer(-CLEARANCE), face.midpoint, face.normal, -APPROACH)
    after = _inside(_inner(target), face.midpoint, face.normal, ENTRY)
    return before, after


def _inside(area: shapely.Geometry, origin: Vector, normal: Vector, distance: float) -> Vector:
    """Return origin + distance * normal, halving the distance until the point lies in the area."""
    for _ in range(8):
        point = (origin[0] + normal[0] * distance, origin[1] + normal[1] * distance)
        if shapely.contains_xy(area, point[0], point[1]):
            return point
        distance /= 2
    return (origin[0] + normal[0] * distance, origin[1] + normal[1] * distance)


@lru_cache(maxsize=64)
def _obstacle_geometry(
    obstacles: tuple[tuple[maps.Point, ...], ...],
) -> tuple[shapely.Geometry, tuple[Vector, ...]]:
    """Return the obstacles grown by a little less than CLEARANCE (to test lines) and the corners to pass."""
    polygons = [Polygon(points) for points in obstacles]
    blocking = shapely.union_all([p.buffer(CLEARANCE * 0.9, join_style="mitre") for p in polygons])
    shapely.prepare(blocking)
    corners: list[Vector] = []
    for polygon in polygons:
        grown = polygon.convex_hull.buffer(CLEARANCE * 1.2, join_style="mitre")
        corners.extend((float(x), float(y)) for x, y in grown.exterior.coords[:-1])
    return blocking, tuple(corners)


@lru_cache(maxsize=1024)
def _room(current: tuple[maps.Point, ...], target: tuple[maps.Point, ...]) -> shapely.Geometry:
    """Return where the robot's centre may go between two regions: their union, CLEARANCE from walls."""
    room = shapely.union(Polygon(current), Polygon(target), grid_size=maps.GRID_SIZE).buffer(-CLEARANCE)
    shapely.prepare(room)
    return room


def _lines(geometry: shapely.Geometry) -> list[LineString]:
    if isinstance(geometry, LineString):
        return [geometry] if not geometry.is_empty else []
    return [part for part in getattr(geometry, "geoms", ()) if isinstance(part, LineString)]


def _straight_segments(line: LineString) -> list[tuple[Vector, Vector]]:
    """Split a polyline at its bends into straight segments (collinear pieces joined)."""
    coords = [(float(x), float(y)) for x, y in line.coords]
    segments: list[tuple[Vector, Vector]] = []
    start = coords[0]
    for previous, here, following in zip(coords, coords[1:], coords[2:], strict=False):
        if abs(_cross(_minus(here, previous), _minus(following, here))) > 1e-9 * max(
            1.0, math.dist(previous, here) * math.dist(here, following)
        ):
            segments.append((start, here))
            start = here
    segments.append((start, coords[-1]))
    return segments


def _distance_to_segment(point: Vector, a: Vector, b: Vector) -> float:
    ab, ap = _minus(b, a), _minus(point, a)
    fraction = max(0.0, min(1.0, _dot(ap, ab) / max(_dot(ab, ab), 1e-18)))
    return math.dist(point, (a[0] + ab[0] * fraction, a[1] + ab[1] * fraction))


def _minus(a: Vector, b: Vector) -> Vector:
    return (a[0] - b[0], a[1] - b[1])


def _dot(a: Vector, b: Vector) -> float:
    return a[0] * b[0] + a[1] * b[1]


def _cross(a: Vector, b: Vector) -> float:
    return a[0] * b[1] - a[1] * b[0]


def _unit(a: Vector) -> Vector:
    length = math.hypot(a[0], a[1])
    return (a[0] / length, a[1] / length)
