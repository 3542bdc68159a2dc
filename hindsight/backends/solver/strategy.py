"""Extract an explicit strategy (an `Automaton`) from the GR(1) fixpoint's iterates.

In: the `Encoding`, the `Fixpoint` (Z and each goal's Y and X iterates) and the initial semantics. Out: the
reachable part of a Mealy strategy whose states are (valuation, goal j), numbered breadth-first from the
initial states in lexicographic order. For each admissible next input the system move is, by priority:
reach goal j inside Z (then advance j, skipping goals that hold on the same transition), move to the
lowest Y rank below the current one, or stay in the X of an assumption i it falsifies. Ties prefer
keeping the outputs, then the region, then 0 per output bit.

The priorities are computed symbolically for all next inputs at once; the ties are then broken per
admissible next input (one successor each), which reads the successor off directly instead of
enumerating the chosen moves, once per group of inputs that agree on the bits the moves depend on.
Cofactors by the current valuation are memoized on the values of the variables each BDD depends on
(docs/solver.md, "Modules"; tests/test_strategy_speedups.py checks each shortcut against its definition).
"""

from __future__ import annotations

import gc
from collections import deque
from collections.abc import Callable, Iterable, Sequence
from itertools import product
from operator import itemgetter
from typing import TypeVar, assert_never

from hindsight.backends.automaton import Automaton, State
from hindsight.backends.solver import capi, engine
from hindsight.backends.solver.encoding import BDD, Encoding, Function, primed
from hindsight.backends.solver.fixpoint import Fixpoint, GoalIterates
from hindsight.backends.solver.limits import Watch
from hindsight.compiler import gr1

Valuation = tuple[bool, ...]
T = TypeVar("T")

GROUP_INPUTS = 8  # from this many admissible next inputs on, inputs with the same successor are grouped
SYMBOLIC_INPUTS = 64  # from this many on, the tie-break runs on all inputs at once (_successors_symbolic)


def extract_strategy(
    encoding: Encoding,
    fixpoint: Fixpoint,
    semantics: gr1.Initial,
    goals: tuple[str, ...],
    region_bits: tuple[str, ...] = (),
    *,
    group_inputs: int = GROUP_INPUTS,
    symbolic_inputs: int = SYMBOLIC_INPUTS,
    watch: Watch | None = None,
) -> Automaton:
    """Return the strategy automaton from every initial state the semantics requires.

    `group_inputs` only chooses how the same moves are computed (tests set it to exercise both ways);
    `watch` is told how many states were found (limits and progress, limits.py).
    """
    # millions of small tuples and no reference cycles: Python's cyclic collector would traverse them
    # again and again (a fifth of cinderella 14x6's extraction), so it pauses here
    collecting = gc.isenabled()
    gc.disable()
    try:
        return _extract(
            encoding, fixpoint, semantics, goals, region_bits, group_inputs, symbolic_inputs, watch
        )
    finally:
        if collecting:
            gc.enable()


def _extract(
    encoding: Encoding,
    fixpoint: Fixpoint,
    semantics: gr1.Initial,
    goals: tuple[str, ...],
    region_bits: tuple[str, ...],
    group_inputs: int,
    symbolic_inputs: int,
    watch: Watch | None,
) -> Automaton:
    moves = _Moves(encoding, fixpoint, region_bits, group_inputs, symbolic_inputs)
    index: dict[tuple[Valuation, int], int] = {}
    found: list[tuple[Valuation, int]] = []
    successors: list[tuple[int, ...]] = []

    def number(key: tuple[Valuation, int]) -> int:
        if key not in index:
            index[key] = len(found)
            found.append(key)
        return index[key]

    initial = tuple(number((values, 0)) for values in _initial_valuations(encoding, fixpoint.z, semantics))
    # the watch is told of every state found: it stops at once past a state budget, and looks at the
    # clock and the memory every STATE_CHECK states
    if watch is not None:
        watch.strategy(len(found))
    queue = deque(initial)
    while queue:
        values, goal = found[queue.popleft()]
        ids = []
        for key in moves.successors(values, goal):
            k = index.get(key)
            if k is None:
                k = index[key] = len(found)
                found.append(key)
                queue.append(k)
                if watch is not None:
                    watch.strategy(k + 1)
            ids.append(k)
        successors.append(tuple(ids))
    states = tuple(
        State(id=k, values=values, goal=goal, successors=successors[k])
        for k, (values, goal) in enumerate(found)
    )
    return Automaton(
        inputs=encoding.inputs,
        outputs=encoding.outputs,
        goals=goals,
        initial=initial,
        states=states,
        semantics=semantics,
    )


def _initial_valuations(encoding: Encoding, z: Function, semantics: gr1.Initial) -> list[Valuation]:
    """Return the initial valuations in lexicographic order (first variable most significant, 0 first)."""
    bdd = encoding.bdd
    match semantics:
        case "robotics":
            # the robot does not choose where it starts: every state allowed by both inits
            chosen = encoding.env_init & encoding.sys_init
        case "standard":
            # for each input valuation the environment may start in, one winning output valuation
            chosen = prefer_zero(bdd, encoding.env_init & encoding.sys_init & z, encoding.outputs)
        case _:
            assert_never(semantics)
    return sorted(_valuations(bdd, chosen, encoding.variables))


def _valuations(bdd: BDD, u: Function, names: Sequence[str]) -> Iterable[Valuation]:
    """Yield every valuation of `names` inside u (CUDD's cube generator, via `engine`; free variables
    expanded here)."""
    support = bdd.support(u)
    free = [k for k, name in enumerate(names) if name not in support]
    for assignment in engine.pick_iter(bdd, u, support):
        values = [assignment.get(name, False) for name in names]
        if not free:
            yield tuple(values)
            continue
        for bits in product((False, True), repeat=len(free)):
            for k, bit in zip(free, bits, strict=True):
                values[k] = bit
            yield tuple(values)


def prefer_zero(bdd: BDD, u: Function, names: Sequence[str]) -> Function:
    """Return u with each of `names` in turn set to 0 wherever the others (so far) allow it.

    For each valuation of the other variables this keeps the lexicographically least valuation of
    `names` (in their order, 0 first) inside u. A name u does not depend on is simply set to 0 (the
    support only grows by names already handled, and setting a free name commutes with the later
    steps), and a step where u already fixes the name changes nothing.
    """
    support = bdd.support(u)
    free = {name: False for name in names if name not in support}
    for name in names:
        if name in free:
            continue
        zero = u & ~bdd.var(name)
        if zero == u or zero == bdd.false:
            continue  # the name is 0 everywhere in u, or 1 everywhere: nothing to prefer
        u = zero | (u & ~bdd.exist(names, zero))
    return u & bdd.cube(free) if free else u


def prefer(bdd: BDD, u: Function, preferred: Function, names: Sequence[str]) -> Function:
    """Return the part of u inside `preferred` wherever some choice of `names` allows it, else u."""
    inside = u & preferred
    return inside | (u & ~bdd.exist(names, inside))


class _Cofactor:
    """A BDD cofactored by current valuations, memoized on the values of the variables it depends on."""

    __slots__ = ("bdd", "memo", "names", "project", "u")

    def __init__(self, bdd: BDD, u: Function, variables: Sequence[str]) -> None:
        support = bdd.support(u)
        positions = [k for k, name in enumerate(variables) if name in support]
        self.bdd, self.u = bdd, u
        self.names = tuple(variables[k] for k in positions)
        self.project = _projection(positions)
        self.memo: dict[tuple[bool, ...], Function] = {}

    def at(self, values: Valuation) -> Function:
        """Return u with the current variables set as in `values` (a valuation of `variables`)."""
        key = self.project(values)
        result = self.memo.get(key)
        if result is None:
            result = self.bdd.let(dict(zip(self.names, key, strict=True)), self.u) if key else self.u
            self.memo[key] = result
        return result


def _projection(positions: Sequence[int]) -> Callable[[Sequence[T]], tuple[T, ...]]:
    """Return the function picking `positions` out of a valuation (or a CUDD cube), as a tuple."""
    if len(positions) == 0:
        return lambda values: ()
    if len(positions) == 1:
        (position,) = positions
        return lambda values: (values[position],)
    return itemgetter(*positions)


class _Moves:
    """The system's move from a state, symbolically for all next inputs at once."""

    def __init__(
        self,
        encoding: Encoding,
        fixpoint: Fixpoint,
        region_bits: tuple[str, ...],
        group_inputs: int = GROUP_INPUTS,
        symbolic_inputs: int = SYMBOLIC_INPUTS,
    ) -> None:
        bdd = encoding.bdd
        variables = encoding.variables
        self.encoding = encoding
        self.bdd = bdd
        self.goals: tuple[GoalIterates, ...] = fixpoint.goals
        self.z_next = encoding.prime(fixpoint.z)
        # primed Y and X iterates, computed on first use
        self.y_next: dict[tuple[int, int], Function] = {}
        self.x_next: dict[tuple[int, int, int], Function] = {}
        self.next_inputs = encoding.primed_inputs
        self.next_outputs = encoding.primed_outputs
        self.next_region = tuple(primed(bit) for bit in region_bits)
        self.region_bits = region_bits
        self.env_safety = tuple(_Cofactor(bdd, u, variables) for u in encoding.env_safety.parts)
        self.sys_safety = tuple(_Cofactor(bdd, u, variables) for u in encoding.sys_safety.parts)
        self.sys_liveness = tuple(_Cofactor(bdd, u, variables) for u in encoding.sys_liveness)
        self.env_liveness = tuple(_Cofactor(bdd, u, variables) for u in encoding.env_liveness)
        # the admissible next inputs (a BDD over x') as sorted valuations with their cubes
        self.inputs: dict[Function, tuple[tuple[Valuation, Function], ...]] = {}
        # the cubes "outputs unchanged" and "region unchanged" (over y'), per current output values
        n = len(encoding.inputs)
        self.outputs_of = _projection(range(n, len(variables)))
        self.region_of = _projection([variables.index(bit) for bit in region_bits])
        self.same: dict[tuple[bool, ...], Function] = {}
        self.same_region: dict[tuple[bool, ...], Function] = {}
        self.literals = tuple((~bdd.var(name), bdd.var(name)) for name in self.next_outputs)
        self.no_bits = [False] * len(self.literals)
        self.every_bit = tuple((k, zero, one) for k, (zero, one) in enumerate(self.literals))
        # whether each Y or X iterate is over current variables only (membership is then `cube & u != FALSE`)
        self.state_sets: dict[Function, bool] = {}
        self.supports: dict[Function, set[str]] = {}
        # cubes of the current inputs' and outputs' valuations
        self.input_cubes: dict[Valuation, Function] = {}
        self.output_cubes: dict[Valuation, Function] = {}
        self.false = bdd.false
        self.group_inputs = group_inputs
        self.symbolic_inputs = symbolic_inputs

    def successors(self, values: Valuation, goal: int) -> list[tuple[Valuation, int]]:
        """Return (next valuation, next goal) for each admissible next input, in lexicographic order."""
        bdd = self.bdd
        admissible = _conjoin(bdd, self.env_safety, values)
        if admissible == bdd.false:
            return []
        allowed = _conjoin(bdd, self.sys_safety, values) & admissible
        reach = allowed & self.sys_liveness[goal].at(values) & self.z_next
        here = self._state_cube(values)
        choice = self._by_priority(allowed, reach, values, here, goal)
        following = self._following(values, goal) if reach != bdd.false else []
        inputs_allowed = self._inputs(admissible)
        if len(inputs_allowed) >= self.symbolic_inputs:
            return self._successors_symbolic(inputs_allowed, choice, values, reach, following, goal)
        grouped = len(inputs_allowed) >= self.group_inputs
        tie_break = _TieBreak(self, choice, values, find_fixed=grouped)
        # in the order of the inputs, which is lexicographic: each input has exactly one successor
        if not grouped:
            result = []
            for inputs, cube in inputs_allowed:
                outputs, next_goal = self._successor(cube, tie_break, reach, following, goal)
                result.append((inputs + outputs, next_goal))
            return result
        # many inputs: the successor depends on an input only through the bits the moves depend on
        depends = bdd.support(choice) | bdd.support(reach)
        for holds in following:
            depends |= self._support(holds)
        project = _projection([k for k, name in enumerate(self.next_inputs) if name in depends])
        found: dict[tuple[bool, ...], tuple[tuple[bool, ...], int]] = {}
        result = []
        for inputs, cube in inputs_allowed:
            key = project(inputs)
            successor = found.get(key)
            if successor is None:
                successor = found[key] = self._successor(cube, tie_break, reach, following, goal)
            result.append((inputs + successor[0], successor[1]))
        return result

    def _successors_symbolic(
        self,
        inputs_allowed: tuple[tuple[Valuation, Function], ...],
        choice: Function,
        values: Valuation,
        reach: Function,
        following: list[Function],
        goal: int,
    ) -> list[tuple[Valuation, int]]:
        """The same successors as the per-input tie-break, for all next inputs at once (many inputs).

        The preferences (keep the outputs, keep the region, 0 per output bit) are applied to the
        whole choice as functions of x', which leaves one move per input; its moves are then read off
        the BDD (one enumeration), and so are the inputs whose move reaches the goal (and which
        following goals hold on it). Hundreds of inputs a state cost about as much as a few here,
        where the per-input walk costs one conjunction per output bit and input.
        """
        bdd, outputs = self.bdd, self.next_outputs
        steady = choice & self.same_cube(values)
        u = steady | (choice & ~bdd.exist(outputs, steady)) if steady != self.false else choice
        if self.region_bits:
            u = prefer(bdd, u, self.same_region_cube(values), outputs)
        u = prefer_zero(bdd, u, outputs)
        chosen = self._chosen(u)
        next_goal: dict[Valuation, int] = {}
        reached = u & reach
        if reached != self.false and following:
            wraps = len(self.sys_liveness)
            for step, holds in enumerate(following, 1):
                missed = reached & ~holds
                for inputs in _valuations(bdd, self._inputs_of(missed), self.next_inputs):
                    next_goal[inputs] = (goal + step) % wraps
                reached &= holds
                if reached == self.false:
                    break
        result = []
        for inputs, _ in inputs_allowed:
            # every admissible input has a move (choice lies inside admissible by construction)
            assert inputs in chosen, "a state outside the winning region"
            result.append((inputs + chosen[inputs], next_goal.get(inputs, goal)))
        return result

    def _chosen(self, u: Function) -> dict[Valuation, Valuation]:
        """Return the outputs of u's one move per next input (u is a function from x' to y')."""
        bdd, names = self.bdd, self.next_inputs + self.next_outputs
        found = capi.cubes(bdd, u)
        n = len(self.next_inputs)
        if found is None:  # no direct access to CUDD: dd's enumeration, the same valuations
            return {valuation[:n]: valuation[n:] for valuation in _valuations(bdd, u, names)}
        index = bdd._index_of_var
        input_bits = _projection([index[name] for name in self.next_inputs])
        output_bits = _projection([index[name] for name in self.next_outputs])
        chosen: dict[Valuation, Valuation] = {}
        seen: dict[tuple[int, ...], Valuation] = {}  # the outputs recur: convert each once
        for cube in found:
            raw = output_bits(cube)
            outputs = seen.get(raw)
            if outputs is None:
                assert 2 not in raw, "one move per input"
                outputs = seen[raw] = tuple(map(bool, raw))
            inputs = input_bits(cube)
            if 2 not in inputs:
                chosen[tuple(map(bool, inputs))] = outputs
                continue
            values = list(map(bool, inputs))
            free = [position for position, bit in enumerate(inputs) if bit == 2]
            for bits in product((False, True), repeat=len(free)):
                for position, bit in zip(free, bits, strict=True):
                    values[position] = bit
                chosen[tuple(values)] = outputs
        return chosen

    def _successor(
        self, cube: Function, tie_break: _TieBreak, reach: Function, following: list[Function], goal: int
    ) -> tuple[tuple[bool, ...], int]:
        """Return the outputs chosen for one next input (its cube) and the next goal."""
        move, outputs = tie_break.move(cube)
        if not following or move & reach == self.false:
            return outputs, goal
        # reaching goal j advances past j and past every following goal that holds on the same
        # transition (a full wrap comes back to j)
        for step, holds in enumerate(following, 1):
            if move & holds == self.false:
                return outputs, (goal + step) % len(self.sys_liveness)
        return outputs, goal

    def _following(self, values: Valuation, goal: int) -> list[Function]:
        """Return the cofactors by `values` of the goals after `goal`, in turn (wrapping around)."""
        liveness = self.sys_liveness
        return [liveness[(goal + step) % len(liveness)].at(values) for step in range(1, len(liveness))]

    def _support(self, u: Function) -> set[str]:
        """Return the variables u depends on (memoized: the goals' cofactors recur)."""
        support = self.supports.get(u)
        if support is None:
            support = self.supports[u] = self.bdd.support(u)
        return support

    def _inputs(self, admissible: Function) -> tuple[tuple[Valuation, Function], ...]:
        """Return the valuations of the next inputs inside `admissible`, sorted, with their cubes."""
        found = self.inputs.get(admissible)
        if found is None:
            bdd, names = self.bdd, self.next_inputs
            found = tuple(
                (inputs, bdd.cube(dict(zip(names, inputs, strict=True))))
                for inputs in sorted(_valuations(bdd, admissible, names))
            )
            self.inputs[admissible] = found
        return found

    def same_cube(self, values: Valuation) -> Function:
        """Return the cube over y' keeping every output of the current valuation."""
        key = self.outputs_of(values)
        cube = self.same.get(key)
        if cube is None:
            cube = self.same[key] = self.bdd.cube(dict(zip(self.next_outputs, key, strict=True)))
        return cube

    def same_region_cube(self, values: Valuation) -> Function:
        """Return the cube over the region bits' y' keeping the current region."""
        key = self.region_of(values)
        cube = self.same_region.get(key)
        if cube is None:
            cube = self.same_region[key] = self.bdd.cube(dict(zip(self.next_region, key, strict=True)))
        return cube

    def _state_cube(self, values: Valuation) -> Function:
        """Return the cube of a current valuation, as its inputs' cube & its outputs' (both memoized)."""
        n = len(self.encoding.inputs)
        return self._cube(self.input_cubes, self.encoding.inputs, values[:n]) & self._cube(
            self.output_cubes, self.encoding.outputs, values[n:]
        )

    def _cube(self, cubes: dict[Valuation, Function], names: Sequence[str], values: Valuation) -> Function:
        cube = cubes.get(values)
        if cube is None:
            cube = cubes[values] = self.bdd.cube(dict(zip(names, values, strict=True)))
        return cube

    def _holds(self, u: Function, here: Function, values: Valuation) -> bool:
        """Return whether the current state (`here`, its cube over x, y) is in the state set u."""
        is_state_set = self.state_sets.get(u)
        if is_state_set is None:
            is_state_set = self.state_sets[u] = self.bdd.support(u) <= set(self.encoding.variables)
        # dd's `<=` builds `u | ~here`; a conjunction with a cube only follows the cube's path
        if is_state_set:
            return bool((here & u) != self.false)
        return bool(self.bdd.let(dict(zip(self.encoding.variables, values, strict=True)), u) == self.bdd.true)

    def _by_priority(
        self,
        allowed: Function,
        reach: Function,
        values: Valuation,
        here: Function,
        goal: int,
    ) -> Function:
        bdd, false = self.bdd, self.false
        iterates = self.goals[goal]
        rank = self._rank(iterates.y, here, values)
        choice = reach
        covered = self._inputs_of(choice)
        if rank > 0:
            # any lower layer makes progress; then narrow each input's choice to the lowest layer it reaches
            lower = allowed & self._y_next(goal, rank - 1) & ~covered
            progress = self._inputs_of(lower)
            for layer in range(rank - 2, -1, -1):
                closer = lower & self._y_next(goal, layer)
                if closer == false:
                    break  # layers shrink: no lower one is reachable either
                lower = closer | (lower & ~bdd.exist(self.next_outputs, closer))
            choice |= lower
            covered |= progress
        # no progress possible for some inputs: stay in the X of the first assumption that holds here
        for i, x in enumerate(iterates.x[rank]):
            if self._holds(x, here, values):
                not_assumption = ~self.env_liveness[i].at(values)
                choice |= allowed & not_assumption & self._x_next(goal, rank, i) & ~covered
                break
        return choice

    def _inputs_of(self, moves: Function) -> Function:
        """Return the next inputs for which some move is in `moves` (exists y')."""
        return moves if moves == self.false else self.bdd.exist(self.next_outputs, moves)

    def _rank(self, layers: Sequence[Function], here: Function, values: Valuation) -> int:
        """Return the first layer holding the state (layers grow), by binary search."""
        low, high = 0, len(layers) - 1
        assert self._holds(layers[high], here, values), "a state outside the goal's attractor"
        while low < high:
            middle = (low + high) // 2
            if self._holds(layers[middle], here, values):
                high = middle
            else:
                low = middle + 1
        return low

    def _y_next(self, goal: int, rank: int) -> Function:
        key = (goal, rank)
        if key not in self.y_next:
            self.y_next[key] = self.encoding.prime(self.goals[goal].y[rank])
        return self.y_next[key]

    def _x_next(self, goal: int, rank: int, assumption: int) -> Function:
        key = (goal, rank, assumption)
        if key not in self.x_next:
            self.x_next[key] = self.encoding.prime(self.goals[goal].x[rank][assumption])
        return self.x_next[key]


class _TieBreak:
    """The tie-breaking of one state's chosen moves, applied to the moves for one next input at a time.

    Per next input (every input bit fixed), `prefer(u, same, outputs)` is u & same where that is not
    empty, else u, and `prefer_zero(u, outputs)` keeps the lexicographically least outputs: a walk over
    the output bits, 0 first. With `find_fixed` (many inputs), from the state's second walk on, bits
    that every chosen move fixes to one value keep it without a BDD operation (finding them costs two
    conjunctions per bit: on the grids, with at most 4 inputs a state, that did not pay).
    """

    __slots__ = ("bits", "choice", "false", "moves", "outputs", "same_region", "steady", "walk", "walks")

    def __init__(self, moves: _Moves, choice: Function, values: Valuation, *, find_fixed: bool) -> None:
        self.moves, self.choice = moves, choice
        self.false = moves.false
        self.outputs = moves.outputs_of(values)
        self.steady = choice & moves.same_cube(values)  # the moves keeping every output
        self.same_region = moves.same_region_cube(values) if moves.region_bits else None
        self.bits, self.walk = moves.no_bits, moves.every_bit
        self.walks = 0 if find_fixed else -1  # -1: walk every bit

    def move(self, cube: Function) -> tuple[Function, tuple[bool, ...]]:
        """Return the one move kept for a next input (its cube over x'), and its outputs."""
        false = self.false
        steady = self.steady & cube
        if steady != false:
            return steady, self.outputs
        u = self.choice & cube
        # every admissible input has a move (choice lies inside admissible by construction, so this is
        # exists y'. choice == admissible, checked input by input)
        assert u != false, "a state outside the winning region"
        if self.same_region is not None:
            steady = u & self.same_region
            if steady != false:
                u = steady
        if self.walks >= 0:
            self.walks += 1
        if self.walks == 2:
            self.bits, self.walk = self._fixed()
        bits = list(self.bits)
        for k, zero, one in self.walk:
            low = u & zero
            if low == false:
                u &= one
                bits[k] = True
            else:
                u = low
        return u, tuple(bits)

    def _fixed(self) -> tuple[list[bool], tuple[tuple[int, Function, Function], ...]]:
        """Return the output bits every chosen move fixes (the others 0), and the bits to walk."""
        moves, choice, false = self.moves, self.choice, self.false
        bits: list[bool] = []
        walk: list[tuple[int, Function, Function]] = []
        for k, (zero, one) in enumerate(moves.literals):
            bits.append(False)
            if choice & one == false:
                continue  # 0 in every chosen move
            if choice & zero == false:
                bits[k] = True  # 1 in every chosen move
                continue
            walk.append((k, zero, one))
        return bits, tuple(walk)


def _conjoin(bdd: BDD, parts: Sequence[_Cofactor], values: Valuation) -> Function:
    result = bdd.true
    for part in parts:
        result &= part.at(values)
    return result
