"""The simulated runtime: the motion controller, the scenario loader, the pymunk world and full runs."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import shapely
from shapely import Point

from compiler import maps
from compiler.diagnostics import CompileError, Diagnostics, render_all
from compiler.pipeline import compile_file
from compiler.source import Source
from runtime import motion
from runtime.scenario import load_scenario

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


# ---------------------------------------------------------------- scenario files

FIREFIGHTING = (ROOT / "specs" / "firefighting.spec").as_posix()


def _scenario_errors(tmp_path: Path, text: str) -> str:
    path = tmp_path / "bad.scenario.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(CompileError) as raised:
        load_scenario(path)
    return render_all(raised.value.diagnostics).replace(str(tmp_path) + "/", "")


def test_a_misspelt_key_is_reported_with_its_line_carets_and_a_suggestion(tmp_path: Path) -> None:
    text = _scenario_errors(tmp_path, f"spec: {FIREFIGHTING}\nstart: porch\nduraton: 10\n")
    assert text == (
        "bad.scenario.yaml:3:1: error: unknown key 'duraton' in the scenario [scenario-schema]\n"
        "     3 | duraton: 10\n"
        "       | ^^^^^^^\n"
        "  hint: did you mean 'duration'?\n"
        "1 error\n"
    )


@pytest.mark.parametrize(
    ("body", "expected"),
    [
        ("start: kitchn\nduration: 10\n", "unknown region 'kitchn' [unknown-name]"),
        ("start: porch\nduration: 10\n", ""),
        ("start: porch\nduration: -1\n", "'duration' must be a positive number of seconds"),
        ("start: porch\nduration: 10\ndt: fast\n", "'dt' must be a positive number of seconds, at most 1"),
        ("start: porch\nduration: 10\nsensors: {fier: true}\n", "hint: did you mean 'fire'?"),
        (
            "start: porch\nduration: 10\nsensors: {fire: maybe}\n",
            "the initial value of 'fire' must be true or",
        ),
        (
            "start: porch\nduration: 10\nevents:\n"
            "  - {sensor: fire, value: true, at: 3, on_entering: deck}\n",
            "an event needs exactly one of 'at', 'on_entering', 'on_leaving' (it has 'at', 'on_entering')",
        ),
        (
            "start: porch\nduration: 10\nevents:\n  - {sensor: smoke, value: true, at: 3}\n",
            "unknown sensor 'smoke' [unknown-name]",
        ),
        (
            "start: porch\nduration: 10\nevents:\n  - {sensor: fire, value: true, on_leaving: yard}\n",
            "unknown region 'yard' [unknown-name]",
        ),
        (
            "start: porch\nduration: 10\nhidden:\n  - {name: yard, points: [[3, 0], [6, 0], [6, 3], [3, 3]],"
            " sensor: fire}\n",
            "hidden region 'yard' overlaps 'porch' (3.0 m²) [overlapping-regions]",
        ),
        (
            "start: porch\nduration: 10\nhidden:\n"
            "  - {name: deck, points: [[4, 0], [6, 0], [6, 3]], sensor: fire}\n",
            "hidden region 'deck' has the name of a region already there [duplicate-region]",
        ),
        (
            "start: porch\nduration: 10\nhidden:\n  - {name: shed, points: [[20, 0], [21, 0], [21, 1]],"
            " sensor: fire}\n",
            "hidden region 'shed' shares no edge with the map or another hidden region [hidden-unreachable]",
        ),
        ("start: [porch\n", "error: the scenario is not valid YAML"),
    ],
)
def test_scenario_errors_are_diagnostics(tmp_path: Path, body: str, expected: str) -> None:
    if not expected:  # the well-formed variant loads
        path = tmp_path / "good.scenario.yaml"
        path.write_text(f"spec: {FIREFIGHTING}\n{body}", encoding="utf-8")
        scenario = load_scenario(path)
        assert scenario.start == "porch" and scenario.dt == 0.1 and dict(scenario.sensors)["fire"] is False
        return
    assert expected in _scenario_errors(tmp_path, f"spec: {FIREFIGHTING}\n{body}")


def test_a_missing_spec_is_reported_at_its_path(tmp_path: Path) -> None:
    text = _scenario_errors(tmp_path, "spec: nowhere.spec\nstart: porch\nduration: 10\n")
    assert text.startswith("bad.scenario.yaml:1:7: error: cannot read spec 'nowhere.spec' [spec-not-found]")


def test_a_scripted_new_region_sensor_is_refused(tmp_path: Path) -> None:
    example1 = (ROOT / "specs/thesis/example1_search_and_rescue.spec").as_posix()
    text = _scenario_errors(
        tmp_path,
        f"spec: {example1}\nstart: r0\nduration: 10\n"
        "events:\n  - {sensor: safe_new_region, value: true, at: 1}\n"
        "hidden:\n  - {name: safe1, points: [[-2, 5], [0, 5], [0, 8], [-2, 8]], sensor: safe_new_region}\n",
    )
    assert "sensor 'safe_new_region' reports hidden region 'safe1' and cannot be scripted" in text
