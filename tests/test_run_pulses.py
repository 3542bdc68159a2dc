"""Random sensor pulses over the bundled missions: the run answers every pulse its rules call answerable,
and its trace is a run of the automaton (docs/runtime.md, "Latched and level sensors").

Each bundled scenario, without its scripted events and hidden regions, gets runs of a few pulses: one
sensor (not a new-region sensor) true for two ticks to three seconds, at a random time, one pulse at a
time with a gap after each. On the trace, independently of the loop:

- every state entered is a successor of the one before (the first an initial state), and its sensor
  values are the readings it was given: the sensors as they were at that tick, with a latched sensor
  that rose since the last step it read true; a step may take the level reading instead only when no
  successor agrees with the latched one;
- a pulse of a latched sensor is answered: a later step enters a state where it is true;
- a pulse of a level sensor is answered (a step while it is on), unless the rules call it
  unanswerable: it breaks an assumption (no successor agrees), or no step is taken while it is on and
  the successor that reacts to it lies in another region (the robot is between regions).

`make test` runs a slice; `make fuzz` (HINDSIGHT_FUZZ=1) runs 600 pulses and prints the tally.
"""

from __future__ import annotations

import dataclasses
import functools
import random
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import pytest

from hindsight.backends.automaton import Automaton, State
from hindsight.backends.synthesis import Verified, synthesize_verified
from hindsight.runtime.prepare import open_scenario
from hindsight.runtime.run import Trace, run
from hindsight.runtime.scenario import At, Scenario, SensorEvent
from tests.golden_update import REPO, scenario_paths

EPSILON = 1e-6
PULSES_PER_RUN = 5


@dataclass(frozen=True, slots=True)
class Pulse:
    sensor: str
    on: float  # the first tick it reads true
    off: float  # the first tick it reads false again


@functools.cache
def mission(path: str) -> tuple[Scenario, Automaton, tuple[str, ...]]:
    """The scenario without its events and hidden regions, its verified automaton, the sensors to pulse."""
    scenario = open_scenario(REPO / path)
    new_region = {h.sensor for h in scenario.hidden} | {c.sensor for c in scenario.size_classes}
    scenario = dataclasses.replace(scenario, events=(), hidden=())
    result = synthesize_verified(scenario.spec, explain=False)
    assert isinstance(result, Verified) and result.automaton is not None
    initial = dict(scenario.sensors)
    pulsed = tuple(
        v.name
        for v in scenario.spec.variables
        if v.kind == "sensor" and v.name not in new_region and not initial.get(v.name, False)
    )
    return scenario, result.automaton, pulsed


def pulses_for(rng: random.Random, sensors: Sequence[str], dt: float) -> list[Pulse]:
    """A few pulses, one at a time: two ticks to three seconds each, then a gap of 8 to 20 s."""
    pulses, t = [], round(rng.uniform(1.0, 6.0) / dt) * dt
    for _ in range(PULSES_PER_RUN):
        ticks = rng.randint(2, round(3.0 / dt))
        pulse = Pulse(rng.choice(sensors), round(t, 9), round(t + ticks * dt, 9))
        pulses.append(pulse)
        t = pulse.off + round(rng.uniform(8.0, 20.0) / dt) * dt
    return pulses


def with_pulses(scenario: Scenario, pulses: Sequence[Pulse]) -> Scenario:
    events = tuple(SensorEvent(p.sensor, True, At(p.on), hold=round(p.off - p.on, 9)) for p in pulses)
    return dataclasses.replace(scenario, events=events, duration=round(pulses[-1].off + 25.0, 9))


def sensor_values(automaton: Automaton, state: State, sensors: Sequence[str]) -> dict[str, bool]:
    values = automaton.valuation(state)
    return {name: values[name] for name in sensors if name in values}


def agrees(automaton: Automaton, state: State, readings: Mapping[str, bool]) -> bool:
    values = automaton.valuation(state)
    return all(values[name] == value for name, value in readings.items() if name in values)


def region(scenario: Scenario, automaton: Automaton, state: State) -> str | None:
    assert scenario.spec.regions is not None
    return scenario.spec.regions.decode(automaton.valuation(state))


def check_run(
    scenario: Scenario, automaton: Automaton, trace: Trace, pulses: Sequence[Pulse]
) -> Counter[str]:
    """Check the trace against the automaton and the rules; return the pulses' tally."""
    sensors = [v.name for v in scenario.spec.variables if v.kind == "sensor"]
    latched = scenario.latched
    level = {name: False for name in sensors} | dict(scenario.sensors)
    owed = {name for name in latched if level.get(name, False)}
    previous: State | None = None
    steps: list[tuple[float, State, dict[str, bool]]] = []  # (time, state, the level readings then)
    violations: list[float] = []
    for event in trace.events:
        assert event.kind not in ("resynthesis", "stuck", "no-initial-state"), event
        if event.kind == "violation":
            violations.append(event.t)
        elif event.kind == "sensor":
            name, value = str(event.detail["sensor"]), bool(event.detail["value"])
            level[name] = value
            if name in latched and value:
                owed.add(name)
        elif event.kind == "state":
            state = automaton.states[int(event.detail["state"])]  # type: ignore[arg-type]
            given = level | dict.fromkeys(owed, True)
            got = sensor_values(automaton, state, sensors)
            if previous is None:
                assert state.id in automaton.initial, f"{event.t}: not an initial state"
            else:
                assert state.id in previous.successors, f"{event.t}: {state.id} follows {previous.id}"
            if got != {name: given[name] for name in got}:
                # the fallback: no successor reads the latched rise now, so the level reading is given
                assert got == {name: level[name] for name in got}, f"{event.t}: given {given}, took {got}"
                options = [automaton.states[i] for i in previous.successors] if previous else []
                assert not any(agrees(automaton, s, given) for s in options), f"{event.t}: owed rise skipped"
            owed = {name for name in owed if not got.get(name, False)}
            steps.append((event.t, state, dict(level)))
            previous = state
    tally: Counter[str] = Counter()
    for pulse, after in zip(pulses, [*(p.on for p in pulses[1:]), trace.ticks * trace.dt], strict=True):
        tally[classify(scenario, automaton, pulse, after, steps, violations)] += 1
    return tally


def classify(
    scenario: Scenario,
    automaton: Automaton,
    pulse: Pulse,
    until: float,
    steps: Sequence[tuple[float, State, dict[str, bool]]],
    violations: Sequence[float],
) -> str:
    """Return how the rules call the pulse and check it: answered (a latched one before `until`, the
    next pulse's start), or why it is unanswerable."""
    name = pulse.sensor
    if any(pulse.on - EPSILON <= t < pulse.off + 1.0 for t in violations):
        return "unanswerable: breaks an assumption"
    if name in scenario.latched:
        answered = any(
            pulse.on - EPSILON <= t < until - EPSILON and automaton.valuation(s)[name] for t, s, _ in steps
        )
        assert answered, f"latched {pulse} never read"
        return "answered (latched)"
    during = [(t, s) for t, s, _ in steps if pulse.on - EPSILON <= t < pulse.off - EPSILON]
    if during:
        assert all(automaton.valuation(s)[name] for _, s in during), f"{pulse}: a step did not read it"
        return "answered (level)"
    before = [(t, s, readings) for t, s, readings in steps if t < pulse.on - EPSILON]
    assert before, "a pulse starts after the initial state"
    _, current, readings = before[-1]
    readings = {**readings, name: True}
    matching = [automaton.states[i] for i in current.successors]
    matching = [s for s in matching if agrees(automaton, s, readings)]
    moving = [s for s in matching if s.id != current.id] or matching
    if moving and region(scenario, automaton, moving[0]) == region(scenario, automaton, current):
        raise AssertionError(f"{pulse}: its successor in the current region was not taken at once")
    return "unanswerable: between regions"


def pulse_runs(count: int, seed: int) -> Counter[str]:
    """Run `count` pulses (in runs of PULSES_PER_RUN) over the bundled scenarios; return the tally."""
    rng = random.Random(seed)
    tally: Counter[str] = Counter()
    paths = scenario_paths()
    for k in range(max(1, count // PULSES_PER_RUN)):
        scenario, automaton, sensors = mission(paths[k % len(paths)])
        if not sensors:
            continue
        pulses = pulses_for(rng, sensors, scenario.dt)
        pulsed = with_pulses(scenario, pulses)
        trace = run(pulsed, automaton, pulsed.spec)
        tally += check_run(pulsed, automaton, trace, pulses)
    return tally


def test_random_pulses_over_the_bundled_missions() -> None:
    tally = pulse_runs(70, seed=19)
    assert sum(tally.values()) >= 70
    assert tally["answered (latched)"] > 0 and tally["answered (level)"] > 0


@pytest.mark.fuzz
def test_six_hundred_random_pulses(capsys: pytest.CaptureFixture[str]) -> None:
    tally = pulse_runs(600, seed=2026)
    with capsys.disabled():
        print(
            f"\nrandom pulses: {sum(tally.values())}: "
            + ", ".join(f"{k} {v}" for k, v in sorted(tally.items()))
        )
    assert sum(tally.values()) >= 500
