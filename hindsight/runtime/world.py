"""The simulated world: a pymunk space with the robot and the walls, behind a pose and a velocity.

In: the known `Map`, the regions beyond it (hidden until revealed), the start point. Out: a world
that takes a velocity command for one fixed timestep and reports the robot's pose and the known
region it is in. The walls are the outer boundary of all regions, known and hidden, and the map's
obstacles, so the robot cannot leave the world; a hidden region behind a closed door stays walled off
until `open_door`. pymunk is deterministic for the same sequence of calls; nothing here reads a clock or
draws a random number.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import pymunk
import shapely
from shapely import LineString, MultiLineString, Polygon

from hindsight.compiler import maps

ROBOT_RADIUS = 0.2  # metres
ROBOT_MASS = 10.0  # kg; the body is driven by its velocity, the mass only matters in contacts
_SEAM = 10 * maps.TOLERANCE  # metres
SUBSTEP = 0.01  # seconds: pymunk moves before it resolves contacts, so small steps keep walls tight


class World:
    """The robot (a holonomic disc driven by velocity) in a pymunk space walled in by the map."""

    def __init__(
        self,
        known: maps.Map,
        hidden: Sequence[maps.Region],
        start: tuple[float, float],
        radius: float = ROBOT_RADIUS,
        closed: Sequence[str] = (),
    ) -> None:
        self._known = known
        self._hidden = {region.name: region for region in hidden}
        self._closed = set(closed)  # hidden regions behind a door that has not opened yet
        self._walls: list[pymunk.Segment] = []
        self._space = pymunk.Space()
        self._space.iterations = 20
        self._space.collision_slop = 0.001  # pymunk's default lets shapes overlap by 0.1
        self._body = pymunk.Body(ROBOT_MASS, float("inf"))  # infinite moment: it never turns
        self._body.position = start
        disc = pymunk.Circle(self._body, radius)
        disc.friction = 0.0  # slide along a wall instead of sticking to it
        disc.elasticity = 0.0
        # Velocity control as in pymunk's top-down examples: a kinematic body moves at the commanded
        # velocity and a pivot joint with no position correction drags the robot along, so contacts
        # with the walls win (setting the robot's velocity directly would push it through them).
        self._control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self._control.position = start
        drag = pymunk.PivotJoint(self._control, self._body, (0, 0), (0, 0))
        drag.max_bias = 0.0
        drag.max_force = ROBOT_MASS * 100.0  # reaches a commanded 1 m/s within one substep
        self._space.add(self._body, disc, self._control, drag)
        self._build_walls()
        self._prepare()

    @property
    def known(self) -> maps.Map:
        """Return the map the robot knows: the original regions and the revealed ones."""
        return self._known

    def pose(self) -> tuple[float, float]:
        """Return the robot's position (x, y) in metres."""
        x, y = self._body.position
        return (float(x), float(y))

    def step(self, velocity: tuple[float, float], dt: float) -> None:
        """Drive the robot with a velocity for one timestep."""
        self._control.velocity = velocity
        substeps = max(1, math.ceil(dt / SUBSTEP - 1e-9))
        for _ in range(substeps):
            self._space.step(dt / substeps)

    def region_at(self, point: tuple[float, float]) -> str | None:
        """Return the first known region (in map order) containing the point, or None outside them."""
        for name, polygon in self._polygons:
            if shapely.intersects_xy(polygon, point[0], point[1]):
                return name
        return None

    def reveal(self, name: str) -> maps.Region:
        """Add a hidden region to the known map and return it."""
        self.open_door(name)
        region = self._hidden.pop(name)
        self._known = maps.add_region(self._known, region)
        self._prepare()
        return region

    def open_door(self, name: str) -> None:
        """Take away the wall between a hidden region and the rest of the world (it becomes reachable)."""
        if name in self._closed:
            self._closed.discard(name)
            self._build_walls()

    def _build_walls(self) -> None:
        if self._walls:
            self._space.remove(*self._walls)
        reachable = [region for name, region in self._hidden.items() if name not in self._closed]
        self._walls = []
        for a, b in wall_segments(self._known, reachable):
            wall = pymunk.Segment(self._space.static_body, a, b, 0.0)
            wall.friction = 0.0
            wall.elasticity = 0.0
            self._walls.append(wall)
        self._space.add(*self._walls)

    def _prepare(self) -> None:
        self._polygons: tuple[tuple[str, shapely.Geometry], ...] = tuple(
            (region.name, _prepared(region.polygon)) for region in self._known.regions
        )


def wall_segments(
    known: maps.Map, hidden: Sequence[maps.Region]
) -> tuple[tuple[tuple[float, float], tuple[float, float]], ...]:
    """Return the straight wall segments: the boundary of all regions' union and the obstacles' edges."""
    # Grown by a hair before the union and shrunk after, so that neighbours whose shared edges differ
    # by rounding (the map loader counts them as touching) leave no sliver, and so no wall, between them.
    grown = [region.polygon.buffer(_SEAM, join_style="mitre") for region in (*known.regions, *hidden)]
    union = shapely.union_all(grown).buffer(-_SEAM, join_style="mitre")
    boundaries = [union.boundary, *(Polygon(o.points).boundary for o in known.obstacles)]
    segments: list[tuple[tuple[float, float], tuple[float, float]]] = []
    for boundary in boundaries:
        lines = boundary.geoms if isinstance(boundary, MultiLineString) else [boundary]
        for line in lines:
            assert isinstance(line, LineString)
            coords = [(float(x), float(y)) for x, y in line.coords]
            segments.extend((a, b) for a, b in itertools.pairwise(coords) if a != b)
    return tuple(segments)


def _prepared(polygon: Polygon) -> Polygon:
    shapely.prepare(polygon)
    return polygon
