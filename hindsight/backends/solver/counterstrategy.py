"""The environment's winning strategy on an unrealizable spec, as an explicit automaton.

In: a `gr1.Spec` that the solver found unrealizable. Out: a `backends.counter_strategy.CounterStrategy`
(or None past `max_states` states): from each state the environment makes one move, and the successors
are every answer the robot's safety rules allow (or a deadlock state when there is none). The moves
follow the dual GR(1) fixpoint `counterplay.counter_fixpoint` with memory (j, i): keep the robot from goal
j in the lowest layer W_k holding the state, reach assumption i through the layers of mu U, then go on
to assumption i + 1. An input that leaves the robot no legal answer is taken whenever there is one.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from hindsight.backends.counter_strategy import (
    CounterState,
    CounterStrategy,
    emit_counter_json,
    emit_counter_slugs,
)
from hindsight.backends.solver.counterplay import CounterLayer, cofactor_all, counter_fixpoint
from hindsight.backends.solver.diagnosis_core import short_formula
from hindsight.backends.solver.encoding import BDD, Encoding, Function, encode_spec
from hindsight.backends.solver.strategy import prefer_zero
from hindsight.compiler import gr1

Values = tuple[bool, ...]
GOAL_TEXT_LIMIT = 120


class NotUnrealizable(ValueError):
    """The environment wins from no start: the spec is realizable."""


def write_counter_strategy(
    spec: gr1.Spec, path: Path, *, max_states: int | None = None
) -> CounterStrategy | None:
    """Extract the counter-strategy of an unrealizable spec and write it to `path` (`hindsight synth
    --counter-strategy FILE`): Hindsight's JSON when the name ends in `.json`, else slugs' text. Returns
    None, writing nothing, when it has more than `max_states` states; the file appears whole or not at all.
    """
    strategy = extract_counter_strategy(spec, max_states=max_states)
    if strategy is None:
        return None
    text = emit_counter_json(strategy) if path.suffix == ".json" else emit_counter_slugs(strategy)
    partial = path.with_name(f".{path.name}.partial")
    partial.write_text(text, encoding="utf-8")
    partial.replace(path)
    return strategy


def extract_counter_strategy(
    spec: gr1.Spec,
    *,
    max_states: int | None = None,
    max_moves: int | None = None,
    reorder: bool = True,
    early_exit: bool = True,
) -> CounterStrategy | None:
    """Return the environment's winning strategy, or None past `max_states` states or `max_moves` moves.

    The dual fixpoint stops at the first layer from which the environment wins a start (`early_exit`
    off: at its fixpoint); the strategy's plays never leave that layer (counterplay.counter_fixpoint).
    """
    encoding = encode_spec(spec, reorder=reorder)

    def lost(w: Function) -> bool:
        return bool(lost_start(encoding, w, spec.initial) != encoding.bdd.false)

    layers = counter_fixpoint(encoding, lost if early_exit else None)
    return _Builder(spec, encoding, layers).build(max_states, max_moves)


def lost_start(encoding: Encoding, losing: Function, semantics: gr1.Initial) -> Function:
    """Return the starts the environment wins from `losing`: states (robotics) or inputs (standard)."""
    bdd = encoding.bdd
    allowed = encoding.env_init & encoding.sys_init
    if semantics == "robotics":
        return allowed & losing
    return encoding.env_init & ~bdd.exist(encoding.outputs, allowed & ~losing)


@dataclass(frozen=True, slots=True)
class _Key:
    values: Values
    goal: int  # j, the robot goal kept out of reach
    assumption: int  # i, the environment goal to meet next
    deadlock: bool


class _Builder:
    """Breadth-first unfolding of the environment's strategy from its starts."""

    def __init__(self, spec: gr1.Spec, encoding: Encoding, layers: Sequence[CounterLayer]) -> None:
        self.spec = spec
        self.encoding = encoding
        self.bdd: BDD = encoding.bdd
        self.layers = layers
        self.variables = encoding.variables
        self.next_inputs = encoding.primed_inputs
        self.next_outputs = encoding.primed_outputs
        self.width = len(encoding.inputs)
        self.w_layers = tuple(layer.w for layer in layers)
        self.w_ranks: dict[Values, int] = {}  # a valuation's lowest layer W_k, asked again and again
        self.first_goals: dict[Values, int] = {}  # ... and the first goal j whose V_kj holds it

    # ------------------------------------------------------------ the unfolding

    def build(self, max_states: int | None, max_moves: int | None = None) -> CounterStrategy | None:
        keys: list[_Key] = []
        numbers: dict[_Key, int] = {}
        successors: list[tuple[int, ...]] = []

        def number(key: _Key) -> int:
            if key not in numbers:
                numbers[key] = len(keys)
                keys.append(key)
                queue.append(key)
            return numbers[key]

        queue: deque[_Key] = deque()
        initial = tuple(number(key) for key in self._starts())
        moves = 0
        while queue:
            if max_states is not None and len(keys) > max_states:
                return None
            if max_moves is not None and moves > max_moves:
                return None
            key = queue.popleft()
            successors.append(tuple(number(target) for target in self._successors(key)))
            moves += len(successors[-1])
        if max_states is not None and len(keys) > max_states:
            return None
        if max_moves is not None and moves > max_moves:
            return None
        states = tuple(
            CounterState(k, key.values, (key.assumption, key.goal), successors[k], key.deadlock)
            for k, key in enumerate(keys)
        )
        return CounterStrategy(
            inputs=self.encoding.inputs,
            outputs=self.encoding.outputs,
            env_goals=_describe(self.spec, "env_liveness"),
            sys_goals=_describe(self.spec, "sys_liveness"),
            initial=initial,
            states=states,
            semantics=self.spec.initial,
        )

    def _starts(self) -> list[_Key]:
        """Return one start the environment wins (robotics), or every robot answer to one initial input."""
        bdd, encoding = self.bdd, self.encoding
        losing = self.layers[-1].w
        inputs, outputs = encoding.inputs, encoding.outputs
        if self.spec.initial == "robotics":
            starts = lost_start(encoding, losing, "robotics")
            if starts == bdd.false:
                raise NotUnrealizable("every start allowed by both initial conditions is won by the robot")
            start = _pick(bdd, prefer_zero(bdd, starts, self.variables), self.variables)
            return [self._normalized(start, None, 0)]
        allowed = encoding.env_init & encoding.sys_init
        lost = lost_start(encoding, losing, "standard")
        if lost == bdd.false:
            raise NotUnrealizable("the robot has a winning start for every initial input")
        chosen = _pick(bdd, prefer_zero(bdd, bdd.exist(outputs, lost), inputs), inputs)
        answers = sorted(_assignments(bdd, bdd.let(_named(inputs, chosen), allowed), outputs))
        if not answers:
            return [_Key(chosen + (False,) * len(outputs), 0, 0, True)]
        return [self._normalized(chosen + answer, None, 0) for answer in answers]

    def _successors(self, key: _Key) -> list[_Key]:
        """Return the environment's move from a state, answered by every legal robot move."""
        if key.deadlock:
            return []
        bdd, encoding = self.bdd, self.encoding
        now = _named(self.variables, key.values)
        allowed = cofactor_all(bdd, encoding.sys_safety.parts, now)  # over x', y'
        env = cofactor_all(bdd, encoding.env_safety.parts, now)  # over x'
        deadlocking = env & ~bdd.exist(self.next_outputs, allowed)
        if deadlocking != bdd.false:
            move = _pick(bdd, prefer_zero(bdd, deadlocking, self.next_inputs), self.next_inputs)
            outputs = key.values[self.width :]
            return [_Key(move + outputs, key.goal, key.assumption, True)]
        k = self._w_rank(key.values, now)
        layer = self.layers[k]
        kept, u_layers = layer.goals[key.goal]  # V_kj: where the environment keeps the robot from goal j
        stay = (~encoding.sys_liveness[key.goal] | encoding.prime(layer.below)) & encoding.prime(kept)
        steps = u_layers[key.assumption]
        r = self._rank(steps, now)
        closer = encoding.prime(steps[r - 1]) if r > 0 else bdd.false
        assumption = encoding.env_liveness[key.assumption]
        target = bdd.let(now, stay & (assumption | closer))
        forcing = env & ~bdd.exist(self.next_outputs, allowed & ~target)
        if forcing == bdd.false:
            raise AssertionError("a state in the environment's winning region without a forcing move")
        move = _pick(bdd, prefer_zero(bdd, forcing, self.next_inputs), self.next_inputs)
        answers = sorted(
            _assignments(bdd, bdd.let(_named(self.next_inputs, move), allowed), self.next_outputs)
        )
        met = bdd.let(now, assumption)
        result = []
        for answer in answers:
            after = move + answer
            reached = bdd.let(_named(self.next_inputs + self.next_outputs, after), met) == bdd.true
            i = (key.assumption + 1) % len(encoding.env_liveness) if reached else key.assumption
            result.append(self._normalized(after, (k, key.goal), i))
        return result

    def _normalized(self, values: Values, memory: tuple[int, int] | None, assumption: int) -> _Key:
        """Return a state's key; entering a lower layer W_k (or starting) picks its first goal and i = 0."""
        now = _named(self.variables, values)
        k = self._w_rank(values, now)
        if memory is not None and memory[0] == k:
            return _Key(values, memory[1], assumption, False)
        if values not in self.first_goals:
            self.first_goals[values] = next(
                j
                for j, (kept, _) in enumerate(self.layers[k].goals)
                if self.bdd.let(now, kept) == self.bdd.true
            )
        return _Key(values, self.first_goals[values], 0, False)

    def _w_rank(self, values: Values, now: Mapping[str, bool]) -> int:
        if values not in self.w_ranks:
            self.w_ranks[values] = self._rank(self.w_layers, now)
        return self.w_ranks[values]

    def _rank(self, layers: Sequence[Function], now: Mapping[str, bool]) -> int:
        """Return the first of growing layers that holds the state."""
        for rank, layer in enumerate(layers):
            if self.bdd.let(dict(now), layer) == self.bdd.true:
                return rank
        raise AssertionError("a state outside the environment's winning region")


# ---------------------------------------------------------------- helpers


def _named(names: Sequence[str], values: Values) -> dict[str, bool]:
    return dict(zip(names, values, strict=True))


def _pick(bdd: BDD, u: Function, names: Sequence[str]) -> Values:
    assignment = bdd.pick(u, care_vars=set(names))
    assert assignment is not None, "picked from an empty set"
    return tuple(bool(assignment[name]) for name in names)


def _assignments(bdd: BDD, u: Function, names: Sequence[str]) -> Iterator[Values]:
    """Yield every valuation of `names` in u (a predicate over them alone)."""
    for assignment in bdd.pick_iter(u, care_vars=set(names)):
        yield tuple(bool(assignment[name]) for name in names)


def _describe(spec: gr1.Spec, part: gr1.Part) -> tuple[str, ...]:
    """Return each goal's sentence, else its formula when short, else its part and position."""
    goals = spec.part(part)
    if not goals:
        return ("true",)
    word = "environment" if part == "env_liveness" else "system"
    texts = {sentence.index: sentence.text for sentence in spec.sentences}
    described = []
    for k, conjunct in enumerate(goals):
        sentence = conjunct.provenance.sentence
        shown = short_formula(conjunct.formula, GOAL_TEXT_LIMIT)
        if sentence is not None and sentence in texts:
            described.append(texts[sentence])
        elif shown is not None and not shown.endswith("..."):
            described.append(shown)
        else:
            described.append(f"{word} liveness {k}")
    return tuple(described)


__all__ = ["NotUnrealizable", "extract_counter_strategy", "write_counter_strategy"]
