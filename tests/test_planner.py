"""The motion planner (runtime/planner.py) and the controller on non-convex regions (runtime/motion.py).

An L- and a U-shaped region where the straight line from the robot to where it must go leaves the
region: the planned path bends at the inner corners, and a robot driven by the controller (integrated
here, and in the pymunk world) stays inside, clear of the walls, and arrives where its arrival setting
says.
"""

from __future__ import annotations

import itertools
import math

import pytest
import shapely
from shapely import LineString, Point, Polygon

from hindsight.compiler import map_reader, maps
from hindsight.compiler.diagnostics import Diagnostics
from hindsight.compiler.source import Source
from hindsight.runtime import motion, planner
from hindsight.runtime.world import ROBOT_RADIUS, World

DT = 0.1

# an L-shaped hall (the long arm along y = 0..2, the short one up x = 0..2) with a room at the top of
# the short arm, and a U-shaped gallery with a store at the end of its right arm
L_MAP = (
    "regions:\n"
    "  - name: hall\n    points: [[0, 0], [8, 0], [8, 2], [2, 2], [2, 8], [0, 8]]\n"
    "  - name: room\n    points: [[0, 8], [2, 8], [2, 11], [0, 11]]\n"
    "  - name: dock\n    points: [[8, 0], [11, 0], [11, 2], [8, 2]]\n"
)
U_MAP = (
    "regions:\n"
    "  - name: gallery\n    points: [[0, 0], [9, 0], [9, 7], [7, 7], [7, 2], [2, 2], [2, 7], [0, 7]]\n"
    "  - name: store\n    points: [[7, 7], [9, 7], [9, 9], [7, 9]]\n"
    "  - name: porch\n    points: [[0, 7], [2, 7], [2, 9], [0, 9]]\n"
)


def _map(text: str) -> maps.Map:
    diagnostics = Diagnostics()
    world = map_reader.load_map(Source("test.map.yaml", text), diagnostics)
    assert world is not None, diagnostics.items
    return world


def _polygon(world: maps.Map, name: str) -> Polygon:
    return world.regions[world.index(name)].polygon


def _drive(
    world: maps.Map, start: motion.Vector, current: str, target: str, arrival: motion.Arrival
) -> tuple[motion.Vector, list[motion.Vector]]:
    """Integrate the controller's velocity until arrival; return where and the poses on the way."""
    pose, poses = start, [start]
    for _ in range(400):
        if motion.arrived(world, pose, target, arrival):
            return pose, poses
        vx, vy = motion.velocity(world, pose, current, target, 1.0, arrival)
        assert math.hypot(vx, vy) <= 1.0 + 1e-9
        pose = (pose[0] + vx * DT, pose[1] + vy * DT)
        poses.append(pose)
    pytest.fail(f"{current} -> {target}: not arrived after 40 s (at {pose})")


def _inside_clear(world: maps.Map, poses: list[motion.Vector], *regions: str) -> None:
    """Check that every pose lies in the regions' union, at least the robot's radius from its walls."""
    union = shapely.union_all([_polygon(world, name) for name in regions], grid_size=maps.GRID_SIZE)
    for pose in poses:
        assert union.contains(Point(pose)), f"left {regions} at {pose}"
        assert union.boundary.distance(Point(pose)) >= ROBOT_RADIUS - 1e-6, f"touches a wall at {pose}"


def test_the_straight_line_would_leave_the_l_but_the_path_bends_at_its_inner_corner() -> None:
    world = _map(L_MAP)
    hall = _polygon(world, "hall")
    start, goal = (7.0, 1.0), motion.arrival_point(world, "room")
    assert not hall.union(_polygon(world, "room")).contains(LineString((start, goal)))
    route = motion.route(world, start, "hall", "room", motion.POINT)
    assert route[0] == start and route[-1] == goal
    assert len(route) == 3 and route[1] == pytest.approx((1.7, 1.7))  # round the inner corner, 0.3 m clear
    _, poses = _drive(world, start, "hall", "room", motion.POINT)
    _inside_clear(world, poses, "hall", "room")


@pytest.mark.parametrize("arrival", [motion.POINT, motion.CROSSING, motion.Inside(0.8)])
def test_a_robot_crosses_the_u_to_the_store_without_leaving_it(arrival: motion.Arrival) -> None:
    world = _map(U_MAP)
    start = (1.0, 6.0)  # at the top of the left arm: the store is across the gap of the U
    there, poses = _drive(world, start, "gallery", "store", arrival)
    _inside_clear(world, poses, "gallery", "store")
    store = _polygon(world, "store")
    depth = store.exterior.distance(Point(there))
    match arrival:
        case motion.AtPoint():
            assert math.dist(there, (8.0, 8.0)) <= motion.ARRIVAL_RADIUS  # the store's centroid
        case motion.Inside(wanted):
            assert store.contains(Point(there)) and depth >= wanted
            assert depth < wanted + 0.15  # and no deeper than it has to be: it arrives on the way in
    # the way went down the left arm, along the bottom and up the right one: about 4.6 + 6 + 6.4 m
    assert sum(math.dist(a, b) for a, b in itertools.pairwise(poses)) > 14


def test_in_the_pymunk_world_the_robot_goes_round_the_u_without_touching_a_wall() -> None:
    world_map = _map(U_MAP)
    world = World(world_map, [], (1.0, 6.0))
    for _ in range(400):
        pose = world.pose()
        if motion.arrived(world_map, pose, "store", motion.POINT):
            break
        world.step(motion.velocity(world_map, pose, "gallery", "store", 1.0, motion.POINT), DT)
        # a wall contact would have slid the robot: its centre would be the radius from the wall
        walls = shapely.union_all([r.polygon for r in world_map.regions]).boundary
        assert walls.distance(Point(world.pose())) > ROBOT_RADIUS + 0.05
    else:
        pytest.fail(f"not in the store after 40 s (at {world.pose()})")


def test_the_planner_finds_no_way_into_a_cut_off_part_of_the_free_space() -> None:
    two = shapely.union(Polygon([(0, 0), (2, 0), (2, 2), (0, 2)]), Polygon([(3, 0), (5, 0), (5, 2), (3, 2)]))
    space = planner.build_space(two)
    assert planner.next_point(space, (1.0, 1.0), (4.0, 1.0)) is None
    assert planner.path(space, (1.0, 1.0), (1.5, 1.5)) == ((1.0, 1.0), (1.5, 1.5))


def test_the_planner_passes_an_obstacle_by_its_corners_on_the_shorter_side() -> None:
    room = Polygon([(0, 0), (10, 0), (10, 4), (0, 4)])
    crate = Polygon([(4, 1), (5, 1), (5, 3.5), (4, 3.5)])  # the way under it is the shorter one
    space = planner.build_space(room.difference(crate))
    assert planner.path(space, (1.0, 2.0), (9.0, 2.0)) == ((1.0, 2.0), (4.0, 1.0), (5.0, 1.0), (9.0, 2.0))
    assert planner.path(space, (1.0, 3.0), (9.0, 3.0)) == ((1.0, 3.0), (4.0, 3.5), (5.0, 3.5), (9.0, 3.0))


def test_a_robot_pushed_towards_a_wall_is_brought_back_into_the_free_space() -> None:
    room = Polygon([(0, 0), (4, 0), (4, 4), (0, 4)])
    space = planner.build_space(room.buffer(-0.3, join_style="mitre"), room.buffer(-0.2, join_style="mitre"))
    assert planner.next_point(space, (2.0, 0.25), (2.0, 3.0)) == (2.0, 3.0)  # in the slack: plans on
    assert planner.next_point(space, (2.0, 0.1), (2.0, 3.0)) == pytest.approx(
        (2.0, 0.3), abs=1e-5
    )  # back first


def test_the_arrival_point_keeps_clear_of_an_obstacle_on_the_centroid() -> None:
    world = _map(
        "regions:\n"
        "  - name: hall\n    points: [[0, 0], [4, 0], [4, 4], [0, 4]]\n"
        "  - name: room\n    points: [[4, 0], [8, 0], [8, 4], [4, 4]]\n"
        "obstacles:\n"
        "  - name: table\n    points: [[5.5, 1.5], [6.5, 1.5], [6.5, 2.5], [5.5, 2.5]]\n"
    )
    point = motion.arrival_point(world, "room")
    table = Polygon([(5.5, 1.5), (6.5, 1.5), (6.5, 2.5), (5.5, 2.5)])
    assert table.distance(Point(point)) == pytest.approx(motion.CLEARANCE)
    _, poses = _drive(world, (2.0, 2.0), "hall", "room", motion.POINT)
    assert all(table.distance(Point(p)) >= ROBOT_RADIUS for p in poses)
