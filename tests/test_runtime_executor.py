"""The discrete executor: runs of the firefighting strategy under random admissible sensor readings."""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from hindsight.backends.automaton import Automaton
from hindsight.backends.solver import Realizable, solve
from hindsight.compiler import gr1
from hindsight.compiler.pipeline import compile_file
from hindsight.runtime.executor import NoMove, initial_state, step

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def firefighting() -> tuple[gr1.Spec, Automaton]:
    spec = compile_file(ROOT / "specs" / "firefighting.spec").spec
    result = solve(spec)
    assert isinstance(result, Realizable) and result.automaton is not None
    return spec, result.automaton


def admissible_readings(spec: gr1.Spec, now: dict[str, bool], rng: random.Random) -> dict[str, bool] | None:
    """Pick random next sensor values that the environment safety allows from `now`."""
    options = []
    for bits in range(2 ** len(spec.inputs)):
        readings = {name: bool(bits >> i & 1) for i, name in enumerate(spec.inputs)}
        after = {**now, **readings}
        if all(gr1.evaluate(c.formula, now, after) for c in spec.env_safety):
            options.append(readings)
    return rng.choice(options) if options else None


def test_runs_respect_the_robot_safety(firefighting: tuple[gr1.Spec, Automaton]) -> None:
    spec, automaton = firefighting
    rng = random.Random(7)
    for _ in range(20):
        state = initial_state(automaton, {name: False for name in spec.inputs})
        assert not isinstance(state, NoMove)
        for _ in range(40):
            now = automaton.valuation(state)
            readings = admissible_readings(spec, now, rng)
            assert readings is not None
            following = step(automaton, state, readings)
            assert not isinstance(following, NoMove), following
            after = automaton.valuation(following)
            assert all(after[name] == value for name, value in readings.items())
            assert all(gr1.evaluate(c.formula, now, after) for c in spec.sys_safety)
            state = following


def test_a_broken_assumption_is_reported(firefighting: tuple[gr1.Spec, Automaton]) -> None:
    spec, automaton = firefighting
    state = initial_state(automaton, {name: False for name in spec.inputs})
    assert not isinstance(state, NoMove)
    # fire and hazardous_item together break "Always not (fire and hazardous_item)"
    result = step(automaton, state, {"person": False, "fire": True, "hazardous_item": True})
    assert isinstance(result, NoMove) and "assumption" in result.reason


def test_missing_and_unknown_readings_are_reported(firefighting: tuple[gr1.Spec, Automaton]) -> None:
    spec, automaton = firefighting
    assert isinstance(initial_state(automaton, {"smoke": True}), NoMove)
    state = initial_state(automaton, {name: False for name in spec.inputs})
    assert not isinstance(state, NoMove)
    assert isinstance(step(automaton, state, {"person": False}), NoMove)
