"""The simulated runtime: the motion controller, the scenario loader, the pymunk world and full runs."""

from __future__ import annotations

import contextlib
import io
import itertools
import json
import math
from collections.abc import Callable
from pathlib import Path

import pytest
import shapely
from shapely import Point

from hindsight.backends.automaton import Automaton
from hindsight.backends.solver import Realizable, solve
from hindsight.cli import main
from hindsight.compiler import gr1, map_reader, maps
from hindsight.compiler.diagnostics import CompileError, Diagnostics, render_all
from hindsight.compiler.pipeline import compile_file, compile_source
from hindsight.compiler.source import Source, Span
from hindsight.run_progress import RunStatus
from hindsight.runtime import motion
from hindsight.runtime.picture import draw_run
from hindsight.runtime.prepare import open_scenario
from hindsight.runtime.run import Request, Trace, run, trace_to_json
from hindsight.runtime.scenario import Entering, Scenario, load_scenario
from hindsight.runtime.world import World, wall_segments

ROOT = Path(__file__).resolve().parent.parent
RADIUS = 0.2
DT = 0.1


def _map_of(spec: str) -> maps.Map:
    world = compile_file(ROOT / "specs" / spec).unit.world
    assert world is not None
    return world


def _map_text(text: str) -> maps.Map:
    diagnostics = Diagnostics()
    world = map_reader.load_map(Source("test.map.yaml", text), diagnostics)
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


# ---------------------------------------------------------------- the pymunk world


def test_the_walls_keep_the_robot_in_and_a_revealed_region_becomes_known() -> None:
    world_map = _map_of("firefighting.spec")
    yard = maps.Region("yard", ((4.0, 0.0), (6.0, 0.0), (6.0, 3.0), (4.0, 3.0)), Span(0, 1))
    world = World(world_map, [yard], (2.0, 1.5))
    for _ in range(50):  # 5 s against the south wall of the porch
        world.step((0.0, -1.0), DT)
    x, y = world.pose()
    assert x == pytest.approx(2.0) and y == pytest.approx(RADIUS, abs=2e-3)
    for _ in range(30):  # east along the wall into the hidden yard: part of the world, not of the map
        world.step((1.0, 0.0), DT)
    assert world.pose()[0] == pytest.approx(5.0, abs=0.02) and world.region_at(world.pose()) is None
    world.reveal("yard")
    assert world.region_at(world.pose()) == "yard" and "yard" in world.known.names
    for _ in range(100):  # on through the deck to its east wall
        world.step((1.0, 0.0), DT)
    assert world.pose()[0] == pytest.approx(10.0 - RADIUS, abs=2e-3)


def test_neighbours_whose_edges_differ_by_rounding_have_no_wall_between_them() -> None:
    world_map = _map_text(
        "regions:\n"
        "  - name: a\n    points: [[0, 0], [2, 0], [2, 2], [0, 2]]\n"
        "  - name: b\n    points: [[2.00000003, 0], [4, 0], [4, 2], [2.00000003, 2]]\n"
    )
    assert world_map.neighbours("a") == ("b",)
    assert len(wall_segments(world_map, ())) == 4
    world = World(world_map, [], (1.0, 1.0))
    for _ in range(40):
        world.step((1.0, 0.0), DT)
    assert world.pose()[0] == pytest.approx(4.0 - RADIUS, abs=2e-3) and world.region_at(world.pose()) == "b"


# ---------------------------------------------------------------- scenario files

FIREFIGHTING = (ROOT / "specs" / "firefighting.spec").as_posix()


def _scenario_errors(tmp_path: Path, text: str) -> str:
    path = tmp_path / "bad.scenario.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(CompileError) as raised:
        open_scenario(path)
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
            "an event needs exactly one of 'at', 'on_entering', 'on_leaving', 'on_arriving'"
            " (it has 'at', 'on_entering')",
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
        scenario = open_scenario(path)
        assert scenario.start == "porch" and scenario.dt == 0.1 and dict(scenario.sensors)["fire"] is False
        return
    assert expected in _scenario_errors(tmp_path, f"spec: {FIREFIGHTING}\n{body}")


def test_a_missing_spec_is_reported_at_its_path(tmp_path: Path) -> None:
    text = _scenario_errors(tmp_path, "spec: nowhere.spec\nstart: porch\nduration: 10\n")
    assert text.startswith("bad.scenario.yaml:1:7: error: cannot read spec 'nowhere.spec' [spec-not-found]")


def test_loading_a_scenario_reads_its_data_and_compiles_nothing(tmp_path: Path) -> None:
    """The file's values come back as written; the spec is neither read nor compiled until prepared."""
    path = tmp_path / "data.scenario.yaml"
    path.write_text(
        "spec: nowhere.spec\nstart: kitchn\nduration: 10\nsensors: {smoke: true}\n"
        "events:\n  - {sensor: fire, value: true, on_entering: yard}\n",
        encoding="utf-8",
    )
    data = load_scenario(path)
    assert (data.spec.text, data.spec_path, data.start and data.start.text) == (
        "nowhere.spec",
        tmp_path / "nowhere.spec",
        "kitchn",
    )
    assert [(name.text, value) for name, value in data.sensors] == [("smoke", True)]
    (event,) = data.events
    assert (event.sensor.text, event.trigger) == ("fire", Entering("yard"))
    assert data.numbers is not None and data.numbers["duration"] == 10
    with pytest.raises(CompileError) as raised:
        open_scenario(path)
    assert [d.code for d in raised.value.diagnostics] == ["spec-not-found"]


def test_a_scripted_new_region_sensor_is_refused(tmp_path: Path) -> None:
    example1 = (ROOT / "specs/thesis/example1_search_and_rescue.spec").as_posix()
    text = _scenario_errors(
        tmp_path,
        f"spec: {example1}\nstart: r0\nduration: 10\n"
        "events:\n  - {sensor: safe_new_region, value: true, at: 1}\n"
        "hidden:\n  - {name: safe1, points: [[-2, 5], [0, 5], [0, 8], [-2, 8]], sensor: safe_new_region}\n",
    )
    assert "sensor 'safe_new_region' reports hidden region 'safe1' and cannot be scripted" in text


# ---------------------------------------------------------------- full runs


@pytest.fixture(scope="module")
def firefighting_run() -> tuple[Scenario, Automaton, Trace]:
    scenario = open_scenario(ROOT / "specs" / "firefighting.scenario.yaml")
    result = solve(scenario.spec)
    assert isinstance(result, Realizable) and result.automaton is not None
    return scenario, result.automaton, run(scenario, result.automaton, scenario.spec)


def test_the_firefighting_run_stays_inside_the_house(
    firefighting_run: tuple[Scenario, Automaton, Trace],
) -> None:
    scenario, _, trace = firefighting_run
    assert trace.end == "duration" and trace.ticks == round(scenario.duration / scenario.dt)
    house = shapely.union_all([r.polygon for r in scenario.world.regions], grid_size=maps.GRID_SIZE)
    fireplace = scenario.world.obstacles[0].polygon
    for t, x, y in trace.poses:
        assert house.contains(Point(x, y)), f"outside the known regions at t={t}: ({x}, {y})"
        assert house.boundary.distance(Point(x, y)) >= RADIUS - 0.01, f"in a wall at t={t}"
        assert fireplace.distance(Point(x, y)) >= RADIUS - 0.01, f"in the fireplace at t={t}"


def test_every_state_change_is_a_successor_and_every_move_an_edge_of_the_map(
    firefighting_run: tuple[Scenario, Automaton, Trace],
) -> None:
    scenario, automaton, trace = firefighting_run
    states = [event for event in trace.events if event.kind == "state"]
    assert len(states) > 20
    regions = {str(event.detail["region"]) for event in states}
    assert {"porch", "living", "kitchen", "deck"} <= regions
    for before, after in itertools.pairwise(states):
        previous, following = int(before.detail["state"]), int(after.detail["state"])
        assert following in automaton.states[previous].successors, (before, after)
        here, there = str(before.detail["region"]), str(after.detail["region"])
        assert there == here or there in scenario.world.neighbours(here), (before, after)
        # the robot is where its state says when the state begins (the region it arrived in)
        assert there == here or motion.arrived(scenario.world, (after.x, after.y), there)


def test_the_robot_reacts_to_the_scripted_sensors(
    firefighting_run: tuple[Scenario, Automaton, Trace],
) -> None:
    _, _, trace = firefighting_run
    sensed = [
        (e.detail["sensor"], e.detail["value"], e.detail["cause"]) for e in trace.events if e.kind == "sensor"
    ]
    assert ("fire", True, "at 20 s") in sensed and ("person", True, "entering kitchen") in sensed
    outputs = [set(e.detail["outputs"]) for e in trace.events if e.kind == "state"]  # type: ignore[arg-type]
    assert any("extinguish" in o for o in outputs) and any("radio" in o for o in outputs)


def test_runs_are_deterministic_and_drawn(
    firefighting_run: tuple[Scenario, Automaton, Trace], tmp_path: Path
) -> None:
    scenario, automaton, trace = firefighting_run
    again = run(scenario, automaton, scenario.spec)
    text = trace_to_json(again)
    assert text == trace_to_json(trace)
    data = json.loads(text)
    assert data["format"] == "hindsight-trace" and len(data["poses"]) == len(trace.poses)
    picture = tmp_path / "run.png"
    draw_run(scenario.world, scenario.hidden, trace, picture)
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and picture.stat().st_size > 20_000


def test_a_broken_assumption_is_logged_once_and_the_run_goes_on(tmp_path: Path) -> None:
    path = tmp_path / "broken.scenario.yaml"
    path.write_text(
        f"spec: {FIREFIGHTING}\nstart: porch\nduration: 12\n"
        "events:\n"  # fire and a hazardous item together break an assumption
        "  - {sensor: fire, value: true, at: 3, for: 2}\n"
        "  - {sensor: hazardous_item, value: true, at: 3, for: 2}\n",
        encoding="utf-8",
    )
    scenario = open_scenario(path)
    result = solve(scenario.spec)
    assert isinstance(result, Realizable) and result.automaton is not None
    trace = run(scenario, result.automaton, scenario.spec)
    violations = [e for e in trace.events if e.kind == "violation"]
    assert (
        len(violations) == 1
        and violations[0].t == 3.0
        and "assumption" in str(violations[0].detail["reason"])
    )
    assert any(e.kind == "state" and e.t > 5 for e in trace.events) and trace.end == "duration"


# ---------------------------------------------------------------- discoveries and re-synthesis

# Thesis Example 1 without the guide action (whose strategy may guide forever and never move): the
# robot patrols the dangerous rooms and r0; danger1 lies east of the corridor r2 (Section 4.1.2).
SEARCH = """map: {map}
sensors: [dangerous_new_region]
dialect: classic
---
Group Dangerous is {dangerous}
Visit all Dangerous
Visit r0
If you are sensing dangerous_new_region then do re-synthesize and add it into Dangerous
"""
EXAMPLE1_MAP = ROOT / "specs" / "maps" / "example1.map.yaml"
DANGER1 = [[6, 3], [8, 3], [8, 5], [6, 5]]


def _example1(tmp_path: Path) -> Scenario:
    (tmp_path / "search.map.yaml").write_text(EXAMPLE1_MAP.read_text(encoding="utf-8"), encoding="utf-8")
    (tmp_path / "search.spec").write_text(
        SEARCH.format(map="search.map.yaml", dangerous="r2, r3"), encoding="utf-8"
    )
    path = tmp_path / "search.scenario.yaml"
    path.write_text(
        "spec: search.spec\nstart: r0\nduration: 40\nsample: 0.2\n"
        f"hidden:\n  - {{name: danger1, points: {DANGER1}, sensor: dangerous_new_region}}\n",
        encoding="utf-8",
    )
    return open_scenario(path)


def _recompile(tmp_path: Path) -> Callable[[Request], tuple[gr1.Spec, Automaton] | None]:
    """A re-synthesis hook: the spec and map with the region added, starting where the robot is."""

    def hook(request: Request) -> tuple[gr1.Spec, Automaton] | None:
        region = request.discovery.region
        points = [list(p) for p in region.points]
        map_text = (
            EXAMPLE1_MAP.read_text(encoding="utf-8") + f"  - name: {region.name}\n    points: {points}\n"
        )
        (tmp_path / "grown.map.yaml").write_text(map_text, encoding="utf-8")
        spec_text = SEARCH.format(map="grown.map.yaml", dangerous=f"r2, r3, {region.name}")
        spec_text += f"Robot starts in {request.snapshot.region}\n"
        compilation = compile_source(Source(str(tmp_path / "grown.spec"), spec_text))
        result = solve(compilation.spec)
        return (
            (compilation.spec, result.automaton)
            if isinstance(result, Realizable) and result.automaton
            else None
        )

    return hook


def test_a_discovery_without_a_hook_stops_the_run(tmp_path: Path) -> None:
    scenario = _example1(tmp_path)
    result = solve(scenario.spec)
    assert isinstance(result, Realizable) and result.automaton is not None
    trace = run(scenario, result.automaton, scenario.spec)
    kinds = [e.kind for e in trace.events]
    assert "discovery" in kinds and kinds[-2:] == ["resynthesis-requested", "end"]
    assert trace.end == "resynthesis requested"
    discovery = next(e for e in trace.events if e.kind == "discovery")
    assert discovery.detail == {"region": "danger1", "sensor": "dangerous_new_region"}


def test_a_discovered_region_is_revealed_and_visited_after_resynthesis(tmp_path: Path) -> None:
    scenario = _example1(tmp_path)
    result = solve(scenario.spec)
    assert isinstance(result, Realizable) and result.automaton is not None
    seen: list[Request] = []
    hook = _recompile(tmp_path)

    def recording(request: Request) -> tuple[gr1.Spec, Automaton] | None:
        seen.append(request)
        return hook(request)

    trace = run(scenario, result.automaton, scenario.spec, resynthesize=recording)
    assert len(seen) == 1 and seen[0].discovery.sensor == "dangerous_new_region"
    assert seen[0].discovery.source is scenario.source  # the hidden region is written in the scenario
    assert seen[0].snapshot.sensors["dangerous_new_region"] is False and seen[0].snapshot.region == "r2"
    kinds = [e.kind for e in trace.events]
    assert kinds.count("resynthesis") == 1 and trace.end == "duration"
    after = kinds.index("resynthesis")
    visited = [e.detail["region"] for e in trace.events[after:] if e.kind == "state"]
    assert "danger1" in visited, visited
    assert "danger1" in trace.known.names
    picture = tmp_path / "example1.png"
    draw_run(scenario.world, scenario.hidden, trace, picture)
    assert picture.stat().st_size > 20_000


def test_a_coarse_timestep_is_a_warning(tmp_path: Path) -> None:
    path = tmp_path / "fast.scenario.yaml"
    path.write_text(f"spec: {FIREFIGHTING}\nstart: porch\nduration: 10\nspeed: 5\n", encoding="utf-8")
    warnings = [d for d in open_scenario(path).diagnostics if d.code == "coarse-step"]
    assert len(warnings) == 1 and warnings[0].message == "the robot moves 0.5 m in one timestep"


def test_scripted_events_hold_and_the_latest_event_of_a_sensor_decides(tmp_path: Path) -> None:
    path = tmp_path / "holds.scenario.yaml"
    path.write_text(
        f"spec: {FIREFIGHTING}\nstart: porch\nduration: 8\n"
        "events:\n"
        "  - {sensor: fire, value: true, at: 5, for: 2}\n"  # would end at 7, but ...
        "  - {sensor: fire, value: true, at: 6}\n"  # ... this one keeps it on
        "  - {sensor: person, value: true, on_leaving: porch, for: 1.5}\n",
        encoding="utf-8",
    )
    scenario = open_scenario(path)
    result = solve(scenario.spec)
    assert isinstance(result, Realizable) and result.automaton is not None
    trace = run(scenario, result.automaton, scenario.spec)
    changes = [
        (e.t, e.detail["sensor"], e.detail["value"], e.detail["cause"])
        for e in trace.events
        if e.kind == "sensor"
    ]
    fire = [change for change in changes if change[1] == "fire"]
    assert fire == [(5.0, "fire", True, "at 5 s")]
    person = [change for change in changes if change[1] == "person"]
    assert [c[2:] for c in person] == [(True, "leaving porch"), (False, "end of hold")]
    assert person[1][0] == pytest.approx(person[0][0] + 1.5)


def test_a_start_the_automaton_does_not_allow_ends_the_run_at_once(tmp_path: Path) -> None:
    path = tmp_path / "deck.scenario.yaml"  # the spec says "Robot starts in porch"
    path.write_text(f"spec: {FIREFIGHTING}\nstart: deck\nduration: 5\n", encoding="utf-8")
    scenario = open_scenario(path)
    result = solve(scenario.spec)
    assert isinstance(result, Realizable) and result.automaton is not None
    trace = run(scenario, result.automaton, scenario.spec)
    assert [e.kind for e in trace.events] == ["no-initial-state", "end"] and trace.end == "no initial state"
    assert trace.ticks == 0 and trace.poses == ((0.0, 8.0, 1.5),)


# ---------------------------------------------------------------- limits, classes, doors

CORRIDOR = """regions:
  - name: r0
    points: [[0, 0], [4, 0], [4, 2], [0, 2]]
  - name: r1
    points: [[4, 0], [8, 0], [8, 2], [4, 2]]
  - name: r2
    points: [[0, 2], [2, 2], [2, 4], [0, 4]]
"""
DEAD_END = """map: corridor.map.yaml
sensors: [newRoom]
dialect: classic
---
Group Targets is r1
Robot starts in r0
Always not r2
If you are sensing newRoom then do re-synthesize and add to Targets
If you are sensing newRoom then stay
If you are not sensing newRoom then do not re-synthesize
If you are not sensing newRoom and you are not activating re-synthesize then visit all Targets
"""


def test_a_duration_beyond_the_maximum_is_a_located_error(tmp_path: Path) -> None:
    text = _scenario_errors(tmp_path, f"spec: {FIREFIGHTING}\nstart: porch\nduration: 1e9\n")
    assert (
        "bad.scenario.yaml:3:11: error: 'duration' must be a positive number of seconds, at most 86400"
        in text
    )
    text = _scenario_errors(tmp_path, f"spec: {FIREFIGHTING}\nstart: porch\nduration: 86400\ndt: 0.01\n")
    assert "'duration' / 'dt' is 8.64e+06 timesteps, more than 1,000,000" in text


def test_a_hidden_region_without_a_sensor_needs_size_classes_that_fit_it(tmp_path: Path) -> None:
    example1 = (ROOT / "specs/thesis/example1_search_and_rescue.spec").as_posix()
    room = "hidden:\n  - {name: safe1, points: [[-2, 5], [0, 5], [0, 8], [-2, 8]], seen_from: [r0]}\n"
    text = _scenario_errors(tmp_path, f"spec: {example1}\nstart: r0\nduration: 10\n{room}")
    assert "hidden region 'safe1' has no 'sensor' and the scenario no 'size_classes'" in text
    small = "size_classes:\n  - {sensor: safe_new_region, up_to: 5}\n"
    text = _scenario_errors(tmp_path, f"spec: {example1}\nstart: r0\nduration: 10\n{small}{room}")
    assert (
        "hidden region 'safe1' (6 m²) is larger than every size class (the largest goes up to 5 m²)" in text
    )
    backwards = "size_classes:\n  - {sensor: safe_new_region}\n  - {sensor: dangerous_new_region, up_to: 4}\n"
    text = _scenario_errors(tmp_path, f"spec: {example1}\nstart: r0\nduration: 10\n{backwards}{room}")
    assert "the size classes must go from small to large" in text


def test_an_unrealizable_resynthesis_stops_the_run_with_the_full_explanation(tmp_path: Path) -> None:
    """The new room lies beyond r2, which the robot must avoid: the trace and summary say why in full."""
    (tmp_path / "corridor.map.yaml").write_text(CORRIDOR, encoding="utf-8")
    (tmp_path / "mission.spec").write_text(DEAD_END, encoding="utf-8")
    path = tmp_path / "attic.scenario.yaml"
    path.write_text(
        "spec: mission.spec\nstart: r0\nduration: 20\nhidden:\n"
        "  - {name: attic, points: [[0, 4], [2, 4], [2, 6], [0, 6]], sensor: newRoom, seen_from: [r0]}\n",
        encoding="utf-8",
    )
    stdout = io.StringIO()
    with contextlib.redirect_stdout(stdout):
        assert main(["run", str(path), "-o", str(tmp_path / "out"), "--no-picture"]) == 1
    trace = json.loads((tmp_path / "out" / "attic.trace.json").read_text(encoding="utf-8"))
    (failed,) = [e for e in trace["events"] if e["kind"] == "resynthesis-failed"]
    assert failed["detail"]["reason"].startswith("unrealizable")
    explanation = failed["detail"]["explanation"]
    assert "core: these sentences cannot all be met" in explanation
    assert "mission.spec:7: Always not r2" in explanation
    assert "how the environment wins:" in explanation
    summary = stdout.getvalue()
    assert "found attic (newRoom): re-synthesis failed: unrealizable" in summary
    assert "    core: these sentences cannot all be met" in summary
    assert trace["end"] == "resynthesis failed"


def test_a_door_keeps_its_room_walled_off_and_unseen_until_it_opens(tmp_path: Path) -> None:
    world = maps.Map(
        Source("m", ""),
        (maps.Region("a", ((0, 0), (2, 0), (2, 2), (0, 2)), Span(0, 0)),),
        (),
        ((),),
    )
    room = maps.Region("b", ((2, 0), (4, 0), (4, 2), (2, 2)), Span(0, 0))
    closed = World(world, [room], (1.0, 1.0), closed=["b"])
    for _ in range(40):
        closed.step((1.0, 0.0), 0.1)
    assert closed.pose()[0] <= 2.0 - 0.2 + 1e-3  # against the door
    closed.open_door("b")
    for _ in range(10):
        closed.step((1.0, 0.0), 0.1)
    assert closed.pose()[0] > 2.5  # through it


def test_a_long_run_draws_a_progress_bar_and_takes_it_away() -> None:
    stream = io.StringIO()
    status = RunStatus(stream, delay=0.0, name="x")
    for t in (0.0, 30.0, 60.0):
        status(t, 120.0)
    assert status.bar is not None and status.bar.n == pytest.approx(60.0)
    status.close()
    assert "hindsight run x" in stream.getvalue() and status.bar is None
    quiet = io.StringIO()
    late = RunStatus(quiet, delay=3600.0)
    late(10.0, 120.0)
    late.close()
    assert quiet.getvalue() == ""  # a short run prints nothing


def test_a_written_sensor_wins_over_the_size_classes(tmp_path: Path) -> None:
    example1 = (ROOT / "specs/thesis/example1_search_and_rescue.spec").as_posix()
    path = tmp_path / "labelled.scenario.yaml"
    path.write_text(
        f"spec: {example1}\nstart: r0\nduration: 10\n"
        "size_classes:\n  - {sensor: safe_new_region, up_to: 100}\n  - {sensor: dangerous_new_region}\n"
        "hidden:\n"
        "  - {name: safe1, points: [[-2, 5], [0, 5], [0, 8], [-2, 8]], seen_from: [r0]}\n"
        "  - {name: danger1, points: [[6, 3], [8, 3], [8, 5], [6, 5]], sensor: dangerous_new_region}\n",
        encoding="utf-8",
    )
    safe, danger = open_scenario(path).hidden
    assert (safe.sensor, safe.area) == ("safe_new_region", 6.0)  # classified: 6 m² is up to 100
    assert (danger.sensor, danger.area) == ("dangerous_new_region", None)  # as written


def test_once_and_after_belong_to_events_on_the_robots_moves(tmp_path: Path) -> None:
    text = _scenario_errors(
        tmp_path,
        f"spec: {FIREFIGHTING}\nstart: porch\nduration: 10\n"
        "events:\n  - {sensor: fire, value: true, at: 3, once: true}\n",
    )
    assert "'once' is for events on the robot's moves, not 'at'" in text
