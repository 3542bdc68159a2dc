"""The independent strategy verifier: does an explicit automaton implement a GR(1) spec?

In: a `backends.automaton.Automaton` and the `gr1.Spec` it claims to realize. Out: a `Verdict`, a list
of readable problems (empty when the automaton is correct), each naming states, variables and the part
of the spec it breaks. Everything is explicit (valuations, graphs, Tarjan); nothing is shared with the
symbolic solver. docs/verification.md says what each check proves.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from itertools import product
from typing import Protocol, TypeVar, assert_never

from hindsight.backends.automaton import Automaton, State
from hindsight.backends.verifier.scc import shortest_path, strongly_connected_components
from hindsight.backends.verifier.valuations import (
    Evaluator,
    NextInputs,
    compile_formula,
    compile_next_inputs,
    models,
    partial_evaluate,
    project,
)
from hindsight.compiler import gr1

Check = str  # a stable kebab-case code, e.g. "unsafe-transition"


@dataclass(frozen=True, slots=True)
class Problem:
    """One way the automaton fails the spec; `states` are the automaton states involved."""

    check: Check
    message: str
    states: tuple[int, ...] = ()

    def __str__(self) -> str:
        return f"{self.message} [{self.check}]"


@dataclass(frozen=True, slots=True)
class Verdict:
    """The result of verification: the problems found and how much was looked at."""

    problems: tuple[Problem, ...]
    reachable_states: int = 0
    transitions: int | None = 0  # None: not counted (the symbolic checker, past its budget)

    @property
    def ok(self) -> bool:
        return not self.problems


def verify(automaton: Automaton, spec: gr1.Spec) -> Verdict:
    """Check that every run of the automaton from its initial states satisfies the spec."""
    shape = check_shape(automaton, spec) + check_spec(spec)
    if shape:
        return Verdict(tuple(shape))
    formulas = Formulas.of(spec, automaton.variables, automaton.inputs)
    reachable, edges, noise = admissible_graph(automaton, spec, formulas)
    problems = [
        *check_initial(automaton, spec, formulas),
        *noise,
        *check_transitions(automaton, spec, formulas, reachable, edges),
        *check_goal_cycles(automaton, spec, formulas, reachable, edges),
    ]
    return Verdict(tuple(problems), len(reachable), sum(len(targets) for targets in edges.values()))


@dataclass(frozen=True, slots=True)
class Formulas:
    """The spec's parts compiled for evaluation on (state values, successor values) tuples."""

    init: Evaluator
    env_safety: Evaluator
    sys_safety: Evaluator
    env_goals: tuple[Evaluator, ...]  # at least one: no goals means the goal true
    sys_goals: tuple[Evaluator, ...]
    env_moves: NextInputs | None  # a state's admissible next inputs at once; None beyond ENUMERATE_INPUTS

    @staticmethod
    def of(spec: gr1.Spec, variables: Sequence[str], inputs: Sequence[str]) -> Formulas:
        def part(conjuncts: Sequence[gr1.Conjunct]) -> Evaluator:
            return compile_formula(_conj(conjuncts), variables)

        def goals(conjuncts: Sequence[gr1.Conjunct]) -> tuple[Evaluator, ...]:
            return tuple(compile_formula(c.formula, variables) for c in conjuncts) or (part(()),)

        return Formulas(
            part(spec.env_init + spec.sys_init),
            part(spec.env_safety),
            part(spec.sys_safety),
            goals(spec.env_liveness),
            goals(spec.sys_liveness),
            compile_next_inputs(_conj(spec.env_safety), variables, inputs)
            if len(inputs) <= ENUMERATE_INPUTS
            else None,
        )


# ---------------------------------------------------------------- shape


def check_shape(automaton: Automaton, spec: gr1.Spec) -> list[Problem]:
    """Check names, ids, valuation lengths, successor ids, goal numbers and the initial semantics."""
    problems = interface_problems("automaton", automaton.inputs, automaton.outputs, automaton.semantics, spec)
    goals = max(1, len(spec.sys_liveness))

    def goal_number(position: int, state: State) -> list[Problem]:
        if 0 <= state.goal < goals:
            return []
        return [Problem("goal-number", f"state {position} pursues goal {state.goal} of {goals}", (position,))]

    problems += table_problems(automaton.states, len(automaton.variables), goal_number)
    bad_initial = [target for target in automaton.initial if not 0 <= target < len(automaton.states)]
    if bad_initial:
        problems.append(Problem("successor-id", f"unknown initial states {bad_initial}"))
    return problems


def interface_problems(
    kind: str, inputs: Sequence[str], outputs: Sequence[str], semantics: gr1.Initial, spec: gr1.Spec
) -> list[Problem]:
    """Check that a strategy file has the spec's variables and semantics (`kind` names it in messages)."""
    problems: list[Problem] = []
    for role, ours, theirs in (("input", inputs, spec.inputs), ("output", outputs, spec.outputs)):
        if set(ours) != set(theirs):
            missing = sorted(set(theirs) - set(ours))
            extra = sorted(set(ours) - set(theirs))
            problems.append(
                Problem("variables", f"{role}s differ from the spec: missing {missing} extra {extra}")
            )
    if semantics != spec.initial:
        problems.append(
            Problem(
                "semantics", f"{kind} was built for {semantics} initial semantics, spec says {spec.initial}"
            )
        )
    return problems


class _Listed(Protocol):
    """A state of a listed strategy (an automaton's or a counter-strategy's)."""

    @property
    def id(self) -> int: ...
    @property
    def values(self) -> Sequence[bool]: ...
    @property
    def successors(self) -> Sequence[int]: ...


Listed = TypeVar("Listed", bound=_Listed)


def table_problems(
    states: Sequence[Listed], width: int, also: Callable[[int, Listed], list[Problem]]
) -> list[Problem]:
    """Check a state list: each id is its position, has `width` values and only known successors, and
    what `also` finds in it (the kind's own fields), state by state."""
    problems: list[Problem] = []
    size = len(states)
    for position, state in enumerate(states):
        if state.id != position:
            problems.append(Problem("state-id", f"state at position {position} has id {state.id}"))
        if len(state.values) != width:
            problems.append(
                Problem("valuation", f"state {position} has {len(state.values)} values for {width} variables")
            )
        bad = [target for target in state.successors if not 0 <= target < size]
        if bad:
            problems.append(Problem("successor-id", f"state {position} has unknown successors {bad}"))
        problems += also(position, state)
    return problems


def check_spec(spec: gr1.Spec) -> list[Problem]:
    """Refuse specs outside the fragment the checks are sound for (init unprimed, env moves on inputs)."""
    outputs = set(spec.outputs)
    problems: list[Problem] = []
    for part in ("env_init", "sys_init"):
        for conjunct in spec.part(part):
            if any(primed for _, primed in gr1.atoms(conjunct.formula)):
                text = describe(conjunct.formula)
                problems.append(Problem("spec", f"{part} conjunct {text} reads next values"))
    for conjunct in spec.env_safety:
        if any(primed and name in outputs for name, primed in gr1.atoms(conjunct.formula)):
            problems.append(
                Problem("spec", f"env_safety conjunct {describe(conjunct.formula)} reads next outputs")
            )
    return problems


# ---------------------------------------------------------------- the admissible graph


def admissible_graph(
    automaton: Automaton, spec: gr1.Spec, formulas: Formulas
) -> tuple[list[int], dict[int, list[int]], list[Problem]]:
    """Return the states reachable by admissible moves, their admissible edges and the inadmissible ones.

    An edge whose next inputs env_safety forbids can never be taken by an admissible environment: it
    is reported (noise in a strategy) and left out of the graph.
    """
    inputs = set(spec.inputs)
    order: list[int] = []
    edges: dict[int, list[int]] = {}
    noise: list[Problem] = []
    queue = deque(dict.fromkeys(automaton.initial))
    seen = set(queue)
    while queue:
        source = queue.popleft()
        order.append(source)
        state = automaton.states[source]
        edges[source] = []
        for target in dict.fromkeys(state.successors):
            # env_safety reads no next outputs (check_spec), so the successor's full values are fine
            if not formulas.env_safety(state.values, automaton.states[target].values):
                now = automaton.valuation(state)
                after = automaton.valuation(automaton.states[target])
                next_inputs = {name: value for name, value in after.items() if name in inputs}
                noise.append(
                    Problem(
                        "inadmissible-successor",
                        f"state {source} -> {target}: next inputs {_show_values(next_inputs)} violate"
                        f" env_safety {_failing(spec.env_safety, now, after)}; it can never be taken",
                        (source, target),
                    )
                )
                continue
            edges[source].append(target)
            if target not in seen:
                seen.add(target)
                queue.append(target)
    return order, edges, noise


# ---------------------------------------------------------------- (a) initial states


def check_initial(automaton: Automaton, spec: gr1.Spec, formulas: Formulas) -> list[Problem]:
    """Check that initial states satisfy env_init & sys_init and cover what the semantics demands."""
    env_init = _conj(spec.env_init)
    sys_init = _conj(spec.sys_init)
    init = gr1.And((env_init, sys_init))
    problems: list[Problem] = []
    for index in automaton.initial:
        values = automaton.states[index].values
        if not formulas.init(values, values):
            now = automaton.valuation(automaton.states[index])
            problems.append(
                Problem(
                    "initial-invalid",
                    f"initial state {index} {_show_values(now)} violates"
                    f" {_failing(spec.env_init + spec.sys_init, now, now)}",
                    (index,),
                )
            )
    initial = {automaton.states[index].values for index in automaton.initial}
    variables = automaton.variables
    limit = 20
    missing: list[str] = []
    match spec.initial:
        case "robotics":
            for model in models(init, variables, {}, {}, primed=False):
                if tuple(model[name] for name in variables) not in initial:
                    missing.append(_show_values(model))
                    if len(missing) > limit:
                        break
            what = "valuation satisfying env_init & sys_init has no initial state"
        case "standard":
            width = len(automaton.inputs)
            present = {value[:width] for value in initial}
            for model in project(env_init, automaton.inputs, automaton.outputs):
                if tuple(model[name] for name in automaton.inputs) not in present:
                    missing.append(_show_values(model))
                    if len(missing) > limit:
                        break
            what = "input valuation allowed by env_init has no initial state"
        case _:
            assert_never(spec.initial)
    for text in missing[:limit]:
        problems.append(Problem("initial-missing", f"{what}: {text}"))
    if len(missing) > limit:
        problems.append(Problem("initial-missing", "... and more valuations without an initial state"))
    return problems


# ---------------------------------------------------------------- (b, c) transitions


def check_transitions(
    automaton: Automaton,
    spec: gr1.Spec,
    formulas: Formulas,
    reachable: Sequence[int],
    edges: Mapping[int, Sequence[int]],
) -> list[Problem]:
    """Check sys_safety on every admissible edge and that every admissible next input has a successor."""
    env_safety = _conj(spec.env_safety)
    width = len(automaton.inputs)
    problems: list[Problem] = []
    moves: dict[tuple[bool, ...], list[tuple[bool, ...]]] = {}  # states share valuations: ask once
    for source in reachable:
        values = automaton.states[source].values
        now = automaton.valuation(automaton.states[source])
        covered: set[tuple[bool, ...]] = set()
        for target in edges[source]:
            state = automaton.states[target]
            covered.add(state.values[:width])
            if not formulas.sys_safety(values, state.values):
                after = automaton.valuation(state)
                problems.append(
                    Problem(
                        "unsafe-transition",
                        f"state {source} {_show_values(now)} -> {target} {_show_values(after)} violates"
                        f" sys_safety {_failing(spec.sys_safety, now, after)}",
                        (source, target),
                    )
                )
        if values not in moves:
            moves[values] = admissible_inputs(automaton, formulas, env_safety, values)
        for move in moves[values]:
            if move not in covered:
                problems.append(
                    Problem(
                        "missing-successor",
                        f"state {source} {_show_values(now)} has no successor for the admissible next inputs"
                        f" {_show_values(dict(zip(automaton.inputs, move, strict=True)))}",
                        (source,),
                    )
                )
    return problems


ENUMERATE_INPUTS = (
    10  # up to this many inputs, decide every next input at once; beyond, enumerate with pruning
)


def admissible_inputs(
    automaton: Automaton, formulas: Formulas, env_safety: gr1.Formula, values: tuple[bool, ...]
) -> list[tuple[bool, ...]]:
    """Return every next input valuation env_safety allows from a state's values, in lexicographic order."""
    if formulas.env_moves is not None:
        # env_safety reads no next outputs (check_spec): the mask sets them false
        admitted = formulas.env_moves(values)
        candidates = product((False, True), repeat=len(automaton.inputs))
        return [move for m, move in enumerate(candidates) if admitted >> m & 1]
    now = dict(zip(automaton.variables, values, strict=True))
    found = models(env_safety, automaton.inputs, now, {}, primed=True)
    return [tuple(move[name] for name in automaton.inputs) for move in found]


# ---------------------------------------------------------------- (d) liveness


def check_goal_cycles(
    automaton: Automaton,
    spec: gr1.Spec,
    formulas: Formulas,
    reachable: Sequence[int],
    edges: Mapping[int, Sequence[int]],
) -> list[Problem]:
    """Check that no reachable cycle satisfies every env goal infinitely often while missing a sys goal.

    Goals are evaluated on transitions (state, successor). For sys goal j, drop the edges satisfying it;
    a cycle in what remains that contains, for each env goal, an edge satisfying it is a run that keeps
    every assumption and never reaches goal j. Such a cycle exists iff some strongly connected component
    of the remaining graph has such edges inside it (all of them lie on one cycle through the component).
    """
    sys_goals = [conjunct.formula for conjunct in spec.sys_liveness] or [gr1.TRUE]
    holds: dict[tuple[int, int], tuple[frozenset[int], frozenset[int]]] = {}
    for source in reachable:
        now = automaton.states[source].values
        for target in edges[source]:
            after = automaton.states[target].values
            holds[source, target] = (
                frozenset(i for i, goal in enumerate(formulas.env_goals) if goal(now, after)),
                frozenset(j for j, goal in enumerate(formulas.sys_goals) if goal(now, after)),
            )
    problems: list[Problem] = []
    for j, goal in enumerate(sys_goals):
        remaining = {
            source: [target for target in edges[source] if j not in holds[source, target][1]]
            for source in reachable
        }
        for component in strongly_connected_components(reachable, remaining.__getitem__):
            members = set(component)
            inside = [(a, b) for a in component for b in remaining[a] if b in members]
            witnesses: list[tuple[int, int]] = []
            for i in range(len(formulas.env_goals)):
                witness = next((edge for edge in inside if i in holds[edge][0]), None)
                if witness is None:
                    break
                witnesses.append(witness)
            else:
                cycle = _cycle_through(witnesses, remaining, members)
                prefix = shortest_path(automaton.initial, cycle[0], edges)
                problems.append(
                    Problem(
                        "goal-cycle",
                        f"the run {_show_path(prefix)} then forever {_show_path(cycle)} keeps every env goal"
                        f" infinitely often but never reaches sys goal {j} ({describe(goal)});"
                        f" component of {len(component)} states {_show_states(component)}",
                        tuple(cycle),
                    )
                )
    return problems


def _cycle_through(
    through: Sequence[tuple[int, int]], graph: Mapping[int, Sequence[int]], inside: set[int]
) -> list[int]:
    """Return a closed walk (first node repeated at the end) inside one component using every given edge."""
    start = through[0][0]
    walk = [start]
    for source, target in through:
        walk.extend(shortest_path([walk[-1]], source, graph, inside)[1:])
        walk.append(target)
    walk.extend(shortest_path([walk[-1]], start, graph, inside)[1:])
    return walk


# ---------------------------------------------------------------- helpers


SHOW_LIMIT = 200  # formulas larger than this (as trees) are named, not printed


def describe(formula: gr1.Formula) -> str:
    """Print a formula, or only its size when printing would be long (shared nodes make DAGs)."""
    if gr1.tree_size(formula, SHOW_LIMIT) > SHOW_LIMIT:
        return f"(a formula of more than {SHOW_LIMIT} nodes)"
    return gr1.show(formula)


def _conj(conjuncts: Sequence[gr1.Conjunct]) -> gr1.Formula:
    return gr1.conj(conjunct.formula for conjunct in conjuncts)


def _failing(conjuncts: Sequence[gr1.Conjunct], now: Mapping[str, bool], after: Mapping[str, bool]) -> str:
    """Name the conjuncts false on a pair of steps."""
    false = [
        f"#{index} {describe(conjunct.formula)}"
        for index, conjunct in enumerate(conjuncts)
        if partial_evaluate(conjunct.formula, now, after) is False
    ]
    return ", ".join(false) or "(undecided)"


def _show_values(values: Mapping[str, bool]) -> str:
    return "{" + ", ".join(f"{name}={int(value)}" for name, value in values.items()) + "}"


def _show_path(path: Sequence[int]) -> str:
    return " -> ".join(str(node) for node in path)


def _show_states(states: Sequence[int], limit: int = 12) -> str:
    shown = ", ".join(str(state) for state in states[:limit])
    return "{" + shown + (", ..." if len(states) > limit else "") + "}"
