"""Latched sensors: a pulse a memory sentence tracks, seen between two discrete steps, reaches the next
step; a level sensor is read as it is. The cafe (specs/cafe.scenario.yaml): a 1 s delivery sensed while
the robot drives from the door to the counter is answered with a visit to the back door."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from hindsight.backends.automaton import Automaton
from hindsight.backends.synthesis import Verified, synthesize_verified
from hindsight.compiler.diagnostics import CompileError
from hindsight.runtime.prepare import open_scenario
from hindsight.runtime.run import Trace, run
from hindsight.runtime.scenario import Scenario
from hindsight.runtime.sensing import tracked_sensors
from tests.test_run_scenario_checks import cafe

ROOT = Path(__file__).resolve().parent.parent
CAFE = ROOT / "specs" / "cafe.scenario.yaml"
RESTAURANT = ROOT / "specs" / "thesis" / "listing3_restaurant.scenario.yaml"
LITERAL = ROOT / "specs" / "thesis" / "listing4_restaurant.scenario.yaml"


def verified(scenario: Scenario) -> Automaton:
    result = synthesize_verified(scenario.spec, explain=False)
    assert isinstance(result, Verified) and result.automaton is not None, "realizable, automaton verified"
    return result.automaton


def regions_entered(trace: Trace) -> list[str]:
    return [str(e.detail["region"]) for e in trace.events if e.kind == "state"]


def test_the_sensors_a_memory_sentence_sets_on_are_tracked() -> None:
    assert tracked_sensors(open_scenario(CAFE).spec) == {"delivery", "request"}
    # "until you are sensing order" resets a memory; "After each time you have sensed order" sets one
    assert tracked_sensors(open_scenario(RESTAURANT).spec) == {"truck", "customer", "order"}
    assert tracked_sensors(open_scenario(LITERAL).spec) == set()  # explicit memo_* customs, no memory rule


def test_tracked_sensors_latch_by_default_and_others_are_level() -> None:
    assert open_scenario(CAFE).latched == {"delivery", "request"}
    assert open_scenario(LITERAL).latched == set()


def test_a_delivery_pulse_while_driving_is_answered() -> None:
    scenario = open_scenario(CAFE)
    trace = run(scenario, verified(scenario), scenario.spec)
    held = [e for e in trace.events if e.kind == "held"]
    assert [(e.t, e.detail["sensor"]) for e in held] == [(2.0, "delivery")]  # off before the counter
    arrivals = [(e.t, e.detail["region"]) for e in trace.events if e.kind == "state"]
    counter = next(t for t, region in arrivals if region == "counter")
    assert counter > 2.0, "the pulse ended while the robot was on its way"
    assert "back_door" in regions_entered(trace)
    first = next(e for e in trace.events if e.kind == "state" and e.detail["region"] == "counter")
    outputs = first.detail["outputs"]
    assert isinstance(outputs, tuple) and "m_delivery" in outputs, "the step read the delivery"


def test_the_same_pulse_on_a_level_sensor_is_lost() -> None:
    """What no discrete controller without fastslow can answer: a level pulse between two steps."""
    scenario = dataclasses.replace(open_scenario(CAFE), latched=frozenset({"request"}))
    trace = run(scenario, verified(scenario), scenario.spec)
    assert "back_door" not in regions_entered(trace)
    assert not any(e.kind == "held" for e in trace.events)


def test_a_scenario_declares_latched_and_level(tmp_path: Path) -> None:
    scenario = open_scenario(cafe(tmp_path, "level: [delivery]\n"))
    assert scenario.latched == {"request"}
    scenario = open_scenario(cafe(tmp_path, "level: [delivery, request]\n"))
    assert scenario.latched == set()


def test_latching_errors_are_located_and_reported_together(tmp_path: Path) -> None:
    path = cafe(tmp_path, "latched: [delivery, requets]\nlevel: [delivery]\n")
    with pytest.raises(CompileError) as caught:
        open_scenario(path)
    text = path.read_text()
    found = [
        (d.code, d.message, text.count("\n", 0, d.span.start) + 1 if d.span else None)
        for d in caught.value.diagnostics
    ]
    assert found[0][0] == "unknown-name" and "requets" in found[0][1] and found[0][2] == 4
    assert found[1] == ("scenario-schema", "sensor 'delivery' is declared latched and level", 5)
