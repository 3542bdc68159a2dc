"""A memory's safety requirement holds in the first state too: Table 5.1's [](m -> R), not from step 1."""

from __future__ import annotations

from pathlib import Path

import pytest

from hindsight.backends import solver
from hindsight.compiler import gr1
from hindsight.compiler.pipeline import compile_source
from hindsight.compiler.source import Source

SPECS = Path(__file__).resolve().parent.parent / "specs"
HEADER = "map: maps/restaurant.map.yaml\nsensors: [truck]\nactions: [wear_tux]\n---\n"


def initial_valuations(text: str) -> list[dict[str, bool]]:
    spec = compile_source(Source(str(SPECS / "first_step.spec"), HEADER + text)).spec
    result = solver.solve(spec)
    assert isinstance(result, solver.Realizable) and result.automaton is not None
    automaton = result.automaton
    return [automaton.valuation(automaton.states[k]) for k in automaton.initial]


@pytest.mark.parametrize(
    ("sentence", "memory", "holds"),
    [
        # Type 1: once the truck has been sensed (in the first state too), the tuxedo is on
        ("Once you have sensed truck then do wear_tux from now on", "m_truck", lambda m, tux: not m or tux),
        # *1: and never before
        ("Only once you have sensed truck then do wear_tux from now on", "m_truck", lambda m, tux: m == tux),
    ],
    ids=["type1", "star1"],
)
def test_a_robot_that_starts_sensing_the_event_keeps_the_requirement_from_the_first_state(
    sentence: str, memory: str, holds: object
) -> None:
    # no initial conditions: the environment may start with the truck in sight, and the robot chooses
    initial = initial_valuations(f"{sentence}\nRepeatedly visit kitchen\n")
    assert any(v["truck"] and v[memory] for v in initial)  # the memory is set in the first state
    assert callable(holds)
    assert all(holds(v[memory], v["wear_tux"]) for v in initial), initial


def test_the_requirement_is_an_initial_conjunct_of_the_sentence() -> None:
    text = HEADER + "Once you have sensed truck then do wear_tux from now on\nRepeatedly visit kitchen\n"
    spec = compile_source(Source(str(SPECS / "first_step.spec"), text)).spec
    shown = [gr1.show(c.formula) for c in spec.sys_init if c.provenance.origin == "sentence"]
    assert shown == ["m_truck -> wear_tux"]
