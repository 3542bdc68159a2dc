"""Arrival settings (runtime/motion.py, the scenario key 'arrival'): where a robot sent to a region
counts as arrived, read from the scenario, and what each setting does to a robot crossing a door."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import pytest
from shapely import Point

from hindsight.backends.solver import Realizable, solve
from hindsight.compiler.diagnostics import CompileError, render_all
from hindsight.compiler.pipeline import compile_file
from hindsight.runtime import motion
from hindsight.runtime.prepare import open_scenario
from hindsight.runtime.run import run
from hindsight.runtime.scenario import load_scenario

ROOT = Path(__file__).resolve().parent.parent
FIREFIGHTING = (ROOT / "specs" / "firefighting.spec").as_posix()
DT = 0.1


def _scenario(tmp_path: Path, line: str) -> Path:
    path = tmp_path / "arrival.scenario.yaml"
    path.write_text(f"spec: {FIREFIGHTING}\nstart: porch\nduration: 10\n{line}", encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("line", "expected"),
    [
        ("", motion.POINT),
        ("arrival: point\n", motion.POINT),
        ("arrival: crossing\n", motion.CROSSING),
        ("arrival: {depth: 0.8}\n", motion.Inside(0.8)),
    ],
)
def test_the_scenario_says_where_a_robot_arrives(tmp_path: Path, line: str, expected: motion.Arrival) -> None:
    assert load_scenario(_scenario(tmp_path, line)).arrival == expected


@pytest.mark.parametrize(
    ("line", "message"),
    [
        ("arrival: centre\n", "'arrival' must be 'point', 'crossing' or '{depth: METRES}'"),
        ("arrival: {depth: -1}\n", "'arrival: {depth: ...}' must be a positive number of metres"),
        ("arrival: {deep: 1}\n", "unknown key 'deep'"),
    ],
)
def test_a_wrong_arrival_is_a_located_schema_error(tmp_path: Path, line: str, message: str) -> None:
    with pytest.raises(CompileError) as raised:
        open_scenario(_scenario(tmp_path, line))
    text = render_all(raised.value.diagnostics)
    assert message in text and "arrival.scenario.yaml:4:" in text and "[scenario-schema]" in text


@pytest.mark.parametrize("arrival", [motion.POINT, motion.Inside(1.0), motion.CROSSING])
def test_each_setting_takes_the_robot_as_far_into_the_kitchen_as_it_says(arrival: motion.Arrival) -> None:
    world = compile_file(ROOT / "specs" / "firefighting.spec").unit.world
    assert world is not None
    kitchen = world.regions[world.index("kitchen")].polygon
    pose = motion.start_point(world.regions[world.index("living")])
    for _ in range(200):
        if motion.arrived(world, pose, "kitchen", arrival):
            break
        vx, vy = motion.velocity(world, pose, "living", "kitchen", 1.0, arrival)
        pose = (pose[0] + vx * DT, pose[1] + vy * DT)
    else:
        pytest.fail(f"not arrived (at {pose})")
    depth = kitchen.exterior.distance(Point(pose))
    match arrival:
        case motion.AtPoint():
            centre = motion.arrival_point(world, "kitchen")
            assert centre == (kitchen.centroid.x, kitchen.centroid.y)
            assert math.dist(pose, centre) <= motion.ARRIVAL_RADIUS
        case motion.Inside(wanted):
            assert wanted <= depth < wanted + 0.11  # one timestep past the depth at most


@pytest.mark.parametrize("line", ["arrival: crossing\n", ""])
def test_the_run_takes_the_scenarios_arrival(tmp_path: Path, line: str) -> None:
    path = tmp_path / "visit.scenario.yaml"
    path.write_text(f"spec: {FIREFIGHTING}\nstart: porch\nduration: 20\n{line}", encoding="utf-8")
    scenario = open_scenario(path)
    result = solve(scenario.spec)
    assert isinstance(result, Realizable) and result.automaton is not None
    trace = run(scenario, result.automaton, scenario.spec)
    states = [e for e in trace.events if e.kind == "state"]
    arrivals = [
        e for before, e in itertools.pairwise(states) if e.detail["region"] != before.detail["region"]
    ]
    assert arrivals
    for event in arrivals:
        region = scenario.world.regions[scenario.world.index(str(event.detail["region"]))].polygon
        depth = region.exterior.distance(Point(event.x, event.y))
        if scenario.arrival == motion.CROSSING:  # just across the door
            assert motion.ARRIVAL_MARGIN <= depth < motion.ARRIVAL_MARGIN + 0.11, event
        else:  # at the region's arrival point
            point = motion.arrival_point(scenario.world, str(event.detail["region"]))
            assert math.dist((event.x, event.y), point) <= motion.ARRIVAL_RADIUS, event
