"""Thesis Section 4.3.3 (Listing 2) in simulation: the classroom assistant's run, step by step.

The scenario (specs/thesis/listing2_classroom.scenario.yaml) lets the new-region sensor classify each
discovered room by its area (up to 12 m² an office, larger a classroom), opens a door at 66 s and
hands over and takes back the assignment where the thesis says (on arriving in new2 and new4). Each
test checks one step of the story, in order, on the trace of one run with immediate actions (LTLMoP's
fast-slow mode).
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from shapely import Point

from hindsight.backends.automaton import Automaton
from hindsight.backends.synthesis import Verified, synthesize_verified
from hindsight.compiler import gr1
from hindsight.compiler.diagnostics import Diagnostics
from hindsight.compiler.source import Source
from hindsight.runtime.prepare import open_scenario, prepare_scenario
from hindsight.runtime.resynthesizer import Resynthesizer
from hindsight.runtime.run import Event, Refusal, Request, Trace, run
from hindsight.runtime.scenario import Scenario

ROOT = Path(__file__).resolve().parent.parent
CLASSROOM = ROOT / "specs" / "thesis" / "listing2_classroom.scenario.yaml"
CLASSROOMS = ("classroom1", "classroom2", "new1", "new2")


@pytest.fixture(scope="module")
def scenario() -> Scenario:
    return open_scenario(CLASSROOM)


class Recorded(Resynthesizer):
    """The re-synthesizer, keeping the run's requests (the snapshots Algorithm 3 orders the goals by)."""

    def __init__(self, scenario: Scenario) -> None:
        super().__init__(scenario.compilation, scenario.source)
        self.requests: list[Request] = []

    def __call__(self, request: Request) -> tuple[gr1.Spec, Automaton] | Refusal:
        self.requests.append(request)
        return super().__call__(request)


@pytest.fixture(scope="module")
def story(scenario: Scenario) -> tuple[Trace, Recorded]:
    result = synthesize_verified(scenario.spec)
    assert isinstance(result, Verified) and result.automaton is not None
    hook = Recorded(scenario)
    return run(scenario, result.automaton, scenario.spec, resynthesize=hook), hook


@pytest.fixture(scope="module")
def trace(story: tuple[Trace, Recorded]) -> Trace:
    return story[0]


def events(trace: Trace, kind: str) -> list[Event]:
    return [event for event in trace.events if event.kind == kind]


def sensed(trace: Trace, sensor: str, value: bool) -> list[Event]:
    return [e for e in events(trace, "sensor") if e.detail["sensor"] == sensor and e.detail["value"] is value]


def regions_visited(trace: Trace, start: float, end: float) -> list[str]:
    """Return the regions of the state events in [start, end), each change once."""
    visited: list[str] = []
    for event in events(trace, "state"):
        if start <= event.t < end and (not visited or visited[-1] != event.detail["region"]):
            visited.append(str(event.detail["region"]))
    return visited


def inside(trace: Trace, event: Event, region: str) -> bool:
    """Return whether the robot's centre was in the region (known by the end of the run) at the event."""
    polygon = trace.known.regions[trace.known.index(region)].polygon
    return bool(polygon.buffer(1e-6).contains(Point(event.x, event.y)))


def test_the_run_lasts_its_duration_with_four_rooms_found(trace: Trace) -> None:
    assert trace.end == "duration"
    assert [e.detail["region"] for e in events(trace, "resynthesis")] == ["new1", "new2", "new3", "new4"]


def test_step_1_new1_is_found_from_hall1_and_classed_a_classroom_by_its_size(
    trace: Trace, scenario: Scenario
) -> None:
    first = events(trace, "discovery")[0]
    assert first.detail == {"region": "new1", "sensor": "newClassroom", "area": 35.0}
    assert inside(trace, first, "hall1")
    assert all(c.up_to is None or c.up_to < 35.0 for c in scenario.size_classes if c.sensor == "newClassroom")
    resynthesized = events(trace, "resynthesis")[0].t
    assert regions_visited(trace, resynthesized, events(trace, "discovery")[1].t)[1] == "new1"


def test_step_2_from_hall2_new2_a_classroom_then_right_after_new3_an_office(trace: Trace) -> None:
    _, second, third, _ = events(trace, "discovery")
    assert (second.detail["region"], second.detail["sensor"]) == ("new2", "newClassroom")
    assert (third.detail["region"], third.detail["sensor"]) == ("new3", "newOffice")
    assert inside(trace, second, "hall2") and inside(trace, third, "hall2")
    new2_done = events(trace, "resynthesis")[1].t
    assert new2_done <= third.t <= new2_done + 0.5  # reported once new2 has joined the map
    # the sensor reports one room at a time: newOffice rises only after newClassroom fell
    assert sensed(trace, "newOffice", True)[0].t >= sensed(trace, "newClassroom", False)[1].t


def test_step_3_the_assignment_is_handed_over_in_new2(trace: Trace) -> None:
    (given,) = sensed(trace, "assignment", True)
    assert given.detail["cause"] == "arriving in new2" and inside(trace, given, "new2")
    assert given.t > events(trace, "resynthesis")[2].t  # after new3 joined the Offices


def test_step_4_the_offices_new3_and_office1_are_searched_without_handing_over(trace: Trace) -> None:
    given = sensed(trace, "assignment", True)[0].t
    door = events(trace, "door")[0].t
    searched = regions_visited(trace, given, door)
    assert {"new3", "office1"} <= set(searched)
    assert not [e for e in sensed(trace, "assignment", False) if e.t < door]  # no professor there


def test_step_5_a_door_opens_new4_appears_while_carrying_and_the_assignment_goes_there(
    story: tuple[Trace, Recorded], scenario: Scenario
) -> None:
    trace, hook = story
    (door,) = events(trace, "door")
    (behind,) = [h for h in scenario.hidden if h.opens_at is not None]
    assert door.detail == {"region": "new4"} and door.t == pytest.approx(behind.opens_at)
    found = events(trace, "discovery")[3]
    assert (found.detail["region"], found.detail["sensor"]) == ("new4", "newOffice")
    assert found.t == pytest.approx(door.t)
    resynthesized = events(trace, "resynthesis")[3]
    given, taken = sensed(trace, "assignment", True)[0], sensed(trace, "assignment", False)[0]
    assert given.t < resynthesized.t < taken.t  # re-synthesized while carrying
    step = hook.steps[3]
    assert step.compilation is not None
    carrying = [
        c for c in step.compilation.spec.env_init if c.provenance.note == "assignment = true (snapshot)"
    ]
    assert carrying, "the new mission starts with the assignment sensed"
    assert taken.detail["cause"] == "arriving in new4" and inside(trace, taken, "new4")


def test_step_6_after_the_hand_over_it_starts_with_classroom2_which_it_had_not_visited_yet(
    story: tuple[Trace, Recorded],
) -> None:
    trace, hook = story
    taken = sensed(trace, "assignment", False)[0].t
    hazard = sensed(trace, "hazardous", True)[0].t
    assert "classroom2" not in regions_visited(trace, 0.0, taken)  # never visited before the hand-over
    classrooms = [r for r in regions_visited(trace, taken, hazard) if r in CLASSROOMS]
    assert classrooms[0] == "classroom2"  # the first classroom after the hand-over
    # why (Algorithm 3): at new1's re-synthesis office1's goal, passed at the start with no
    # assignment, was never met, so it stays incomplete, ahead of classroom2's
    first, step = hook.requests[0], hook.steps[0]
    assert first.discovery.region.name == "new1" and step.compilation is not None
    passed = [j for j in sorted(first.snapshot.unmet) if j < first.snapshot.goal]
    assert [goal_name(first.spec, j) for j in passed] == ["office1"]  # numbered below, yet not complete
    order = [goal_name(step.compilation.spec, j) for j in range(len(step.compilation.spec.sys_liveness))]
    assert order == ["new1", "office1", "classroom2", "classroom1"]
    # at new4's, carrying, it pursues office1's goal: classroom2's comes after it and was never met
    # (passed only while carrying): incomplete; new2's, met on arriving there, complete
    request, step = hook.requests[3], hook.steps[3]
    assert request.discovery.region.name == "new4" and step.compilation is not None
    before, after = request.spec, step.compilation.spec
    assert goal_name(before, request.snapshot.goal) == "office1"
    assert [goal_name(before, j) for j in sorted(request.snapshot.unmet)] == ["classroom2"]
    order = [goal_name(after, j) for j in range(len(after.sys_liveness))]
    assert order[0] == "new4"
    assert next(name for name in order if name in CLASSROOMS) == "classroom2"
    assert order.index("new2") > order.index("classroom2")  # complete: at the end


def goal_name(spec: gr1.Spec, j: int) -> str:
    """Return the region a goal of Listing 2 visits: the member of `visit all G`, or classroom2."""
    provenance = spec.sys_liveness[j].provenance
    if "=" in provenance.note:  # "all Classrooms = new1"
        return provenance.note.split("=")[1].strip()
    assert provenance.sentence is not None and spec.sentences[provenance.sentence].text.endswith(
        "visit classroom2"
    )
    return "classroom2"


def test_step_7_a_hazard_seen_in_hall2_on_the_way_to_classroom2_raises_the_flag_at_once(
    story: tuple[Trace, Recorded],
) -> None:
    trace, hook = story
    (hazard,) = sensed(trace, "hazardous", True)
    assert hazard.detail["cause"] == "entering hall2" and inside(trace, hazard, "hall2")
    before = [e for e in events(trace, "state") if e.t <= hazard.t and "flag" not in e.detail["outputs"]][-1]
    last = hook.steps[-1].compilation
    assert last is not None
    goal = last.spec.sys_liveness[int(before.detail["goal"])]  # type: ignore[arg-type]
    assert goal.provenance.sentence is not None
    assert last.spec.sentences[goal.provenance.sentence].text.endswith("visit classroom2")
    assert flag_raised(trace) == hazard.t  # in the same step as the hazard
    (cleared,) = sensed(trace, "hazardous", False)
    assert "classroom2" not in regions_visited(trace, hazard.t, cleared.t)
    assert len(regions_visited(trace, hazard.t, cleared.t)) > 2  # it goes on elsewhere


def flag_raised(trace: Trace) -> float:
    """Return when the flag first took effect: on arrival (a state event) or when chosen (actions)."""
    for event in trace.events:
        shown = event.detail.get("outputs", ()) if event.kind == "state" else event.detail.get("actions", ())
        if event.kind in ("state", "actions") and "flag" in shown:  # type: ignore[operator]
            return event.t
    raise AssertionError("the flag never went up")


@pytest.mark.parametrize(("actions", "late"), [("immediate", False), ("on-arrival", True)])
def test_immediate_actions_raise_the_flag_when_the_move_is_chosen_not_on_arrival(
    actions: str, late: bool
) -> None:
    """A hazard while the robot goes from classroom2 to hall2 (131 s): the first successor is in hall2."""
    text = CLASSROOM.read_text(encoding="utf-8")
    text = text.replace("actions: immediate", f"actions: {actions}")
    text = re.sub(
        r"(?m)^  - \{sensor: hazardous.*$", "  - {sensor: hazardous, value: true, at: 131, for: 15}", text
    )
    diagnostics = Diagnostics()
    changed = prepare_scenario(Source(str(CLASSROOM), text), diagnostics)
    assert changed is not None and changed.actions == actions, diagnostics.items
    result = synthesize_verified(changed.spec)
    assert isinstance(result, Verified) and result.automaton is not None
    trace = run(changed, result.automaton, changed.spec, resynthesize=Resynthesizer(changed.compilation))
    (hazard,) = sensed(trace, "hazardous", True)
    delay = flag_raised(trace) - hazard.t
    assert (delay > 1.0) if late else (delay == 0.0)
