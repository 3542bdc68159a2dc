"""The motion controller: where a holonomic robot steers to go from one region into an adjacent one.

In: a `Map`, the robot's position, the region it is in, the region to reach and where in that region
it counts as arrived (`Arrival`). Out: a velocity (vx, vy), and whether the robot has arrived. The
robot takes the shortest way through the two regions (`runtime.planner`: a visibility graph of the
free space, CLEARANCE from the walls and the map's obstacles), so non-convex regions are crossed
without leaving them. It goes to the target's arrival point (`POINT`, the default of scenarios), to a
depth inside it (`Inside`), or only just across the boundary (`CROSSING`, LTLMoP's "arrived", the
default of these functions). Pure functions (geometry is cached by coordinates); no clock, no
simulator.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import shapely
from shapely import LineString, Point, Polygon
from shapely.ops import nearest_points

from hindsight.compiler import maps
from hindsight.runtime import planner

Vector = tuple[float, float]

ENTRY = 0.6  # metres past the exit face where a robot arriving on crossing heads
ARRIVAL_MARGIN = 0.05  # arrival on crossing: the robot is this far inside the target's boundary
ARRIVAL_RADIUS = 0.1  # arrival at the point: the robot's centre is this close to it
CLEARANCE = 0.3  # metres kept from walls and obstacles (robot radius + margin)
CLEARANCES = (CLEARANCE, 0.2, 0.12)  # tried in turn where a narrow door cuts the free space off
SLACK = 2 / 3  # a robot up to this fraction of the clearance from a wall still plans from where it is
SLOWDOWN = 0.1  # metres before the goal where the speed starts to drop


@dataclass(frozen=True, slots=True)
class AtPoint:
    """Arrived at the region's arrival point (`arrival_point`), within ARRIVAL_RADIUS of it."""


@dataclass(frozen=True, slots=True)
class Inside:
    """Arrived once the robot's centre is `depth` metres inside the region's boundary (less in a
    region too thin for it); the robot heads for a point past the middle of the door."""

    depth: float


Arrival = AtPoint | Inside
POINT = AtPoint()
CROSSING = Inside(ARRIVAL_MARGIN)  # LTLMoP: a visit counts the moment the robot is across the door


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


def arrival_point(world: maps.Map, target: str) -> Vector:
    """Return where a robot sent to a region goes with `POINT`: its start point (the centroid, or a
    point inside), or the nearest point to it CLEARANCE clear of the walls and the obstacles."""
    return _arrival_point(_points(world, target), _obstacles(world))


def arrived(world: maps.Map, pose: Vector, target: str, arrival: Arrival = CROSSING) -> bool:
    """Tell whether the robot has arrived in the target region, in the sense of `arrival`."""
    match arrival:
        case AtPoint():
            return math.dist(pose, arrival_point(world, target)) <= ARRIVAL_RADIUS
        case Inside(depth):
            return bool(shapely.contains_xy(_inner(_points(world, target), depth), pose[0], pose[1]))


def velocity(
    world: maps.Map, pose: Vector, current: str, target: str, speed: float, arrival: Arrival = CROSSING
) -> Vector:
    """Return the velocity that takes the robot from `current` towards the adjacent region `target`."""
    if current == target:
        return (0.0, 0.0)
    aim, goal = _next(world, pose, current, target, arrival)
    dx, dy = aim[0] - pose[0], aim[1] - pose[1]
    distance = math.hypot(dx, dy)
    if distance < 1e-9:
        return (0.0, 0.0)
    slow = min(1.0, distance / SLOWDOWN) if aim == goal else 1.0  # full speed round the corners
    scale = speed * slow / distance
    return (dx * scale, dy * scale)


def route(
    world: maps.Map, pose: Vector, current: str, target: str, arrival: Arrival = CROSSING
) -> tuple[Vector, ...]:
    """Return the way the controller plans from pose into `target`: pose, the corners, the goal."""
    points = [pose]
    for _ in range(64):
        aim, goal = _next(world, points[-1], current, target, arrival)
        points.append(aim)
        if aim == goal:
            break
    return tuple(points)


def exit_face(world: maps.Map, current: str, target: str) -> Face | None:
    """Return the longest straight boundary segment `current` shares with `target`, or None if none."""
    return _face(_points(world, current), _points(world, target))


# ---------------------------------------------------------------- steering


def _next(
    world: maps.Map, pose: Vector, current: str, target: str, arrival: Arrival
) -> tuple[Vector, Vector]:
    """Return the point to head for now and the goal, at the largest clearance that reaches it."""
    here, there, obstacles = _points(world, current), _points(world, target), _obstacles(world)
    fallback: Vector | None = None
    for clearance in CLEARANCES:
        space = _space(here, there, obstacles, clearance)
        goal = _goal(here, there, obstacles, arrival, clearance)
        if space is None or goal is None:
            continue
        fallback = fallback or goal
        aim = planner.next_point(space, pose, goal)
        if aim is not None:
            return aim, goal
    # cut off at every clearance (a door narrower than the robot): head straight for the target
    goal = fallback or _arrival_point(there, obstacles)
    return goal, goal


# ---------------------------------------------------------------- geometry, cached by coordinates


def _points(world: maps.Map, name: str) -> tuple[maps.Point, ...]:
    return world.regions[world.index(name)].points


def _obstacles(world: maps.Map) -> tuple[tuple[maps.Point, ...], ...]:
    return tuple(obstacle.points for obstacle in world.obstacles)


@lru_cache(maxsize=1024)
def _inner(points: tuple[maps.Point, ...], depth: float = ARRIVAL_MARGIN) -> shapely.Geometry:
    """Return the part of a region at least `depth` inside its boundary (halved while it is empty)."""
    polygon = Polygon(points)
    inner = polygon.buffer(-depth, join_style="mitre")
    while inner.is_empty and depth > ARRIVAL_MARGIN / 8:
        depth /= 2
        inner = polygon.buffer(-depth, join_style="mitre")
    shapely.prepare(inner)
    return inner


@lru_cache(maxsize=256)
def _grown(obstacles: tuple[tuple[maps.Point, ...], ...], clearance: float) -> shapely.Geometry:
    """Return the obstacles grown by the clearance (empty without obstacles)."""
    return shapely.union_all([Polygon(points).buffer(clearance, join_style="mitre") for points in obstacles])


@lru_cache(maxsize=1024)
def _space(
    current: tuple[maps.Point, ...],
    target: tuple[maps.Point, ...],
    obstacles: tuple[tuple[maps.Point, ...], ...],
    clearance: float,
) -> planner.Space | None:
    """Return the free space of a move between two regions: their union, clearance from walls and
    obstacles; None when nothing is left."""
    union = shapely.union(Polygon(current), Polygon(target), grid_size=maps.GRID_SIZE)
    area = union.buffer(-clearance, join_style="mitre")
    slack = union.buffer(-clearance * SLACK, join_style="mitre")
    if obstacles:
        area = area.difference(_grown(obstacles, clearance))
        slack = slack.difference(_grown(obstacles, clearance * SLACK))
    if area.is_empty:
        return None
    return planner.build_space(area, slack)


@lru_cache(maxsize=1024)
def _arrival_point(target: tuple[maps.Point, ...], obstacles: tuple[tuple[maps.Point, ...], ...]) -> Vector:
    polygon = Polygon(target)
    centroid = polygon.centroid
    wanted = centroid if polygon.contains(centroid) else polygon.representative_point()
    for clearance in CLEARANCES:
        free = polygon.buffer(-clearance, join_style="mitre")
        if obstacles:
            free = free.difference(_grown(obstacles, clearance))
        if free.is_empty:
            continue
        if free.contains(wanted):
            return (float(wanted.x), float(wanted.y))
        near, _ = nearest_points(free, wanted)
        return (float(near.x), float(near.y))
    return (float(wanted.x), float(wanted.y))


@lru_cache(maxsize=1024)
def _goal(
    current: tuple[maps.Point, ...],
    target: tuple[maps.Point, ...],
    obstacles: tuple[tuple[maps.Point, ...], ...],
    arrival: Arrival,
    clearance: float,
) -> Vector | None:
    """Return the point the robot heads for in the target, inside the free space; None if none is."""
    space = _space(current, target, obstacles, clearance)
    if space is None:
        return None
    match arrival:
        case AtPoint():
            point = _arrival_point(target, obstacles)
            return point if planner.contains(space, point) else None
        case Inside(depth):
            face = _face(current, target)
            if face is None:  # not adjacent (the automaton never asks for it): the arrival point
                point = _arrival_point(target, obstacles)
                return point if planner.contains(space, point) else None
            reach = depth + ENTRY - ARRIVAL_MARGIN
            wanted = Point(
                face.midpoint[0] + face.normal[0] * reach, face.midpoint[1] + face.normal[1] * reach
            )
            # a little deeper than the arrival depth, so that reaching the goal is arriving
            goals = space.area.intersection(_inner(target, depth).buffer(-0.02, join_style="mitre"))
            if goals.is_empty:
                return None
            if goals.contains(wanted):
                return (float(wanted.x), float(wanted.y))
            near, _ = nearest_points(goals, wanted)
            return (float(near.x), float(near.y))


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


def _minus(a: Vector, b: Vector) -> Vector:
    return (a[0] - b[0], a[1] - b[1])


def _cross(a: Vector, b: Vector) -> float:
    return a[0] * b[1] - a[1] * b[0]


def _unit(a: Vector) -> Vector:
    length = math.hypot(a[0], a[1])
    return (a[0] / length, a[1] / length)
