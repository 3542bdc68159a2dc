"""Thesis Section 5.4 (Fig. 5.2) in simulation: Listing 3's implicit memories drive the robot.

The restaurant scenario pulses each sensor briefly; the memories the compiler made keep the robot on
its way after the sensor is gone: to the loading dock after a 2 s truck, round the dining rooms after a
3 s customer until the order, to the kitchen after a 1 s order, and the tuxedo on from the dock on.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import pytest

from hindsight.backends.solver import Realizable, solve
from hindsight.runtime import motion
from hindsight.runtime.prepare import open_scenario
from hindsight.runtime.run import Event, Trace, run

ROOT = Path(__file__).resolve().parent.parent
RESTAURANT = ROOT / "specs" / "thesis" / "listing3_restaurant.scenario.yaml"


@pytest.fixture(scope="module", params=["point", "crossing"])
def trace(request: pytest.FixtureRequest) -> Trace:
    """The run as the scenario says (arrival at each room's arrival point), and with LTLMoP's arrival
    on crossing: the narrative holds under both."""
    scenario = open_scenario(RESTAURANT)
    assert scenario.arrival == motion.POINT
    if request.param == "crossing":
        scenario = dataclasses.replace(scenario, arrival=motion.CROSSING)
    result = solve(scenario.compilation.spec)
    assert isinstance(result, Realizable) and result.automaton is not None
    return run(scenario, result.automaton, scenario.compilation.spec)


def states(trace: Trace) -> list[Event]:
    return [event for event in trace.events if event.kind == "state"]


def sensor_times(trace: Trace, sensor: str, value: bool) -> list[float]:
    return [
        e.t
        for e in trace.events
        if e.kind == "sensor" and e.detail["sensor"] == sensor and e.detail["value"] is value
    ]


def first_arrival(trace: Trace, region: str, after: float = 0.0) -> float:
    return next(e.t for e in states(trace) if e.detail["region"] == region and e.t >= after)


def outputs_at(trace: Trace, t: float) -> tuple[str, ...]:
    current: tuple[str, ...] = ()
    for event in states(trace):
        if event.t > t:
            break
        current = tuple(event.detail["outputs"])  # type: ignore[arg-type]
    return current


def test_line_1_the_robot_checks_in_first(trace: Trace) -> None:
    assert trace.end == "duration"
    assert states(trace)[0].detail["region"] == "entrance"
    check_in = first_arrival(trace, "check_in_desk")
    assert "m_check_in_desk" in outputs_at(trace, check_in)
    assert all("m_check_in_desk" in outputs_at(trace, e.t) for e in states(trace) if e.t >= check_in)


def test_line_2_a_truck_seen_for_two_seconds_still_sends_the_robot_to_the_dock(trace: Trace) -> None:
    (on,), (off,) = sensor_times(trace, "truck", True), sensor_times(trace, "truck", False)
    assert off - on == pytest.approx(2.0)
    dock = first_arrival(trace, "loading_dock")
    assert dock > off  # the truck was gone long before: the memory m_truck did it
    assert "m_truck" in outputs_at(trace, off + 0.1)


def test_line_3_the_tuxedo_goes_on_at_the_dock_and_stays_on(trace: Trace) -> None:
    dock = first_arrival(trace, "loading_dock")
    assert all("wear_tux" not in outputs_at(trace, e.t) for e in states(trace) if e.t < dock)
    assert all("wear_tux" in outputs_at(trace, e.t) for e in states(trace) if e.t >= dock)


def test_line_5_a_customer_makes_the_robot_patrol_the_dining_rooms_until_the_order(trace: Trace) -> None:
    customer = sensor_times(trace, "customer", True)[0]
    order = sensor_times(trace, "order", True)[0]
    gone = sensor_times(trace, "customer", False)[0]
    visited = {e.detail["region"] for e in states(trace) if gone < e.t < order}
    assert {"room1", "room2", "room3"} <= visited  # patrolling after the customer left
    assert "m_customer_order" in outputs_at(trace, gone + 0.1)
    assert customer < gone < order


def test_line_6_a_one_second_order_is_taken_to_the_kitchen(trace: Trace) -> None:
    for order in sensor_times(trace, "order", True):
        kitchen = first_arrival(trace, "kitchen", after=order)
        assert kitchen - order > 1.0  # the order sensor was false long before arrival
        assert "m_order_kitchen" not in outputs_at(trace, kitchen)  # reset in the kitchen
        assert "m_order_kitchen" in outputs_at(trace, order + 1.5)


def test_a_robot_sent_to_a_room_goes_into_it() -> None:
    """With the scenario's arrival points, each visit begins at the room's arrival point (the kitchen's
    middle, not its corner by the door), as a viewer of Fig. 5.2 expects."""
    scenario = open_scenario(RESTAURANT)
    result = solve(scenario.compilation.spec)
    assert isinstance(result, Realizable) and result.automaton is not None
    trace = run(scenario, result.automaton, scenario.compilation.spec)
    visits = [
        e
        for e, before in zip(states(trace)[1:], states(trace), strict=False)
        if e.detail["region"] != before.detail["region"]
    ]
    assert {str(e.detail["region"]) for e in visits} >= {"kitchen", "loading_dock", "room1", "room2", "room3"}
    for visit in visits:
        point = motion.arrival_point(scenario.world, str(visit.detail["region"]))
        assert math.dist((visit.x, visit.y), point) <= motion.ARRIVAL_RADIUS, visit
    assert motion.arrival_point(scenario.world, "kitchen") == (11.5, 6.5)
