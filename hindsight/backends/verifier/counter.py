"""The independent check of an unrealizable verdict: does a counter-strategy beat every robot?

In: a `backends.counter_strategy.CounterStrategy` and the `gr1.Spec` it claims to defeat. Out: a
`Verdict` (the strategy verifier's type) whose problems name states, variables and what is broken. The
checks, all on explicit valuations and graphs (nothing shared with the symbolic solver): every start the
semantics lets the robot choose is covered; every environment move keeps env_safety; every answer the
robot's safety allows is a successor; a deadlock state really leaves the robot without a legal answer;
no reachable cycle misses an environment goal, and no reachable cycle meets every robot goal. Together:
every play keeps the environment's assumptions and breaks a robot goal or, at a deadlock, its safety.
docs/verification.md says why each check is sound.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from itertools import product

from hindsight.backends.counter_strategy import CounterState, CounterStrategy
from hindsight.backends.verifier.scc import shortest_path, strongly_connected_components
from hindsight.backends.verifier.valuations import Evaluator, compile_formula, models
from hindsight.backends.verifier.verify import Problem, Verdict, check_spec, table_problems
from hindsight.compiler import gr1

ENUMERATE_OUTPUTS = 12  # up to this many outputs, try every answer; beyond, enumerate with pruning


def verify_counter(strategy: CounterStrategy, spec: gr1.Spec) -> Verdict:
    """Check that every play of the counter-strategy from its starts is won by the environment."""
    shape = _check_shape(strategy, spec) + check_spec(spec)
    if shape:
        return Verdict(tuple(shape))
    rules = _Rules.of(spec, strategy)
    reachable = _reachable(strategy)
    problems = [
        *_check_initial(strategy, spec, rules),
        *_check_moves(strategy, rules, reachable),
        *_check_cycles(strategy, rules, reachable),
    ]
    transitions = sum(len(strategy.states[k].successors) for k in reachable)
    return Verdict(tuple(problems), len(reachable), transitions)


@dataclass(frozen=True, slots=True)
class _Rules:
    """The spec compiled for (state values, successor values) tuples, and the robot's answers."""

    variables: tuple[str, ...]
    width: int  # number of inputs
    env_init: gr1.Formula
    init: Evaluator  # env_init & sys_init
    env_safety: Evaluator
    sys_safety: Evaluator
    sys_safety_formula: gr1.Formula
    env_goals: tuple[Evaluator, ...]  # at least one: none means the goal true
    sys_goals: tuple[Evaluator, ...]
    answers_memo: dict[tuple[bool, ...], frozenset[tuple[bool, ...]]]

    @staticmethod
    def of(spec: gr1.Spec, strategy: CounterStrategy) -> _Rules:
        variables = strategy.variables

        def conj(conjuncts: Sequence[gr1.Conjunct]) -> gr1.Formula:
            return gr1.conj(conjunct.formula for conjunct in conjuncts)

        def goals(conjuncts: Sequence[gr1.Conjunct]) -> tuple[Evaluator, ...]:
            formulas = [c.formula for c in conjuncts] or [gr1.TRUE]
            return tuple(compile_formula(formula, variables) for formula in formulas)

        return _Rules(
            variables=variables,
            width=len(strategy.inputs),
            env_init=conj(spec.env_init),
            init=compile_formula(conj(spec.env_init + spec.sys_init), variables),
            env_safety=compile_formula(conj(spec.env_safety), variables),
            sys_safety=compile_formula(conj(spec.sys_safety), variables),
            sys_safety_formula=conj(spec.sys_safety),
            env_goals=goals(spec.env_liveness),
            sys_goals=goals(spec.sys_liveness),
            answers_memo={},
        )

    def answers(self, values: tuple[bool, ...], move: tuple[bool, ...]) -> frozenset[tuple[bool, ...]]:
        """Return every output valuation the robot's safety allows after the environment's move."""
        key = values + move
        if key not in self.answers_memo:
            outputs = self.variables[self.width :]
            if len(outputs) <= ENUMERATE_OUTPUTS:
                found = {
                    answer
                    for answer in product((False, True), repeat=len(outputs))
                    if self.sys_safety(values, move + answer)
                }
            else:
                now = dict(zip(self.variables, values, strict=True))
                after = dict(zip(self.variables[: self.width], move, strict=True))
                found = {
                    tuple(model[name] for name in outputs)
                    for model in models(self.sys_safety_formula, outputs, now, after, primed=True)
                }
            self.answers_memo[key] = frozenset(found)
        return self.answers_memo[key]


# ---------------------------------------------------------------- shape


def _check_shape(strategy: CounterStrategy, spec: gr1.Spec) -> list[Problem]:
    problems: list[Problem] = []
    for role, ours, theirs in (
        ("input", strategy.inputs, spec.inputs),
        ("output", strategy.outputs, spec.outputs),
    ):
        if tuple(ours) != tuple(theirs):
            problems.append(
                Problem("variables", f"{role}s {list(ours)} differ from the spec's {list(theirs)}")
            )
    if strategy.semantics != spec.initial:
        problems.append(
            Problem(
                "semantics", f"built for {strategy.semantics} initial semantics, spec says {spec.initial}"
            )
        )
    size = len(strategy.states)
    ranks = (max(1, len(spec.env_liveness)), max(1, len(spec.sys_liveness)))

    def rank_and_deadlock(position: int, state: CounterState) -> list[Problem]:
        found = []
        if not (0 <= state.rank[0] < ranks[0] and 0 <= state.rank[1] < ranks[1]):
            found.append(Problem("rank", f"state {position} has rank {state.rank} of {ranks}", (position,)))
        if state.deadlock and state.successors:
            found.append(Problem("deadlock-successors", f"deadlock state {position} has successors"))
        return found

    problems += table_problems(strategy.states, len(strategy.variables), rank_and_deadlock)
    if any(not 0 <= k < size for k in strategy.initial):
        problems.append(Problem("successor-id", "unknown initial states"))
    return problems


# ---------------------------------------------------------------- starts


def _check_initial(strategy: CounterStrategy, spec: gr1.Spec, rules: _Rules) -> list[Problem]:
    """Robotics: some start allowed by both inits. Standard: one initial input, every robot start covered."""
    states = [strategy.states[k] for k in dict.fromkeys(strategy.initial)]
    if not states:
        return [Problem("initial-missing", "no initial state: the environment shows no start it wins")]
    problems: list[Problem] = []
    for state in states:
        if not state.deadlock and not rules.init(state.values, state.values):
            problems.append(
                Problem(
                    "initial-invalid",
                    f"initial state {state.id} {_show(strategy.valuation(state))} violates"
                    " env_init & sys_init",
                    (state.id,),
                )
            )
    if spec.initial == "robotics":
        problems += [
            Problem(
                "initial-deadlock", f"initial state {s.id} is a deadlock: the robot does not choose its start"
            )
            for s in states
            if s.deadlock
        ]
        return problems
    width = rules.width
    moves = {state.values[:width] for state in states}
    if len(moves) != 1:
        return [
            *problems,
            Problem("initial-inputs", f"initial states disagree on the initial inputs: {len(moves)}"),
        ]
    (move,) = moves
    inputs = dict(zip(strategy.inputs, move, strict=True))
    if next(models(rules.env_init, strategy.outputs, inputs, {}, primed=False), None) is None:
        problems.append(Problem("initial-inputs", f"the initial inputs {_show(inputs)} violate env_init"))
    both = gr1.conj(c.formula for c in spec.env_init + spec.sys_init)
    starts = {
        tuple(model[name] for name in strategy.outputs)
        for model in models(both, strategy.outputs, inputs, {}, primed=False)
    }
    covered = {state.values[width:] for state in states if not state.deadlock}
    for answer in sorted(starts - covered)[:20]:
        outputs = dict(zip(strategy.outputs, answer, strict=True))
        problems.append(
            Problem(
                "initial-answer-missing",
                f"the robot's start {_show(outputs)} after {_show(inputs)} is not covered",
            )
        )
    if any(state.deadlock for state in states) and (starts or len(states) > 1):
        problems.append(Problem("false-deadlock", "an initial deadlock state, but the robot has a start"))
    return problems


# ---------------------------------------------------------------- moves and answers


def _reachable(strategy: CounterStrategy) -> list[int]:
    order: list[int] = []
    seen = set(strategy.initial)
    queue = deque(dict.fromkeys(strategy.initial))
    while queue:
        source = queue.popleft()
        order.append(source)
        for target in strategy.states[source].successors:
            if target not in seen:
                seen.add(target)
                queue.append(target)
    return order


def _check_moves(strategy: CounterStrategy, rules: _Rules, reachable: Sequence[int]) -> list[Problem]:
    """Check each environment move against env_safety and that it covers every legal robot answer."""
    width = rules.width
    problems: list[Problem] = []
    for source in reachable:
        state = strategy.states[source]
        if state.deadlock:
            continue
        now = strategy.valuation(state)
        if not state.successors:
            problems.append(
                Problem(
                    "environment-stuck",
                    f"state {source} {_show(now)} has no move for the environment",
                    (source,),
                )
            )
            continue
        by_move: dict[tuple[bool, ...], list[int]] = {}
        for target in dict.fromkeys(state.successors):
            by_move.setdefault(strategy.states[target].values[:width], []).append(target)
        for move, targets in by_move.items():
            shown = _show(dict(zip(strategy.inputs, move, strict=True)))
            if not rules.env_safety(state.values, move + state.values[width:]):
                problems.append(
                    Problem(
                        "illegal-move",
                        f"state {source} {_show(now)}: the move {shown} violates env_safety",
                        (source,),
                    )
                )
            answers = rules.answers(state.values, move)
            dead = [t for t in targets if strategy.states[t].deadlock]
            if dead:
                if answers or len(targets) > 1:
                    problems.append(
                        Problem(
                            "false-deadlock",
                            f"state {source} -> {dead[0]}: a deadlock, but after {shown} the robot has"
                            f" {len(answers)} legal answers",
                            (source, dead[0]),
                        )
                    )
                continue
            given = {strategy.states[t].values[width:]: t for t in targets}
            for answer in sorted(answers - given.keys())[:5]:
                problems.append(
                    Problem(
                        "missing-answer",
                        f"state {source} {_show(now)}: after {shown} the robot's legal answer"
                        f" {_show(dict(zip(strategy.outputs, answer, strict=True)))} has no successor",
                        (source,),
                    )
                )
            for answer in sorted(given.keys() - answers)[:5]:
                problems.append(
                    Problem(
                        "illegal-answer",
                        f"state {source} -> {given[answer]}: an answer that breaks sys_safety"
                        " (no robot makes it)",
                        (source, given[answer]),
                    )
                )
    return problems


# ---------------------------------------------------------------- plays


def _check_cycles(strategy: CounterStrategy, rules: _Rules, reachable: Sequence[int]) -> list[Problem]:
    """Check that every infinite play meets every environment goal and misses some robot goal.

    Plays are paths through the non-deadlock states. An infinite play that meets assumption i only
    finitely often ends in a cycle without an A_i edge; one that meets every robot goal infinitely
    often ends inside a strongly connected component holding a J_j edge for every j. Both directions
    hold: such a cycle or component, reachable, is the end of a play.
    """
    alive = [k for k in reachable if not strategy.states[k].deadlock]
    edges = {
        k: [t for t in dict.fromkeys(strategy.states[k].successors) if not strategy.states[t].deadlock]
        for k in alive
    }
    values = {k: strategy.states[k].values for k in alive}

    def holding(goal: Evaluator) -> Callable[[int, int], bool]:
        return lambda source, target: goal(values[source], values[target])

    problems: list[Problem] = []
    for i, goal in enumerate(rules.env_goals):
        meets = holding(goal)
        remaining = {k: [t for t in edges[k] if not meets(k, t)] for k in alive}
        for component in strongly_connected_components(alive, remaining.__getitem__):
            members = set(component)
            if any(t in members for k in component for t in remaining[k]):
                cycle = _cycle(component[0], remaining, members)
                problems.append(
                    Problem(
                        "assumption-missed",
                        f"the play {_path(strategy.initial, cycle[0], edges)} then forever {_arrows(cycle)}"
                        f" never meets environment goal {i}",
                        tuple(cycle),
                    )
                )
                break
    for component in strongly_connected_components(alive, edges.__getitem__):
        members = set(component)
        inside = [(k, t) for k in component for t in edges[k] if t in members]
        if not inside:
            continue
        witnesses = [next((e for e in inside if holding(goal)(*e)), None) for goal in rules.sys_goals]
        if all(w is not None for w in witnesses):
            problems.append(
                Problem(
                    "robot-goals-met",
                    f"a cycle through states {_states(component)} (reached by"
                    f" {_path(strategy.initial, component[0], edges)}) lets the robot meet every one of its"
                    " goals again and again",
                    component,
                )
            )
    return problems


def _cycle(start: int, graph: Mapping[int, Sequence[int]], inside: set[int]) -> list[int]:
    """Return a closed walk from `start` inside a component (first node repeated at the end)."""
    for first in graph[start]:
        if first in inside:
            return [start, *shortest_path([first], start, graph, inside)]
    raise AssertionError("a component without an inner edge")


def _path(initial: Sequence[int], goal: int, graph: Mapping[int, Sequence[int]]) -> str:
    return _arrows(shortest_path(dict.fromkeys(initial), goal, graph))


def _arrows(path: Sequence[int]) -> str:
    return " -> ".join(str(node) for node in path)


def _states(states: Sequence[int], limit: int = 12) -> str:
    return "{" + ", ".join(str(s) for s in states[:limit]) + (", ..." if len(states) > limit else "") + "}"


def _show(values: Mapping[str, bool]) -> str:
    return "{" + ", ".join(f"{name}={int(value)}" for name, value in values.items()) + "}"
