"""The simulated runtime: the motion controller, the scenario loader, the pymunk world and full runs."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import shapely
from shapely import Point

from compiler import maps
from compiler.diagnostics import Diagnostics
from compiler.pipeline import compile_file
from compiler.source import Source
from runtime import motion

ROOT = Path(__file__).resolve().parent.parent
RADIUS = 0.2
DT = 0.1


def _map_of(spec: str) -> maps.Map:
    world = compile_file(ROOT / "specs" / spec).unit.world
    assert world is not None
    return world


def _map_text(text: str) -> maps.Map:
    diagnostics = Diagnostics()
    world = maps.load_map(Source("test.map.yaml", text), diagnostics)
    assert world is not None, diagnostics.items
    return world


def _drive(world: maps.Map, start: motion.Vector, current: str, target: str, limit: float) -> motion.Vector:
    """Integrate the velocity (no simulator) until arrival; check walls and obstacles on the way."""
    walls = shapely.union_all([r.polygon for r in world.regions], grid_size=maps.GRID_SIZE).boundary
    obstacles = shapely.union_all([o.polygon for o in world.obstacles]) if world.obstacles else None
    pose = start
    for _ in range(round(limit / DT)):
        if motion.arrived(world, pose, target):
            return pose
        vx, vy = motion.velocity(world, pose, current, target, 1.0)
        assert math.hypot(vx, vy) <= 1.0 + 1e-9
        pose = (pose[0] + vx * DT, pose[1] + vy * DT)
        here = Point(pose)
        assert walls.distance(here) >= RADIUS - 0.01, f"{current} -> {target}: touches a wall at {pose}"
        assert obstacles is None or obstacles.distance(here) >= RADIUS, f"hits an obstacle at {pose}"
    pytest.fail(f"{current} -> {target} from {start}: not arrived after {limit} s (at {pose})")


# ---------------------------------------------------------------- the motion controller


@pytest.mark.parametrize("spec", ["firefighting.spec", "thesis/example1_search_and_rescue.spec"])
def test_the_controller_reaches_every_neighbour_of_every_region(spec: str) -> None:
    world = _map_of(spec)
    for region in world.regions:
        for neighbour in world.neighbours(region.name):
            there = _drive(world, motion.start_point(region), region.name, neighbour, limit=15)
            # onwards from where it arrived, near the face, as in a run
            for onward in world.neighbours(neighbour):
                _drive(world, there, neighbour, onward, limit=15)


def test_the_exit_face_is_the_longest_shared_segment_with_its_normal_into_the_target() -> None:
    world = _map_of("firefighting.spec")
    face = motion.exit_face(world, "living", "kitchen")
    assert face is not None
    assert {face.start, face.end} == {(6.0, 3.0), (6.0, 7.0)} and face.normal == (1.0, 0.0)
    assert motion.exit_face(world, "porch", "deck") is None  # the yard is between them


def test_staying_is_standing_still_and_arrival_needs_a_margin() -> None:
    world = _map_of("firefighting.spec")
    assert motion.velocity(world, (2.0, 1.5), "porch", "porch", 1.0) == (0.0, 0.0)
    assert motion.arrived(world, (2.0, 1.5), "porch")
    assert not motion.arrived(world, (2.0, 2.99), "living")
    assert not motion.arrived(world, (2.0, 3.01), "living")  # inside, but closer than the margin
    assert motion.arrived(world, (2.0, 3.1), "living")


def test_the_robot_goes_round_an_obstacle_in_its_way() -> None:
    world = _map_text(
        "regions:\n"
        "  - name: hall\n    points: [[0, 0], [8, 0], [8, 4], [0, 4]]\n"
        "  - name: room\n    points: [[8, 1], [11, 1], [11, 3], [8, 3]]\n"
        "obstacles:\n"
        "  - name: crate\n    points: [[4, 1], [5, 1], [5, 3], [4, 3]]\n"
    )
    _drive(world, (1.0, 2.0), "hall", "room", limit=20)
