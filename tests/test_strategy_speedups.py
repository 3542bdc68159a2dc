"""The strategy extraction's shortcuts give exactly what the plain definitions give.

`backends/solver/strategy.py` computes each state's move symbolically for all next inputs, then breaks
ties per input (a walk over the output bits instead of `prefer_zero` on the whole move set), memoizes
cofactors on the values of each BDD's support, tests membership by a conjunction with the state's
cube, and groups inputs that agree on the bits the moves depend on. Here each helper is compared with
the definition it replaces, on seeded random BDDs, and whole automata with a reference extraction (the
previous, fully symbolic one, kept below) on seeded random games, a grid and region bits.
"""

from __future__ import annotations

import random
from collections import deque
from collections.abc import Iterable, Sequence
from itertools import product

import pytest

from bench.grid import grid_spec
from hindsight.backends.automaton import Automaton, State
from hindsight.backends.solver import Realizable, solve
from hindsight.backends.solver import strategy as fast
from hindsight.backends.solver.encoding import BDD, Encoding, Function, encode_spec, primed
from hindsight.backends.solver.fixpoint import Fixpoint, solve_game
from hindsight.compiler import gr1
from tests.games import Shape, seeded_specs

Valuation = tuple[bool, ...]

# ---------------------------------------------------------------- the definitions replaced


def prefer_zero_definition(bdd: BDD, u: Function, names: Sequence[str]) -> Function:
    for name in names:
        zero = u & ~bdd.var(name)
        u = zero | (u & ~bdd.exist(names, zero))
    return u


def valuations(bdd: BDD, u: Function, names: Sequence[str]) -> Iterable[Valuation]:
    support = bdd.support(u)
    free = [k for k, name in enumerate(names) if name not in support]
    for assignment in bdd._pick_iter(u, care_vars=support):
        values = [assignment.get(name, False) for name in names]
        for bits in product((False, True), repeat=len(free)):
            for k, bit in zip(free, bits, strict=True):
                values[k] = bit
            yield tuple(values)


class ReferenceMoves:
    """The extraction as it was before the shortcuts: every step on BDDs over all next inputs."""

    def __init__(self, encoding: Encoding, fixpoint: Fixpoint, region_bits: tuple[str, ...]) -> None:
        self.encoding, self.bdd, self.goals = encoding, encoding.bdd, fixpoint.goals
        self.z_next = encoding.prime(fixpoint.z)
        self.next_outputs = encoding.primed_outputs
        self.next_names = encoding.primed_inputs + encoding.primed_outputs
        self.region_bits = region_bits

    def successors(self, values: Valuation, goal: int) -> list[tuple[Valuation, int]]:
        bdd, encoding = self.bdd, self.encoding
        now = dict(zip(encoding.variables, values, strict=True))
        admissible = bdd.true
        for part in encoding.env_safety.parts:
            admissible &= bdd.let(now, part)
        if admissible == bdd.false:
            return []
        allowed = admissible
        for part in encoding.sys_safety.parts:
            allowed &= bdd.let(now, part)
        reach = allowed & bdd.let(now, encoding.sys_liveness[goal]) & self.z_next
        choice = self._by_priority(allowed, reach, now, goal)
        assert bdd.exist(self.next_outputs, choice) == admissible
        same = bdd.cube({primed(name): now[name] for name in encoding.outputs})
        choice = fast.prefer(bdd, choice, same, self.next_outputs)
        if self.region_bits:
            same_region = bdd.cube({primed(bit): now[bit] for bit in self.region_bits})
            choice = fast.prefer(bdd, choice, same_region, self.next_outputs)
        choice = prefer_zero_definition(bdd, choice, self.next_outputs)
        liveness = encoding.sys_liveness
        parts = [(choice & ~reach, goal)]
        reaching = choice & reach
        for step in range(1, len(liveness)):
            following = (goal + step) % len(liveness)
            holds = bdd.let(now, liveness[following])
            parts.append((reaching & ~holds, following))
            reaching &= holds
        parts.append((reaching, goal))
        return sorted(
            (next_values, next_goal)
            for part, next_goal in parts
            for next_values in valuations(bdd, part, self.next_names)
        )

    def _by_priority(self, allowed: Function, reach: Function, now: dict[str, bool], goal: int) -> Function:
        bdd, encoding, iterates = self.bdd, self.encoding, self.goals[goal]
        rank = next(r for r, layer in enumerate(iterates.y) if bdd.let(now, layer) == bdd.true)
        choice, covered = reach, bdd.exist(self.next_outputs, reach)
        if rank > 0:
            lower = allowed & encoding.prime(iterates.y[rank - 1]) & ~covered
            progress = bdd.exist(self.next_outputs, lower)
            for layer in range(rank - 2, -1, -1):
                closer = lower & encoding.prime(iterates.y[layer])
                lower = closer | (lower & ~bdd.exist(self.next_outputs, closer))
            choice |= lower
            covered |= progress
        for i, x in enumerate(iterates.x[rank]):
            if bdd.let(now, x) == bdd.true:
                not_assumption = ~bdd.let(now, encoding.env_liveness[i])
                choice |= allowed & not_assumption & encoding.prime(iterates.x[rank][i]) & ~covered
                break
        return choice


def reference_extraction(
    encoding: Encoding, fixpoint: Fixpoint, semantics: gr1.Initial, region_bits: tuple[str, ...] = ()
) -> Automaton:
    bdd = encoding.bdd
    moves = ReferenceMoves(encoding, fixpoint, region_bits)
    chosen = encoding.env_init & encoding.sys_init
    if semantics == "standard":
        chosen = prefer_zero_definition(bdd, chosen & fixpoint.z, encoding.outputs)
    index: dict[tuple[Valuation, int], int] = {}
    found: list[tuple[Valuation, int]] = []
    for values in sorted(valuations(bdd, chosen, encoding.variables)):
        index[(values, 0)] = len(found)
        found.append((values, 0))
    initial = tuple(range(len(found)))
    queue, successors = deque(initial), []
    while queue:
        ids = []
        for key in moves.successors(*found[queue.popleft()]):
            if key not in index:
                index[key] = len(found)
                found.append(key)
                queue.append(index[key])
            ids.append(index[key])
        successors.append(tuple(ids))
    states = tuple(
        State(id=k, values=values, goal=goal, successors=successors[k])
        for k, (values, goal) in enumerate(found)
    )
    goals = tuple(str(j) for j in range(len(encoding.sys_liveness)))
    return Automaton(
        inputs=encoding.inputs,
        outputs=encoding.outputs,
        goals=goals,
        initial=initial,
        states=states,
        semantics=semantics,
    )


# ---------------------------------------------------------------- random BDDs


def random_function(bdd: BDD, names: Sequence[str], chooser: random.Random) -> Function:
    """Return a random function of some of `names`: a union of random cubes (sometimes TRUE or FALSE)."""
    match chooser.randrange(12):
        case 0:
            return bdd.false
        case 1:
            return bdd.true
        case _:
            u = bdd.false
            for _ in range(chooser.randrange(1, 8)):
                mentioned = chooser.sample(list(names), chooser.randrange(len(names) + 1))
                u |= bdd.cube({name: chooser.random() < 0.5 for name in mentioned})
            return u


def fresh_bdd(names: Sequence[str]) -> BDD:
    bdd = BDD()
    bdd.declare(*names)
    return bdd


def test_prefer_zero_equals_its_definition() -> None:
    names = [f"v{k}" for k in range(7)]
    bdd = fresh_bdd(names)
    chooser = random.Random(1)
    for _ in range(600):
        u = random_function(bdd, names, chooser)
        preferred = chooser.sample(names, chooser.randrange(len(names) + 1))
        assert fast.prefer_zero(bdd, u, preferred) == prefer_zero_definition(bdd, u, preferred)


def test_prefer_zero_keeps_the_least_valuation_per_other_valuation() -> None:
    names = [f"v{k}" for k in range(5)]
    bdd = fresh_bdd(names)
    chooser = random.Random(2)
    for _ in range(200):
        u = random_function(bdd, names, chooser)
        preferred = names[1:4]
        kept = set(valuations(bdd, fast.prefer_zero(bdd, u, preferred), names))
        inside = set(valuations(bdd, u, names))
        for others in {(v[0], v[4]) for v in inside}:
            options = [v for v in inside if (v[0], v[4]) == others]
            assert [v for v in kept if (v[0], v[4]) == others] == [min(options, key=lambda v: v[1:4])]


def test_cofactors_equal_let_on_the_whole_valuation() -> None:
    variables = ("a", "b", "c", "d")
    names = [*variables, *(primed(v) for v in variables)]
    bdd = fresh_bdd(names)
    chooser = random.Random(3)
    for _ in range(200):
        u = random_function(bdd, names, chooser)
        cofactor = fast._Cofactor(bdd, u, variables)
        for values in product((False, True), repeat=len(variables)):
            assert cofactor.at(values) == bdd.let(dict(zip(variables, values, strict=True)), u)
        assert len(cofactor.memo) == 2 ** len(set(cofactor.names))


# ---------------------------------------------------------------- on solved games


def solved(spec: gr1.Spec) -> tuple[Encoding, Fixpoint]:
    encoding = encode_spec(spec)
    fixpoint = solve_game(encoding)
    assert isinstance(fixpoint, Fixpoint)
    return encoding, fixpoint


def realizable_games(seed: int, count: int, shape: Shape) -> Iterable[gr1.Spec]:
    for _, spec in seeded_specs(seed, count, shape):
        result = solve(spec, strategy=False)
        if isinstance(result, Realizable):
            yield spec


def test_membership_by_the_state_cube_equals_let() -> None:
    spec = grid_spec(4, 4, "standard")
    encoding, fixpoint = solved(spec)
    bdd, moves = encoding.bdd, fast._Moves(encoding, fixpoint, ())
    sets = [layer for goal in fixpoint.goals for layer in goal.y] + [fixpoint.z, encoding.sys_init]
    relation = encoding.sys_safety.parts[0]  # mentions next variables: tested by `let`
    chooser = random.Random(4)
    for _ in range(100):
        values = tuple(chooser.random() < 0.5 for _ in encoding.variables)
        now = dict(zip(encoding.variables, values, strict=True))
        here = moves._state_cube(values)
        assert here == bdd.cube(now)
        for u in [*sets, relation]:
            assert moves._holds(u, here, values) == (bdd.let(now, u) == bdd.true)


def test_the_tie_break_per_input_equals_prefer_then_prefer_zero() -> None:
    shape = Shape(max_inputs=3, max_outputs=4)
    checked = 0
    for seed, spec in enumerate(realizable_games(500, 40, shape)):
        encoding, fixpoint = solved(spec)
        bdd = encoding.bdd
        region_bits = encoding.outputs[:2]
        moves = fast._Moves(encoding, fixpoint, region_bits)
        next_inputs, next_outputs = encoding.primed_inputs, encoding.primed_outputs
        next_names = next_inputs + next_outputs
        chooser = random.Random(seed)
        for _ in range(10):
            values = tuple(chooser.random() < 0.5 for _ in encoding.variables)
            now = dict(zip(encoding.variables, values, strict=True))
            choice = random_function(bdd, next_names, chooser)
            tie_break = fast._TieBreak(moves, choice, values, find_fixed=chooser.random() < 0.5)
            same = bdd.cube({primed(name): now[name] for name in encoding.outputs})
            same_region = bdd.cube({primed(bit): now[bit] for bit in region_bits})
            kept = fast.prefer(bdd, fast.prefer(bdd, choice, same, next_outputs), same_region, next_outputs)
            kept = prefer_zero_definition(bdd, kept, next_outputs)
            for inputs in product((False, True), repeat=len(next_inputs)):
                cube = bdd.cube(dict(zip(next_inputs, inputs, strict=True)))
                if choice & cube == bdd.false:
                    with pytest.raises(AssertionError, match="outside the winning region"):
                        tie_break.move(cube)
                    continue
                move, outputs = tie_break.move(cube)
                assert move == kept & cube
                assert [inputs + outputs] == list(valuations(bdd, move, next_names))
                checked += 1
    assert checked > 300


@pytest.mark.parametrize(("group_inputs", "symbolic_inputs"), [(1, 1000), (1000, 1000), (1000, 1)])
def test_random_games_give_the_reference_automata(group_inputs: int, symbolic_inputs: int) -> None:
    compared = 0
    for spec in realizable_games(900, 120, Shape(max_inputs=4, max_outputs=3)):
        encoding, fixpoint = solved(spec)
        regions = encoding.outputs[:1] if compared % 2 else ()
        goals = tuple(str(j) for j in range(len(encoding.sys_liveness)))
        automaton = fast.extract_strategy(
            encoding,
            fixpoint,
            spec.initial,
            goals,
            regions,
            group_inputs=group_inputs,
            symbolic_inputs=symbolic_inputs,
        )
        assert automaton == reference_extraction(encoding, fixpoint, spec.initial, regions)
        compared += 1
    assert compared > 40


@pytest.mark.parametrize(("group_inputs", "symbolic_inputs"), [(1, 1000), (fast.GROUP_INPUTS, 1000), (1, 1)])
def test_a_grid_gives_the_reference_automaton(group_inputs: int, symbolic_inputs: int) -> None:
    spec = grid_spec(4, 4, "standard")
    encoding, fixpoint = solved(spec)
    goals = tuple(str(j) for j in range(len(encoding.sys_liveness)))
    regions = encoding.outputs[:2]  # the robot's row bits, as if they named a region
    automaton = fast.extract_strategy(
        encoding,
        fixpoint,
        "standard",
        goals,
        regions,
        group_inputs=group_inputs,
        symbolic_inputs=symbolic_inputs,
    )
    assert automaton == reference_extraction(encoding, fixpoint, "standard", regions)
    assert len(automaton.states) > 100
