"""The environment's winning strategy for an unrealizable spec, as an explicit automaton, and its files.

In: a `CounterStrategy` (the solver's `backends.solver.counterstrategy` builds one). Out: Hindsight's JSON
(`emit_counter_json`, read back by `read_counter_json`) and slugs' `--counterStrategy` text
(`emit_counter_slugs`), both deterministic, one state per line. The layout and its meaning are documented
in docs/automaton.md ("Counter-strategies"); `backends.verifier.counter` checks one against its spec.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any, Literal

from hindsight.backends.explain import GENERATOR

FORMAT = "hindsight-counter-strategy"
VERSION = 1


@dataclass(frozen=True, slots=True)
class CounterState:
    """A position after the robot's move, or (`deadlock`) an environment move the robot cannot answer.

    From a state that is not a deadlock the environment makes one move (the next inputs, shared by all of
    its successors); the successors are every answer the robot's safety rules allow, or one deadlock
    state when there is none. A deadlock state holds the environment's last inputs (its outputs repeat
    the state before) and has no successors.
    """

    id: int
    values: tuple[bool, ...]  # aligned with CounterStrategy.variables
    rank: tuple[int, int]  # (environment goal pursued, robot goal prevented), 0-based
    successors: tuple[int, ...]
    deadlock: bool = False


@dataclass(frozen=True, slots=True)
class CounterStrategy:
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    env_goals: tuple[str, ...]  # a readable description of each environment goal, in order
    sys_goals: tuple[str, ...]  # the same for each robot goal
    initial: tuple[int, ...]
    states: tuple[CounterState, ...]  # states[i].id == i
    semantics: Literal["robotics", "standard"] = "robotics"

    @property
    def variables(self) -> tuple[str, ...]:
        return self.inputs + self.outputs

    def valuation(self, state: CounterState) -> dict[str, bool]:
        """Return a state's values by variable name."""
        return dict(zip(self.variables, state.values, strict=True))


class CounterFormatError(ValueError):
    """The text is not a counter-strategy in the expected layout."""


def emit_counter_json(strategy: CounterStrategy) -> str:
    """Return Hindsight's JSON for a counter-strategy: a header, then one state per line."""
    header: dict[str, Any] = {
        "format": FORMAT,
        "version": VERSION,
        "generator": f"{GENERATOR}: counter-strategy",
        "semantics": strategy.semantics,
        "inputs": list(strategy.inputs),
        "outputs": list(strategy.outputs),
        "env_goals": [{"index": i, "text": text} for i, text in enumerate(strategy.env_goals)],
        "sys_goals": [{"index": j, "text": text} for j, text in enumerate(strategy.sys_goals)],
        "initial": list(strategy.initial),
    }
    lines = ["{"]
    for key, value in header.items():
        lines.append(f"  {json.dumps(key)}: {json.dumps(value)},")
    lines.append('  "states": [')
    for k, state in enumerate(strategy.states):
        entry = {
            "id": state.id,
            "rank": list(state.rank),
            "deadlock": state.deadlock,
            "values": [int(value) for value in state.values],
            "successors": list(state.successors),
        }
        comma = "," if k + 1 < len(strategy.states) else ""
        lines.append(f"    {json.dumps(entry)}{comma}")
    lines.append("  ]")
    lines.append("}")
    return "\n".join(lines) + "\n"


def emit_counter_slugs(strategy: CounterStrategy) -> str:
    """Return slugs' `--counterStrategy` text: `State N with rank (i,j) -> <name:0, ...>` and successors.

    slugs numbers its initial states first; ours are too when the strategy was built by the solver. A
    deadlock state is a state with no successors, as in slugs.
    """
    lines = []
    for state in strategy.states:
        values = ", ".join(
            f"{name}:{int(value)}" for name, value in zip(strategy.variables, state.values, strict=True)
        )
        i, j = state.rank
        lines.append(f"State {state.id} with rank ({i},{j}) -> <{values}>")
        if state.successors:
            lines.append("\tWith successors : " + ", ".join(str(target) for target in state.successors))
        else:
            lines.append("\tWith no successors.")
    return "\n".join(lines) + "\n"


def read_counter_json(text: str) -> CounterStrategy:
    """Read Hindsight's counter-strategy JSON back; raise CounterFormatError naming what is wrong."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        raise CounterFormatError(f"not JSON: {error}") from error
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise CounterFormatError(f'expected "format": "{FORMAT}"')
    if data.get("version") != VERSION:
        raise CounterFormatError(f"unsupported version {data.get('version')!r} (this reader knows {VERSION})")
    semantics = data.get("semantics")
    if semantics not in ("robotics", "standard"):
        raise CounterFormatError(f"unknown semantics {semantics!r}")
    try:
        inputs = tuple(str(name) for name in data["inputs"])
        outputs = tuple(str(name) for name in data["outputs"])
        env_goals = tuple(str(goal["text"]) for goal in data["env_goals"])
        sys_goals = tuple(str(goal["text"]) for goal in data["sys_goals"])
        initial = tuple(int(k) for k in data["initial"])
        states = tuple(
            CounterState(
                id=int(entry["id"]),
                values=tuple(bool(value) for value in entry["values"]),
                rank=(int(entry["rank"][0]), int(entry["rank"][1])),
                successors=tuple(int(k) for k in entry["successors"]),
                deadlock=bool(entry["deadlock"]),
            )
            for entry in data["states"]
        )
    except (KeyError, TypeError, ValueError, IndexError) as error:
        raise CounterFormatError(f"malformed counter-strategy: {type(error).__name__}: {error}") from error
    width = len(inputs) + len(outputs)
    for position, state in enumerate(states):
        if state.id != position:
            raise CounterFormatError(f"state at position {position} has id {state.id}")
        if len(state.values) != width:
            raise CounterFormatError(f"state {position} has {len(state.values)} values for {width} variables")
        if any(not 0 <= k < len(states) for k in state.successors):
            raise CounterFormatError(f"state {position} has an unknown successor")
    if any(not 0 <= k < len(states) for k in initial):
        raise CounterFormatError("an initial state does not exist")
    return CounterStrategy(inputs, outputs, env_goals, sys_goals, initial, states, semantics)
