"""Extract an explicit strategy (an `Automaton`) from the GR(1) fixpoint's iterates.

In: the `Encoding`, the `Fixpoint` (Z and each goal's Y and X iterates) and the initial semantics. Out: the
reachable part of a Mealy strategy whose states are (valuation, goal j), numbered breadth-first from the
initial states in lexicographic order. For each admissible next input the system move is, by priority:
reach goal j inside Z (then advance j, skipping goals that hold on the same transition), move to the
lowest Y rank below the current one, or stay in the X of an assumption i it falsifies. Ties prefer
keeping the outputs, then the region, then 0 per output bit.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable, Sequence
from itertools import product

from backends.automaton import Automaton, State
from backends.solver.encoding import BDD, Encoding, Function, primed
from backends.solver.fixpoint import Fixpoint, GoalIterates
from compiler import gr1

Valuation = tuple[bool, ...]


def extract_strategy(
    encoding: Encoding,
    fixpoint: Fixpoint,
    semantics: gr1.Initial,
    goals: tuple[str, ...],
    region_bits: tuple[str, ...] = (),
) -> Automaton:
    """Return the strategy automaton from every initial state the semantics requires."""
    moves = _Moves(encoding, fixpoint, region_bits)
    index: dict[tuple[Valuation, int], int] = {}
    found: list[tuple[Valuation, int]] = []
    successors: list[tuple[int, ...]] = []

    def number(key: tuple[Valuation, int]) -> int:
        if key not in index:
            index[key] = len(found)
            found.append(key)
        return index[key]

    initial = tuple(number((values, 0)) for values in _initial_valuations(encoding, fixpoint.z, semantics))
    queue = deque(initial)
    while queue:
        values, goal = found[queue.popleft()]
        ids = []
        for next_values, next_goal in moves.successors(values, goal):
            key = (next_values, next_goal)
            is_new = key not in index
            ids.append(number(key))
            if is_new:
                queue.append(index[key])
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
            raise AssertionError(semantics)
    return sorted(_valuations(bdd, chosen, encoding.variables))


def _valuations(bdd: BDD, u: Function, names: Sequence[str]) -> Iterable[Valuation]:
    """Yield every valuation of `names` inside u (CUDD's cube generator; free variables expanded here)."""
    support = bdd.support(u)
    free = [k for k, name in enumerate(names) if name not in support]
    for assignment in bdd._pick_iter(u, care_vars=support):
        values = [assignment.get(name, False) for name in names]
        if not free:
            yield tuple(values)
            continue
        for bits in product((False, True), repeat=len(free)):
            for k, bit in zip(free, bits, strict=True):
                values[k] = bit
            yield tuple(values)


def prefer_zero(bdd: BDD, u: Function, names: Sequence[str]) -> Function:
    """Return u with each of `names` in turn set to 0 wherever the others (so far) allow it."""
    for name in names:
        zero = u & ~bdd.var(name)
        u = zero | (u & ~bdd.exist(names, zero))
    return u


def prefer(bdd: BDD, u: Function, preferred: Function, names: Sequence[str]) -> Function:
    """Return the part of u inside `preferred` wherever some choice of `names` allows it, else u."""
    inside = u & preferred
    return inside | (u & ~bdd.exist(names, inside))


class _Moves:
    """The system's move from a state, symbolically for all next inputs at once."""

    def __init__(self, encoding: Encoding, fixpoint: Fixpoint, region_bits: tuple[str, ...]) -> None:
        self.encoding = encoding
        self.bdd = encoding.bdd
        self.goals: tuple[GoalIterates, ...] = fixpoint.goals
        self.z_next = encoding.prime(fixpoint.z)
        # primed Y and X iterates, computed on first use
        self.y_next: dict[tuple[int, int], Function] = {}
        self.x_next: dict[tuple[int, int, int], Function] = {}
        self.next_inputs = encoding.primed_inputs
        self.next_outputs = encoding.primed_outputs
        self.next_names = self.next_inputs + self.next_outputs
        self.next_region = tuple(primed(bit) for bit in region_bits)
        self.region_bits = region_bits

    def successors(self, values: Valuation, goal: int) -> list[tuple[Valuation, int]]:
        """Return (next valuation, next goal) for each admissible next input, in lexicographic order."""
        bdd, encoding = self.bdd, self.encoding
        now = dict(zip(encoding.variables, values, strict=True))
        admissible = _conjoin_cofactors(bdd, encoding.env_safety.parts, now)
        if admissible == bdd.false:
            return []
        allowed = _conjoin_cofactors(bdd, encoding.sys_safety.parts, now) & admissible
        reach = allowed & bdd.let(now, encoding.sys_liveness[goal]) & self.z_next
        choice = self._by_priority(allowed, reach, now, goal)
        assert bdd.exist(self.next_outputs, choice) == admissible, "a state outside the winning region"
        choice = self._prefer_steady(choice, now)
        choice = prefer_zero(bdd, choice, self.next_outputs)
        result = []
        for part, next_goal in self._split_by_next_goal(choice & ~reach, choice & reach, now, goal):
            result.extend((values, next_goal) for values in _valuations(bdd, part, self.next_names))
        return sorted(result)

    def _split_by_next_goal(
        self, staying: Function, reaching: Function, now: dict[str, bool], goal: int
    ) -> list[tuple[Function, int]]:
        """Split the chosen moves by the goal pursued next: reaching goal j advances past j and past
        every following goal that holds on the same transition (a full wrap comes back to j)."""
        bdd, liveness = self.bdd, self.encoding.sys_liveness
        parts = [(staying, goal)]
        for step in range(1, len(liveness)):
            following = (goal + step) % len(liveness)
            holds = bdd.let(now, liveness[following])
            parts.append((reaching & ~holds, following))
            reaching &= holds
        parts.append((reaching, (goal + len(liveness)) % len(liveness)))
        return [(part, next_goal) for part, next_goal in parts if part != bdd.false]

    def _by_priority(self, allowed: Function, reach: Function, now: dict[str, bool], goal: int) -> Function:
        bdd = self.bdd
        iterates = self.goals[goal]
        rank = _rank(bdd, iterates.y, now)
        choice = reach
        covered = bdd.exist(self.next_outputs, choice)
        if rank > 0:
            # any lower layer makes progress; then narrow each input's choice to the lowest layer it reaches
            lower = allowed & self._y_next(goal, rank - 1) & ~covered
            progress = bdd.exist(self.next_outputs, lower)
            for layer in range(rank - 2, -1, -1):
                closer = lower & self._y_next(goal, layer)
                reaches = bdd.exist(self.next_outputs, closer)
                if reaches == bdd.false:
                    break  # layers shrink: no lower one is reachable either
                lower = closer | (lower & ~reaches)
            choice |= lower
            covered |= progress
        # no progress possible for some inputs: stay in the X of the first assumption that holds here
        for i, x in enumerate(iterates.x[rank]):
            if bdd.let(now, x) == bdd.true:
                not_assumption = ~bdd.let(now, self.encoding.env_liveness[i])
                choice |= allowed & not_assumption & self._x_next(goal, rank, i) & ~covered
                break
        return choice

    def _prefer_steady(self, choice: Function, now: dict[str, bool]) -> Function:
        """Prefer keeping all outputs, then the region, to avoid wobbling."""
        bdd, encoding = self.bdd, self.encoding
        same = bdd.cube({primed(name): now[name] for name in encoding.outputs})
        choice = prefer(bdd, choice, same, self.next_outputs)
        if self.region_bits:
            same_region = bdd.cube({primed(bit): now[bit] for bit in self.region_bits})
            choice = prefer(bdd, choice, same_region, self.next_outputs)
        return choice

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


def _conjoin_cofactors(bdd: BDD, parts: Sequence[Function], now: dict[str, bool]) -> Function:
    result = bdd.true
    for part in parts:
        result &= bdd.let(now, part)
    return result


def _rank(bdd: BDD, layers: Sequence[Function], now: dict[str, bool]) -> int:
    """Return the first layer holding the state (layers grow), by binary search."""
    low, high = 0, len(layers) - 1
    assert bdd.let(now, layers[high]) == bdd.true, "a state outside the goal's attractor"
    while low < high:
        middle = (low + high) // 2
        if bdd.let(now, layers[middle]) == bdd.true:
            high = middle
        else:
            low = middle + 1
    return low
