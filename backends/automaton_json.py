"""Write and read strategy automata as JSON: Hindsight's versioned format and slugs' `--jsonOutput` layout.

In: an `Automaton` (and optionally the `gr1.Spec` it came from, for the region encoding and the goals'
sentences). Out: deterministic text, one state per line. `read_automaton_json` and `read_slugs_json` give
the `Automaton` back. The format is documented in docs/automaton.md.
"""

from __future__ import annotations

import json
import re
from collections.abc import Sequence
from typing import Any

from backends.automaton import Automaton, State
from backends.explain import GENERATOR
from compiler import gr1, maps

FORMAT = "hindsight-automaton"
VERSION = 1


class AutomatonFormatError(ValueError):
    """The text is not an automaton in the expected layout."""


def emit_automaton_json(automaton: Automaton, spec: gr1.Spec | None = None) -> str:
    """Return Hindsight's JSON for an automaton; with a spec, add regions and the goals' sentences."""
    regions = spec.regions if spec is not None else None
    header: dict[str, Any] = {
        "format": FORMAT,
        "version": VERSION,
        "generator": f"{GENERATOR}: strategy automaton",
        "semantics": automaton.semantics,
        "inputs": list(automaton.inputs),
        "outputs": list(automaton.outputs),
        "regions": _regions(regions),
        "goals": _goals(automaton, spec),
        "initial": list(automaton.initial),
    }
    if spec is not None and (spec.groups or spec.resynthesis):
        # for the runtime (thesis Section 4.1.2): which sensor's new region joins which group
        header["groups"] = {name: list(members) for name, members in spec.groups}
        header["resynthesis"] = [{"sensor": rule.sensor, "group": rule.group} for rule in spec.resynthesis]
        header["resynthesize"] = [v.name for v in spec.variables if v.kind == "resynthesize"]
    lines = ["{"]
    for key, value in header.items():
        lines.append(f"  {json.dumps(key)}: {json.dumps(value)},")
    lines.append('  "states": [')
    variables = automaton.variables
    for k, state in enumerate(automaton.states):
        entry: dict[str, Any] = {"id": state.id, "goal": state.goal}
        if regions is not None:
            entry["region"] = maps.decode(regions, dict(zip(variables, state.values, strict=True)))
        entry["values"] = [int(value) for value in state.values]
        entry["successors"] = list(state.successors)
        comma = "," if k + 1 < len(automaton.states) else ""
        lines.append(f"    {json.dumps(entry)}{comma}")
    lines.append("  ]")
    lines.append("}")
    return "\n".join(lines) + "\n"


def _regions(regions: gr1.RegionEncoding | None) -> dict[str, Any] | None:
    if regions is None:
        return None
    return {
        "kind": regions.kind,
        "bits": list(regions.bits),
        "names": list(regions.regions),
        "codes": [[int(bit) for bit in code] for code in regions.codes],
    }


def _goals(automaton: Automaton, spec: gr1.Spec | None) -> list[dict[str, Any]]:
    goals = []
    for j, text in enumerate(automaton.goals):
        goal: dict[str, Any] = {"index": j, "text": text}
        if spec is not None and j < len(spec.sys_liveness):
            conjunct = spec.sys_liveness[j]
            sentence = conjunct.provenance.sentence
            goal["sentence"] = sentence
            lines = [s.line for s in spec.sentences if s.index == sentence]
            goal["line"] = lines[0] if lines else None
        goals.append(goal)
    return goals


def read_automaton_json(text: str) -> Automaton:
    """Parse Hindsight's automaton JSON back into an `Automaton`."""
    data = _load(text)
    if data.get("format") != FORMAT:
        raise AutomatonFormatError(f"not a {FORMAT} file (format: {data.get('format')!r})")
    if data.get("version") != VERSION:
        raise AutomatonFormatError(f"unsupported version {data.get('version')!r} (this reader: {VERSION})")
    try:
        inputs = tuple(str(name) for name in data["inputs"])
        outputs = tuple(str(name) for name in data["outputs"])
        states = tuple(
            State(
                id=int(entry["id"]),
                values=tuple(bool(value) for value in entry["values"]),
                goal=int(entry["goal"]),
                successors=tuple(int(s) for s in entry["successors"]),
            )
            for entry in data["states"]
        )
        goals = tuple(str(goal["text"]) for goal in data["goals"])
        initial = tuple(int(s) for s in data["initial"])
        semantics = data["semantics"]
    except (KeyError, TypeError, ValueError) as error:
        raise AutomatonFormatError(f"malformed automaton: {error!r}") from error
    if semantics not in ("robotics", "standard"):
        raise AutomatonFormatError(f"unknown semantics {semantics!r}")
    _check(states, len(inputs) + len(outputs), initial)
    return Automaton(inputs, outputs, goals, initial, states, semantics)


def emit_slugs_json(automaton: Automaton) -> str:
    """Return the automaton in slugs' `--explicitStrategy --jsonOutput` layout."""
    lines = ["{", '  "version": 0,', '  "slugs": "0.0.1",']
    lines.append(f'  "variables": {json.dumps(list(automaton.variables))},')
    lines.append('  "nodes": {')
    for k, state in enumerate(automaton.states):
        node = {"rank": state.goal, "state": [int(v) for v in state.values], "trans": list(state.successors)}
        comma = "," if k + 1 < len(automaton.states) else ""
        lines.append(f"    {json.dumps(str(state.id))}: {json.dumps(node)}{comma}")
    lines.append("  }")
    lines.append("}")
    return "\n".join(lines) + "\n"


def read_slugs_json(text: str, inputs: Sequence[str], initial: Sequence[int] | None = None) -> Automaton:
    """Parse slugs' JSON strategy; `inputs` names the environment variables, which slugs does not mark.

    slugs does not mark initial states either: without `initial`, they are the states no state leads to,
    or state 0 when every state has a predecessor.
    """
    data = _load(text)
    try:
        variables = tuple(str(name) for name in data["variables"])
        nodes = data["nodes"]
        states = tuple(
            State(
                id=int(key),
                values=tuple(bool(value) for value in nodes[key]["state"]),
                goal=int(nodes[key]["rank"]),
                successors=tuple(int(s) for s in nodes[key]["trans"]),
            )
            for key in sorted(nodes, key=int)
        )
    except (KeyError, TypeError, ValueError) as error:
        raise AutomatonFormatError(f"malformed slugs strategy: {error!r}") from error
    unknown = [name for name in inputs if name not in variables]
    if unknown:
        raise AutomatonFormatError(f"inputs not among the variables: {unknown}")
    # slugs lists variables in file order; ours lists inputs first
    order = [variables.index(name) for name in inputs] + [
        k for k, name in enumerate(variables) if name not in inputs
    ]
    states = tuple(State(s.id, tuple(s.values[k] for k in order), s.goal, s.successors) for s in states)
    if initial is None:
        targets = {t for s in states for t in s.successors}
        initial = tuple(s.id for s in states if s.id not in targets) or ((0,) if states else ())
    outputs = tuple(name for name in variables if name not in inputs)
    goals = tuple(f"goal {j}" for j in range(max((s.goal for s in states), default=0) + 1))
    _check(states, len(variables), tuple(initial))
    return Automaton(tuple(inputs), outputs, goals, tuple(initial), states, "standard")


MAX_JSON_NESTING = 50  # arrays and objects inside one another


def _nesting(text: str) -> int:
    """The deepest nesting of brackets outside strings (an upper bound of the JSON's nesting)."""
    if text.count("[") + text.count("{") <= MAX_JSON_NESTING:
        return 0
    depth = deepest = 0
    for match in _BRACKET_OR_STRING.finditer(text):
        token = match.group()
        if token in "[{":
            depth += 1
            deepest = max(deepest, depth)
        elif token in "]}":
            depth -= 1
    return deepest


_BRACKET_OR_STRING = re.compile(r'"(?:[^"\\]|\\.)*"|[\[\]{}]')


def _load(text: str) -> dict[str, Any]:
    depth = _nesting(text)
    if depth > MAX_JSON_NESTING:  # json.loads recurses: measure the nesting first, without recursion
        raise AutomatonFormatError(f"nested more than {MAX_JSON_NESTING} levels deep (an automaton needs 3)")
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        raise AutomatonFormatError(f"not JSON: {error}") from error
    if not isinstance(data, dict):
        raise AutomatonFormatError("not a JSON object")
    return data


def _check(states: tuple[State, ...], width: int, initial: tuple[int, ...]) -> None:
    for k, state in enumerate(states):
        if state.id != k:
            raise AutomatonFormatError(f"state {k} has id {state.id}: ids must be 0, 1, 2, ...")
        if len(state.values) != width:
            raise AutomatonFormatError(f"state {k} has {len(state.values)} values for {width} variables")
        for target in state.successors:
            if not 0 <= target < len(states):
                raise AutomatonFormatError(f"state {k} leads to unknown state {target}")
    for target in initial:
        if not 0 <= target < len(states):
            raise AutomatonFormatError(f"unknown initial state {target}")
