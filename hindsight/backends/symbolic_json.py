"""Write and read symbolic strategies: a BDD DAG as JSON, in two kinds with one layout.

- `"format": "hindsight-symbolic-strategy"` (kind "moves"): roots `init`, `invariant` and `strategy`,
  the moves themselves (backends/solver/symbolic_strategy.py).
- `"format": "hindsight-rank-strategy"` (kind "ranks"): roots `init`, `invariant` (the winning region
  Z) and `x.J.R.I`, the fixpoint's iterate X for goal J, rank R and environment goal I
  (backends/solver/rank_strategy.py); the moves are chosen from them at each step
  (backends/rank_step.py), and no goal counter is stored.

In: a `SymbolicStrategy` (pure data: the variables, their order, the goal counter's bits, the DAG's
nodes and its named roots). Out: deterministic text, one node per line; `read_symbolic_json` gives the
data back, checking every field, and refuses anything else with an `AutomatonFormatError`. The layout
is documented in docs/automaton.md ("Symbolic strategies", "Rank strategies").
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any, Literal

from hindsight.backends.automaton_json import AutomatonFormatError
from hindsight.compiler import gr1

FORMAT = "hindsight-symbolic-strategy"
RANKS_FORMAT = "hindsight-rank-strategy"
VERSION = 1
FALSE_NODE, TRUE_NODE = 0, 1  # the terminals' ids; node k of `nodes` has id k + 2
ROOTS = ("init", "invariant", "strategy")
RANK_ROOTS = ("init", "invariant")  # ... and x.J.R.I for each goal J, its ranks R and each env goal I
Kind = Literal["moves", "ranks"]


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
    kind: Kind = "moves"

    def root(self, name: str) -> int:
        return dict(self.roots)[name]

    def ranks(self) -> tuple[int, ...]:
        """Return, for a rank strategy, each goal's number of ranks (read from the root names)."""
        counts: dict[int, int] = {}
        for name, _ in self.roots:
            if name.startswith("x."):
                j, r, _i = (int(part) for part in name.split(".")[1:])
                counts[j] = max(counts.get(j, 0), r + 1)
        return tuple(counts[j] for j in range(len(counts)))


def rank_root(j: int, r: int, i: int) -> str:
    """Return the name of a rank strategy's root for goal j, rank r and environment goal i."""
    return f"x.{j}.{r}.{i}"


def emit_symbolic_json(strategy: SymbolicStrategy, generator: str = "hindsight") -> str:
    """Return the strategy's JSON text: the header one key per line, then one node per line."""
    ranks = strategy.kind == "ranks"
    header: dict[str, Any] = {
        "format": RANKS_FORMAT if ranks else FORMAT,
        "version": VERSION,
        "generator": f"{generator}: {'rank' if ranks else 'symbolic'} strategy",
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
    if data.get("format") not in (FORMAT, RANKS_FORMAT):
        raise AutomatonFormatError(
            f"'format' is {data.get('format')!r}, expected {FORMAT!r} or {RANKS_FORMAT!r}"
        )
    kind: Kind = "ranks" if data["format"] == RANKS_FORMAT else "moves"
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
    if kind == "ranks" and bits:
        raise AutomatonFormatError("a rank strategy has no goal bits: 'goal_bits' must be empty")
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
    if len(texts) > 1 << len(bits) and kind == "moves":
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
    if not isinstance(roots, dict):
        raise AutomatonFormatError("'roots' must be an object")
    names = ROOTS if kind == "moves" else RANK_ROOTS + _rank_names(roots, len(texts))
    if sorted(roots) != sorted(names):
        raise AutomatonFormatError(f"'roots' must name {', '.join(names[:6])}{' ...' * (len(names) > 6)}")
    root_ids = []
    for name in names:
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
        kind=kind,
    )


def _rank_names(roots: dict[str, Any], goals: int) -> tuple[str, ...]:
    """Return the x.J.R.I names a rank strategy's roots must have: for every goal J some ranks
    0..R_J - 1, each with the same environment goals 0..n - 1 (n read from x.0.0.*)."""
    assumptions = sum(1 for name in roots if name.startswith("x.0.0."))
    if assumptions == 0:
        raise AutomatonFormatError("'roots' of a rank strategy must name x.0.0.0 (goal 0, rank 0)")
    names: list[str] = []
    for j in range(goals):
        ranks = 0
        while rank_root(j, ranks, 0) in roots:
            ranks += 1
        if ranks == 0:
            raise AutomatonFormatError(f"'roots' of a rank strategy name no rank of goal {j}")
        names += [rank_root(j, r, i) for r in range(ranks) for i in range(assumptions)]
    return tuple(names)


def is_symbolic_json(text: str) -> bool:
    """Return whether the text's first lines declare either kind (so `verify` can tell the files apart)."""
    head = text[:200]
    return f'"format": "{FORMAT}"' in head or f'"format": "{RANKS_FORMAT}"' in head


def _names(data: dict[str, Any], key: str) -> tuple[str, ...]:
    value = data.get(key)
    if not isinstance(value, list) or not all(isinstance(name, str) for name in value):
        raise AutomatonFormatError(f"'{key}' must be a list of names")
    return tuple(value)


def _whole(value: object, what: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise AutomatonFormatError(f"{what}: expected a whole number, got {value!r}")
    return value
