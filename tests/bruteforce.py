"""A brute-force GR(1) solver for tests: explicit game graphs over every valuation, no BDDs.

In: a small `gr1.Spec` (up to about 8 variables). Out: the winning states, the verdict under the spec's
initial semantics and, when realizable, an explicit strategy as a `backends.automaton.Automaton`.
Two independent algorithms decide the game: slugs' transition-based nested fixpoint over Python sets,
and a reduction to a three-priority parity game solved by Zielonka's algorithm, which also yields the
strategy. Written to be obviously correct, not fast.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from itertools import product
from typing import assert_never

from hindsight.backends.automaton import Automaton, State
from hindsight.compiler import gr1

Valuation = tuple[bool, ...]  # inputs then outputs, in declaration order


@dataclass(frozen=True, slots=True)
class Move:
    """One admissible environment move from a state: next inputs and the sys-allowed successors."""

    inputs: Valuation
    targets: tuple[int, ...]


@dataclass(frozen=True, slots=True)
class Game:
    """The explicit game of a spec: state i has valuation `states[i]`; goals are sets of edges (s, t)."""

    spec: gr1.Spec
    variables: tuple[str, ...]
    states: tuple[Valuation, ...]
    moves: tuple[tuple[Move, ...], ...]
    env_goals: tuple[frozenset[tuple[int, int]], ...]  # at least one (TRUE when the spec has none)
    sys_goals: tuple[frozenset[tuple[int, int]], ...]  # at least one (TRUE when the spec has none)


@dataclass(frozen=True, slots=True)
class Solution:
    """The verdict under the spec's initial semantics, the winning states and a strategy if realizable."""

    realizable: bool
    winning: frozenset[int]  # states from which sys wins with both goal counters at 0
    automaton: Automaton | None


def build_game(spec: gr1.Spec) -> Game:
    """Enumerate every valuation and every move allowed by env_safety, then by sys_safety."""
    variables = spec.inputs + spec.outputs
    states = tuple(product((False, True), repeat=len(variables)))
    index = {values: position for position, values in enumerate(states)}
    env_safety = compile_formula(gr1.conj(c.formula for c in spec.env_safety), variables)
    sys_safety = compile_formula(gr1.conj(c.formula for c in spec.sys_safety), variables)
    # Env safety reads only next inputs; the outputs of its `after` are padding it never looks at.
    padding = (False,) * len(spec.outputs)
    moves: list[tuple[Move, ...]] = []
    for now in states:
        options: list[Move] = []
        for inputs in product((False, True), repeat=len(spec.inputs)):
            if env_safety(now, inputs + padding):
                targets = tuple(
                    index[inputs + outputs]
                    for outputs in product((False, True), repeat=len(spec.outputs))
                    if sys_safety(now, inputs + outputs)
                )
                options.append(Move(inputs, targets))
        moves.append(tuple(options))
    edges = [(s, t) for s in range(len(states)) for move in moves[s] for t in move.targets]

    def edge_sets(conjuncts: Sequence[gr1.Conjunct]) -> tuple[frozenset[tuple[int, int]], ...]:
        goals = [compile_formula(c.formula, variables) for c in conjuncts] or [lambda now, after: True]
        return tuple(frozenset((s, t) for s, t in edges if goal(states[s], states[t])) for goal in goals)

    return Game(
        spec, variables, states, tuple(moves), edge_sets(spec.env_liveness), edge_sets(spec.sys_liveness)
    )


Compiled = Callable[[Valuation, Valuation], bool]


def compile_formula(formula: gr1.Formula, variables: Sequence[str]) -> Compiled:
    """Turn a formula into a function of (current, next) valuation tuples; same value as gr1.evaluate.

    The formula is printed as a Python expression over `now[k]` and `after[k]` and compiled once: the
    games evaluate safety on every (state, next state) pair, which gr1.evaluate makes slow.
    """
    position = {name: k for k, name in enumerate(variables)}

    def text(node: gr1.Formula, primed: bool) -> str:
        match node:
            case gr1.Const(value):
                return repr(value)
            case gr1.Var(name):
                return f"{'after' if primed else 'now'}[{position[name]}]"
            case gr1.Next(arg):
                return text(arg, True)
            case gr1.Not(arg):
                return f"(not {text(arg, primed)})"
            case gr1.And(args):
                return "(" + " and ".join(text(arg, primed) for arg in args) + ")" if args else "True"
            case gr1.Or(args):
                return "(" + " or ".join(text(arg, primed) for arg in args) + ")" if args else "False"
            case gr1.Implies(left, right):
                return f"((not {text(left, primed)}) or {text(right, primed)})"
            case gr1.Iff(left, right):
                return f"({text(left, primed)} == {text(right, primed)})"
            case gr1.Stay():
                raise ValueError("STAY must be expanded before brute force")
            case _:
                assert_never(node)

    function: Compiled = eval(f"lambda now, after: bool({text(formula, False)})")
    return function


def solve(spec: gr1.Spec) -> Solution:
    """Decide the spec by the parity reduction and extract a strategy when it is realizable."""
    game = build_game(spec)
    parity = ParityGame.of(game)
    won, strategy = zielonka(parity, frozenset(parity.successors))
    winning = frozenset(s for s in range(len(game.states)) if ("env", s, 0, 0, 0) in won[0])
    starts = initial_states(game, winning)
    if starts is None:
        return Solution(False, winning, None)
    return Solution(True, winning, extract_automaton(game, parity, strategy[0], starts))


# ---------------------------------------------------------------- initial semantics


def initial_states(game: Game, winning: frozenset[int]) -> list[int] | None:
    """Return the initial states a strategy must start from, or None when the semantics is violated.

    robotics: every state satisfying env_init & sys_init must be winning (all of them are initial).
    standard: for every input valuation that env_init allows (for some outputs), some state with those
    inputs satisfies env_init & sys_init and is winning; the first such state is taken.
    """
    spec = game.spec
    env_init = gr1.conj(c.formula for c in spec.env_init)
    init = gr1.conj([env_init, *(c.formula for c in spec.sys_init)])
    width = len(spec.inputs)

    def holds(formula: gr1.Formula, s: int) -> bool:
        now = dict(zip(game.variables, game.states[s], strict=True))
        return gr1.evaluate(formula, now, now)

    match spec.initial:
        case "robotics":
            starts = [s for s in range(len(game.states)) if holds(init, s)]
            return starts if all(s in winning for s in starts) else None
        case "standard":
            starts = []
            for inputs in dict.fromkeys(values[:width] for values in game.states):
                group = [s for s, values in enumerate(game.states) if values[:width] == inputs]
                if not any(holds(env_init, s) for s in group):
                    continue
                good = [s for s in group if holds(init, s) and s in winning]
                if not good:
                    return None
                starts.append(good[0])
            return starts
        case _:
            assert_never(spec.initial)


# ---------------------------------------------------------------- the nested fixpoint


def controllable_predecessor(game: Game, good: Callable[[int, int], bool]) -> set[int]:
    """Return the states from which, whatever admissible inputs come, sys has a move along a good edge."""
    return {
        s
        for s in range(len(game.states))
        if all(any(good(s, t) for t in move.targets) for move in game.moves[s])
    }


def winning_fixpoint(game: Game) -> frozenset[int]:
    """Return slugs' winning states: nu Z. AND_j mu Y. OR_i nu X. cox((J_j & Z') | Y' | (!A_i & X'))."""
    everything = set(range(len(game.states)))
    z = set(everything)
    while True:
        z_next = set(everything)
        for goal in game.sys_goals:
            y: set[int] = set()
            while True:
                y_next: set[int] = set()
                for assumption in game.env_goals:
                    x = set(everything)
                    while True:
                        x_next = controllable_predecessor(
                            game,
                            lambda s, t, goal=goal, assumption=assumption, x=x, y=y, z=z: (
                                ((s, t) in goal and t in z) or t in y or ((s, t) not in assumption and t in x)
                            ),
                        )
                        if x_next == x:
                            break
                        x = x_next
                    y_next |= x
                if y_next == y:
                    break
                y = y_next
            z_next &= y
        if z_next == z:
            return frozenset(z)
        z = z_next


# ---------------------------------------------------------------- the parity reduction

# Vertices: ("env", s, e, k, colour): state s reached, env goal counter e, sys goal counter k, colour of
# the transition that entered it; ("sys", s, e, k, m): the environment chose move m of state s;
# ("win",) and ("lose",): sinks for a stuck environment and a stuck system.
Vertex = tuple[object, ...]
WIN: Vertex = ("win",)
LOSE: Vertex = ("lose",)
SYS, ENV = 0, 1  # players; SYS wins a play iff the largest priority seen infinitely often is even


@dataclass(frozen=True, slots=True)
class ParityGame:
    """A parity game on vertices; the GR(1) game with goal counters, coloured by counter wraps.

    A transition's colour is 2 if it completes a round of sys goals, else 1 if it completes a round of
    env goals, else 0. Sys goals hold infinitely often iff the sys counter wraps infinitely often (and
    likewise for env), so "max colour seen infinitely often is even" is exactly "all env goals
    infinitely often implies all sys goals infinitely often".
    """

    successors: dict[Vertex, tuple[Vertex, ...]]
    predecessors: dict[Vertex, tuple[Vertex, ...]]
    owner: dict[Vertex, int]
    priority: dict[Vertex, int]

    @staticmethod
    def of(game: Game) -> ParityGame:
        successors: dict[Vertex, tuple[Vertex, ...]] = {WIN: (WIN,), LOSE: (LOSE,)}
        goals = _goal_masks(game)
        stack: list[Vertex] = [("env", s, 0, 0, 0) for s in range(len(game.states))]
        while stack:
            vertex = stack.pop()
            if vertex in successors:
                continue
            successors[vertex] = following = _parity_successors(game, goals, vertex)
            stack.extend(following)
        predecessors: dict[Vertex, list[Vertex]] = {vertex: [] for vertex in successors}
        for vertex, following in successors.items():
            for target in following:
                predecessors[target].append(vertex)
        owner = {vertex: ENV if vertex[0] == "env" else SYS for vertex in successors}
        priority = {vertex: _priority(vertex) for vertex in successors}
        return ParityGame(successors, {v: tuple(p) for v, p in predecessors.items()}, owner, priority)


def _goal_masks(game: Game) -> dict[tuple[int, int], tuple[int, int]]:
    """Return, for each edge, the bit masks of the env goals and of the sys goals it satisfies."""
    masks: dict[tuple[int, int], tuple[int, int]] = {}
    for s, moves in enumerate(game.moves):
        for move in moves:
            for t in move.targets:
                edge = (s, t)
                masks[edge] = (
                    sum(1 << i for i, goal in enumerate(game.env_goals) if edge in goal),
                    sum(1 << j for j, goal in enumerate(game.sys_goals) if edge in goal),
                )
    return masks


def _priority(vertex: Vertex) -> int:
    match vertex[0]:
        case "env":
            colour = vertex[4]
            assert isinstance(colour, int)
            return colour
        case "lose":
            return 1
        case _:
            return 0


def _parity_successors(
    game: Game, goals: dict[tuple[int, int], tuple[int, int]], vertex: Vertex
) -> tuple[Vertex, ...]:
    kind, s, e, k, last = vertex
    assert isinstance(s, int) and isinstance(e, int) and isinstance(k, int) and isinstance(last, int)
    moves = game.moves[s]
    if kind == "env":
        return tuple(("sys", s, e, k, m) for m in range(len(moves))) if moves else (WIN,)
    targets = moves[last].targets
    if not targets:
        return (LOSE,)
    following: dict[Vertex, None] = {}
    for t in targets:
        env_mask, sys_mask = goals[s, t]
        e_next, env_round = _advance(len(game.env_goals), e, env_mask)
        k_next, sys_round = _advance(len(game.sys_goals), k, sys_mask)
        colour = 2 if sys_round else 1 if env_round else 0
        following["env", t, e_next, k_next, colour] = None
    return tuple(following)


def _advance(goals: int, counter: int, satisfied: int) -> tuple[int, bool]:
    """Advance a goal counter past goal `counter` if the edge satisfies it; say whether it wrapped."""
    if not satisfied >> counter & 1:
        return counter, False
    following = (counter + 1) % goals
    return following, following == 0


def attractor(
    game: ParityGame, inside: frozenset[Vertex], target: Iterable[Vertex], player: int
) -> tuple[set[Vertex], dict[Vertex, Vertex]]:
    """Return the vertices of `inside` from which `player` can force a visit to `target`, and how."""
    region = set(target)
    strategy: dict[Vertex, Vertex] = {}
    escapes: dict[Vertex, int] = {}
    queue = deque(sorted(region))  # a fixed order: the same strategy whatever the hash seed
    while queue:
        vertex = queue.popleft()
        for source in game.predecessors[vertex]:
            if source not in inside or source in region:
                continue
            if game.owner[source] == player:
                strategy[source] = vertex
            else:
                if source not in escapes:
                    escapes[source] = sum(1 for t in game.successors[source] if t in inside)
                escapes[source] -= 1
                if escapes[source] > 0:
                    continue
            region.add(source)
            queue.append(source)
    return region, strategy


def zielonka(
    game: ParityGame, inside: frozenset[Vertex]
) -> tuple[tuple[set[Vertex], set[Vertex]], tuple[dict[Vertex, Vertex], dict[Vertex, Vertex]]]:
    """Return both players' winning regions in the subgame `inside` and a memoryless strategy for each.

    The classic recursion on the top priority; the second recursive call is the loop, so the depth is
    the number of priorities.
    """
    won: tuple[set[Vertex], set[Vertex]] = (set(), set())
    strategy: tuple[dict[Vertex, Vertex], dict[Vertex, Vertex]] = ({}, {})
    while inside:
        top = max(game.priority[v] for v in inside)
        player = top % 2
        opponent = 1 - player
        tops = {v for v in inside if game.priority[v] == top}
        attracted, attract = attractor(game, inside, tops, player)
        sub_won, sub_strategy = zielonka(game, inside - attracted)
        if not sub_won[opponent]:
            won[player].update(inside)
            strategy[player].update(sub_strategy[player])
            strategy[player].update(attract)
            for vertex in tops:
                if game.owner[vertex] == player:
                    strategy[player][vertex] = next(t for t in game.successors[vertex] if t in inside)
            return won, strategy
        lost, attract = attractor(game, inside, sub_won[opponent], opponent)
        won[opponent].update(lost)
        strategy[opponent].update({v: t for v, t in sub_strategy[opponent].items() if v in sub_won[opponent]})
        strategy[opponent].update(attract)
        inside = inside - lost
    return won, strategy


# ---------------------------------------------------------------- strategy extraction


def extract_automaton(
    game: Game, parity: ParityGame, strategy: dict[Vertex, Vertex], starts: Sequence[int]
) -> Automaton:
    """Unfold sys's parity strategy from the initial states into an automaton (one state per vertex)."""
    spec = game.spec
    ids: dict[Vertex, int] = {}
    order: list[Vertex] = []

    def number(vertex: Vertex) -> int:
        if vertex not in ids:
            ids[vertex] = len(order)
            order.append(vertex)
        return ids[vertex]

    initial = tuple(number(("env", s, 0, 0, 0)) for s in starts)
    states: list[State] = []
    while len(states) < len(order):
        vertex = order[len(states)]
        _, s, _, k, _ = vertex
        assert isinstance(s, int) and isinstance(k, int)
        successors = []
        for choice in parity.successors[vertex]:
            if choice == WIN:
                continue
            target = strategy[choice]
            assert target[0] == "env", f"the strategy loses at {choice}"
            successors.append(number(target))
        states.append(State(len(states), game.states[s], k, tuple(successors)))
    return Automaton(
        spec.inputs,
        spec.outputs,
        tuple(gr1.show(c.formula) for c in spec.sys_liveness) or ("true",),
        initial,
        tuple(states),
        spec.initial,
    )
