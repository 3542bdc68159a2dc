"""Write and read symbolic strategies: a BDD DAG as JSON (`"format": "hindsight-symbolic-strategy"`).

In: a `SymbolicStrategy` (pure data: the variables, their order, the goal counter's bits, the DAG's
nodes and its named roots), as backends/solver/symbolic_strategy.py builds it. Out: deterministic text,
one node per line; `read_symbolic_json` gives the data back, checking every field, and refuses anything
else with an `AutomatonFormatError`. The layout is documented in docs/automaton.md ("Symbolic strategies").
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

from hindsight.backends.automaton_json import AutomatonFormatError
from hindsight.compiler import gr1

FORMAT = "hindsight-symbolic-strategy"
VERSION = 1
FALSE_NODE, TRUE_NODE = 0, 1  # the terminals' ids; node k of `nodes` has id k + 2
ROOTS = ("init", "invariant", "strategy")


@dataclass(frozen=True, slots=True)
class SymbolicStrategy:
    """A symbolic strategy as data. `variables` lists each input, output and goal bit followed by its next
    copy (`name'`); `order` lists their indices from the DAG's top level down; node k (id k + 2) is
    (variable index, low id, high id): the function `if variable then high else low`."""

    semantics: gr1.Initial
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    goal_bits: tuple[str, ...]  # the goal counter, most significant bit first
    goals: tuple[str, ...]  # each system goal's text
    variables: tuple[str, ...]
    order: tuple[int, ...]
    roots: tuple[tuple[str, int], ...]
    nodes: tuple[tuple[int, int, int], ...]

    def root(self, name: str) -> int:
        return dict(self.roots)[name]


def emit_symbolic_json(strategy: SymbolicStrategy, generator: str = "hindsight") -> str:
    """Return the strategy's JSON text: the header one key per line, then one node per line."""
    header: dict[str, Any] = {
        "format": FORMAT,
        "version": VERSION,
        "generator": f"{generator}: symbolic strategy",
        "semantics": strategy.semantics,
        "inputs": list(strategy.inputs),
        "outputs": list(strategy.outputs),
        "goals": [{"index": j, "text": text} for j, text in enumerate(strategy.goals)],
        "goal_bits": list(strategy.goal_bits),
        "variables": list(strategy.variables),
        "order": list(strategy.order),
        "complemented_edges": False,
        "roots": dict(strategy.roots),
    }
    lines = ["{"]
    for key, value in header.items():
        lines.append(f"  {json.dumps(key)}: {json.dumps(value)},")
    lines.append('  "nodes": [')
    last = len(strategy.nodes) - 1
    for k, (var, low, high) in enumerate(strategy.nodes):
        lines.append(f"    [{var}, {low}, {high}]" + ("," if k < last else ""))
    lines.append("  ]")
    lines.append("}")
    return "\n".join(lines) + "\n"


def read_symbolic_json(text: str) -> SymbolicStrategy:
    """Read a symbolic strategy; raise AutomatonFormatError naming the first thing that is wrong."""
    try:
        data = json.loads(text)
    except (json.JSONDecodeError, RecursionError) as error:
        if isinstance(error, json.JSONDecodeError):
            raise AutomatonFormatError.at(f"not JSON: {error.msg}", text, error.pos) from None
        raise AutomatonFormatError("not JSON: nested too deeply") from None
    if not isinstance(data, dict):
        raise AutomatonFormatError("a symbolic strategy is a JSON object")
    if data.get("format") != FORMAT:
        raise AutomatonFormatError(f"'format' is {data.get('format')!r}, expected {FORMAT!r}")
    if data.get("version") != VERSION:
        raise AutomatonFormatError(f"'version' is {data.get('version')!r}, expected {VERSION}")
    semantics = data.get("semantics")
    if semantics not in ("robotics", "standard"):
        raise AutomatonFormatError(f"'semantics' is {semantics!r}, expected 'robotics' or 'standard'")
    if data.get("complemented_edges") is not False:
        raise AutomatonFormatError("'complemented_edges' must be false (version 1 has none)")
    inputs = _names(data, "inputs")
    outputs = _names(data, "outputs")
    bits = _names(data, "goal_bits")
    variables = _names(data, "variables")
    expected = tuple(v for name in inputs + outputs + bits for v in (name, f"{name}'"))
    if variables != expected:
        raise AutomatonFormatError("'variables' must list each input, output and goal bit, then its next")
    if len(set(variables)) != len(variables):
        raise AutomatonFormatError("'variables' names a variable twice")
    goals = data.get("goals")
    if not isinstance(goals, list) or not goals:
        raise AutomatonFormatError("'goals' must be a non-empty list")
    texts = []
    for j, goal in enumerate(goals):
        if not isinstance(goal, dict) or goal.get("index") != j or not isinstance(goal.get("text"), str):
            raise AutomatonFormatError(f"goal {j} must be {{'index': {j}, 'text': ...}}")
        texts.append(goal["text"])
    if len(texts) > 1 << len(bits):
        raise AutomatonFormatError(f"{len(texts)} goals do not fit in {len(bits)} goal bits")
    order = data.get("order")
    if not isinstance(order, list) or sorted(_whole(v, "order") for v in order) != list(
        range(len(variables))
    ):
        raise AutomatonFormatError("'order' must list every variable's index once")
    nodes = data.get("nodes")
    if not isinstance(nodes, list):
        raise AutomatonFormatError("'nodes' must be a list")
    level = {variable: k for k, variable in enumerate(order)}
    levels: list[int] = [len(variables), len(variables)]  # the terminals lie below every variable
    checked: list[tuple[int, int, int]] = []
    for k, node in enumerate(nodes):
        if not isinstance(node, list) or len(node) != 3:
            raise AutomatonFormatError(f"node {k + 2} must be [variable, low, high]")
        var, low, high = (_whole(v, f"node {k + 2}") for v in node)
        if not 0 <= var < len(variables):
            raise AutomatonFormatError(f"node {k + 2} names variable {var} of {len(variables)}")
        for child in (low, high):
            if not 0 <= child < k + 2:
                raise AutomatonFormatError(f"node {k + 2} has child {child}: children come first")
            if levels[child] <= level[var]:
                raise AutomatonFormatError(f"node {k + 2}: child {child} is not below it in 'order'")
        if low == high:
            raise AutomatonFormatError(f"node {k + 2} has equal children (not reduced)")
        levels.append(level[var])
        checked.append((var, low, high))
    roots = data.get("roots")
    if not isinstance(roots, dict) or sorted(roots) != sorted(ROOTS):
        raise AutomatonFormatError(f"'roots' must name {', '.join(ROOTS)}")
    root_ids = []
    for name in ROOTS:
        value = _whole(roots[name], f"root {name}")
        if not 0 <= value < len(checked) + 2:
            raise AutomatonFormatError(f"root {name} is node {value} of {len(checked) + 2}")
        root_ids.append((name, value))
    return SymbolicStrategy(
        semantics=semantics,
        inputs=inputs,
        outputs=outputs,
        goal_bits=bits,
        goals=tuple(texts),
        variables=variables,
        order=tuple(order),
        roots=tuple(root_ids),
        nodes=tuple(checked),
    )


def is_symbolic_json(text: str) -> bool:
    """Return whether the text's first lines declare this format (so `verify` can tell the two apart)."""
    return f'"format": "{FORMAT}"' in text[:200]


def _names(data: dict[str, Any], key: str) -> tuple[str, ...]:
    value = data.get(key)
    if not isinstance(value, list) or not all(isinstance(name, str) for name in value):
        raise AutomatonFormatError(f"'{key}' must be a list of names")
    return tuple(value)


def _whole(value: object, what: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise AutomatonFormatError(f"{what}: expected a whole number, got {value!r}")
    return value
