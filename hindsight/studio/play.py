"""Play mode on a realizable mission: the user sets the sensors, the controller answers.

In: a synthesized automaton (Hindsight's JSON, as a synthesis job returned it), a state number and the
sensor values the user chose. Out: the state the robot moves to, chosen by the runtime's executor
(`runtime.executor`, exactly as `hindsight run` chooses), described by region, goal and true outputs;
or, when no successor agrees with the sensors, the executor's reason, the sentences the chosen sensors
break (`broken_rules`: the environment assumptions, or at the start the initial conditions, that are
false on them, as mopsy names a forbidden move) and the sensor values that are allowed instead.
"""

from __future__ import annotations

import json
from typing import Any

from hindsight.backends.automaton import Automaton, State
from hindsight.backends.automaton_json import AutomatonFormatError, read_automaton_json
from hindsight.backends.verifier.valuations import partial_evaluate
from hindsight.compiler import gr1


class PlayRefused(Exception):
    """A play request that does not fit the controller (unknown state or sensor)."""


def _automaton(data: dict[str, Any]) -> Automaton:
    try:
        return read_automaton_json(json.dumps(data))
    except AutomatonFormatError as error:
        raise PlayRefused(f"the controller cannot be read: {error}") from None


def _checked_sensors(automaton: Automaton, sensors: dict[str, bool]) -> dict[str, bool]:
    unknown = sorted(set(sensors) - set(automaton.inputs))
    if unknown:
        raise PlayRefused(f"unknown sensors: {', '.join(unknown[:5])}")
    return {name: bool(sensors.get(name, False)) for name in automaton.inputs}


def describe(data: dict[str, Any], automaton: Automaton, state: State) -> dict[str, Any]:
    """Return a state as the page shows it: id, region, goal and its text, true sensors and outputs."""
    values = automaton.valuation(state)
    regions = data.get("regions") or {}
    bits = set(regions.get("bits", ()))
    goals = list(automaton.goals)
    return {
        "state": state.id,
        "region": data["states"][state.id].get("region"),
        "goal": state.goal,
        "goal_text": goals[state.goal] if 0 <= state.goal < len(goals) else None,
        "sensors": [n for n in automaton.inputs if values[n]],
        "outputs": [n for n in automaton.outputs if values[n] and n not in bits],
    }


def _allowed(automaton: Automaton, state: State) -> list[list[str]]:
    """Return the sensor readings the environment may give next (one per successor, true sensors)."""
    readings = []
    for successor in state.successors:
        values = automaton.valuation(automaton.states[successor])
        true = [n for n in automaton.inputs if values[n]]
        if true not in readings:
            readings.append(true)
    return readings


def play_start(data: dict[str, Any], sensors: dict[str, bool], region: Any = None) -> dict[str, Any]:
    """Return the initial state for these sensors (and start region, if given)."""
    from hindsight.runtime.executor import NoMove, initial_state

    automaton = _automaton(data)
    readings: dict[str, bool] = _checked_sensors(automaton, sensors)
    if region is not None:
        regions = data.get("regions") or {}
        names = list(regions.get("names", ()))
        if not isinstance(region, str) or region not in names:
            raise PlayRefused("unknown start region")
        code = regions["codes"][names.index(region)]
        readings |= {bit: bool(value) for bit, value in zip(regions["bits"], code, strict=True)}
    chosen = initial_state(automaton, readings)
    if isinstance(chosen, NoMove):
        return {"moved": False, "reason": chosen.reason}
    return {"moved": True, **describe(data, automaton, chosen), "allowed": _allowed(automaton, chosen)}


def play_step(data: dict[str, Any], state: int, sensors: dict[str, bool]) -> dict[str, Any]:
    """Return the controller's answer to the sensors from a state, or why it has none."""
    from hindsight.runtime.executor import NoMove, step

    automaton = _automaton(data)
    if not 0 <= state < len(automaton.states):
        raise PlayRefused("no such state")
    current = automaton.states[state]
    chosen = step(automaton, current, _checked_sensors(automaton, sensors))
    if isinstance(chosen, NoMove):
        return {
            "moved": False,
            "reason": chosen.reason,
            "allowed": _allowed(automaton, current),
            **{k: v for k, v in describe(data, automaton, current).items() if k == "state"},
        }
    return {"moved": True, **describe(data, automaton, chosen), "allowed": _allowed(automaton, chosen)}


def broken_rules(
    spec: gr1.Spec, data: dict[str, Any], state: int | None, sensors: dict[str, bool], region: Any = None
) -> list[dict[str, Any]]:
    """Return the sentences a refused play breaks: from a state, the environment's safety assumptions
    false on the move to these sensors; at the start (`state` None), the initial conditions false on
    them and the start region. Each as `mopsy.rule_words` gives it (line, text, origin)."""
    from hindsight.studio.mopsy import rule_words

    automaton = _automaton(data)
    readings: dict[str, bool] = _checked_sensors(automaton, sensors)
    if state is None:
        regions = data.get("regions") or {}
        names = list(regions.get("names", ()))
        if isinstance(region, str) and region in names:
            code = regions["codes"][names.index(region)]
            readings |= {bit: bool(value) for bit, value in zip(regions["bits"], code, strict=True)}
        rules = (*spec.env_init, *spec.sys_init)
        broken = [c for c in rules if partial_evaluate(c.formula, readings, {}) is False]
    else:
        if not 0 <= state < len(automaton.states):
            raise PlayRefused("no such state")
        now = automaton.valuation(automaton.states[state])
        broken = [c for c in spec.env_safety if partial_evaluate(c.formula, now, readings) is False]
    return [rule_words(spec, c) for c in broken]
