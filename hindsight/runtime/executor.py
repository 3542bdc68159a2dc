"""Execute a strategy automaton one discrete step at a time, as LTLMoP's executor does.

In: an `Automaton` and, at each step, the sensor readings. Out: the automaton state to move to, or an
explanation of why none fits (an environment assumption was violated). Pure functions, no clock and
no randomness: among the successors that match the readings, the first one that leaves the current
state is taken (LTLMoP drops self-loops when another successor fits and keeps its choice stable).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from hindsight.backends.automaton import Automaton, State


@dataclass(frozen=True, slots=True)
class NoMove:
    """No successor matches the readings: the environment broke an assumption."""

    state: int
    readings: tuple[tuple[str, bool], ...]
    reason: str


def _positions(automaton: Automaton, readings: Mapping[str, bool]) -> list[tuple[int, bool]]:
    """Return each reading of a variable of the automaton as (its place in a state's values, value)."""
    index = {name: k for k, name in enumerate(automaton.variables)}
    return [(index[name], value) for name, value in readings.items() if name in index]


def _matches(state: State, positions: list[tuple[int, bool]]) -> bool:
    values = state.values
    return all(values[k] == value for k, value in positions)


def initial_state(automaton: Automaton, readings: Mapping[str, bool]) -> State | NoMove:
    """Return the first initial state that agrees with the readings (sensors, and region bits if known)."""
    unknown = sorted(set(readings) - set(automaton.variables))
    if unknown:
        return NoMove(-1, tuple(sorted(readings.items())), f"unknown propositions: {', '.join(unknown)}")
    positions = _positions(automaton, readings)
    for index in automaton.initial:
        state = automaton.states[index]
        if _matches(state, positions):
            return state
    return NoMove(-1, tuple(sorted(readings.items())), "no initial state agrees with the readings")


def step(automaton: Automaton, current: State, sensors: Mapping[str, bool]) -> State | NoMove:
    """Return the successor to move to for these sensor readings, or why there is none."""
    missing = sorted(set(automaton.inputs) - set(sensors))
    if missing:
        return NoMove(current.id, tuple(sorted(sensors.items())), f"no reading for {', '.join(missing)}")
    positions = _positions(automaton, sensors)
    candidates = [automaton.states[i] for i in current.successors if _matches(automaton.states[i], positions)]
    if not candidates:
        return NoMove(
            current.id,
            tuple(sorted(sensors.items())),
            "no successor agrees with the sensors: an environment assumption was violated",
        )
    moving = [state for state in candidates if state.id != current.id]
    return (moving or candidates)[0]
