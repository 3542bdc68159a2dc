"""The GR(1) fixpoint of Piterman, Pnueli and Sa'ar (2006) and Bloem et al. (2012), with transition goals.

In: an `Encoding`. Out: the winning set Z and, for each system goal j, its iterates Y[r] and X[r][i]
(which the strategy reads), or `Lost` once an initial state is lost (realizability-only early exit).

    Z = nu Z. AND_j mu Y. OR_i nu X. cpre((J_j & Z') | Y' | (!A_i & X'))

where J_j (goal j) and A_i (assumption i) hold on a pair (current, next), and
cpre(T) = forall x'. env_safety -> exists y'. sys_safety & T, as two partitioned and_exists passes;
sys_safety's conjuncts without y' leave the first pass as the invariant I = forall x'. env_safety ->
B, computed once (encoding.system_game): cpre(T) = I & forall x'. env_safety -> exists y'. rest & T.
Fixpoint recycling: Z only shrinks, so every X of the previous Z iteration bounds the new one from
above and is where the new nu X starts. As exists distributes over |, the system's moves into
(J_j & Z') | Y' are computed once per Y step and shared by every assumption's X steps, each of which
then needs only exists y'. sys_safety & !A_i & X' (grids 1.3x faster; docs/solver.md).
A goal J_j that is TRUE needs one Y step per Z iteration: Y_1 contains cpre(Z'), which contains the
winning region (a winning region is closed under cpre), so Z & Y_1 stays above it and the Z iteration
reaches the same greatest fixpoint (moving_obstacle's safety games: one cpre per Z iteration, not two).
Reordering: CUDD's dynamic sifting runs through the first Z iteration, where the relation's first
products are built; from the second on, sifting runs at the start of a Y step once the live nodes have
grown `SIFT_GROWTH` times since the last, and dynamic sifting waits for `DYNAMIC_GROWTH` times the
step's live nodes (dynamic sifting inside a cpre sifts its intermediate products: 149 of moving_obstacle
64x64_27glitches' 211 CPU seconds; docs/decisions/0106-sifting-between-steps.md). When a cpre still
reaches that net, its products dominate, and CUDD's dynamic sifting is back for the rest of the
fixpoint (cinderella: n6c1_29_by_10 224 s between steps, 46 s so; decisions/0112).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import assert_never

from hindsight.backends.solver import capi
from hindsight.backends.solver.encoding import BDD, Encoding, Function, exists_conjunction
from hindsight.backends.solver.limits import Watch
from hindsight.compiler import gr1

SIFT_GROWTH = 2.0  # from the second Z iteration on, sift before a Y step once the live nodes doubled
DYNAMIC_GROWTH = 16  # ... and dynamic sifting waits for this many times the live nodes at the step's start


@dataclass(frozen=True, slots=True)
class GoalIterates:
    """The iterates of goal j: y[r] is Y after r + 1 steps; x[r][i] is assumption i's nu X at rank r."""

    y: tuple[Function, ...]
    x: tuple[tuple[Function, ...], ...]


@dataclass(frozen=True, slots=True)
class Statistics:
    """How much work the fixpoint did."""

    z_iterations: int = 0
    cpre_calls: int = 0


@dataclass(frozen=True, slots=True)
class Fixpoint:
    """The winning region Z and, per goal, the iterates a strategy is read from."""

    z: Function
    goals: tuple[GoalIterates, ...]
    statistics: Statistics = field(default_factory=Statistics)


@dataclass(frozen=True, slots=True)
class Lost:
    """The winning set no longer covers the initial states; `z` is the Z iterate that showed it."""

    z: Function
    statistics: Statistics = field(default_factory=Statistics)


class _Counter:
    """The cpre calls so far, and where the fixpoint is (for the limits and the progress report)."""

    __slots__ = ("calls", "goal", "goals", "sifting", "watch", "z_iteration")

    def __init__(self, watch: Watch | None, goals: int) -> None:
        self.calls = 0
        self.sifting: _Sifting | None = None
        self.watch = watch
        self.z_iteration = self.goal = 0
        self.goals = goals

    def note(self) -> None:
        """Let the watch see where the fixpoint is (a new Z iteration or goal)."""
        if self.watch is not None:
            self.watch.fixpoint(self.z_iteration, self.goal, self.goals, self.calls)

    def tick(self) -> None:
        """Count one cpre call (and let the watch check the limits)."""
        self.calls += 1
        if self.watch is not None:
            self.watch.fixpoint(self.z_iteration, self.goal, self.goals, self.calls)


class _Sifting:
    """Where the fixpoint reorders: CUDD's dynamic sifting in Z iteration 1; from the second, sifting
    at the start of a Y step once the live nodes have grown `SIFT_GROWTH` times since the last, and
    dynamic sifting only past `DYNAMIC_GROWTH` times the step's live nodes. Once that net catches a
    cpre (its products grew 16-fold over the step's start: they, not the iterates, are what the order
    must suit), CUDD's dynamic sifting takes over for the rest of the fixpoint."""

    __slots__ = ("bdd", "last", "on", "seen")

    def __init__(self, bdd: BDD) -> None:
        self.bdd = bdd
        self.on = False
        self.last = self.seen = 0

    def start(self) -> None:
        """Called before Z iteration 2: from here on, sifting between steps."""
        self.last = capi.live_nodes(self.bdd)
        # only where dynamic sifting is on through capi (CUDD, plain sifting): else nothing changes
        self.on = capi.next_reordering(self.bdd, int(DYNAMIC_GROWTH * self.last))
        self.seen = capi.reorderings(self.bdd)

    def step(self) -> None:
        """Called before each Y step."""
        if not self.on:
            return
        if capi.reorderings(self.bdd) > self.seen:  # the net caught the last step's cpre
            self.restore()
            return
        live = capi.live_nodes(self.bdd)
        if live > SIFT_GROWTH * self.last:
            capi.sift(self.bdd)
            self.last = live = capi.live_nodes(self.bdd)
        capi.next_reordering(self.bdd, int(DYNAMIC_GROWTH * live))
        self.seen = capi.reorderings(self.bdd)

    def restore(self) -> None:
        """Give dynamic sifting back CUDD's own threshold (twice the live nodes)."""
        if self.on:
            capi.next_reordering(self.bdd, max(capi.FIRST_REORDERING, 2 * capi.live_nodes(self.bdd)))
            self.on = False


def cpre(encoding: Encoding, target: Function) -> Function:
    """Return the states from which the system forces a transition into `target` (over current, next)."""
    return forced(encoding, system_moves(encoding, target))


def system_moves(encoding: Encoding, target: Function) -> Function:
    """Return exists y'. sys_moves & target: the (x, y, x') where some robot move reaches `target`, as
    far as sys_safety's conjuncts over y' tell (the others are `forced`'s invariant)."""
    return exists_conjunction(encoding.bdd, encoding.sys_moves, target)


def forced(encoding: Encoding, moves: Function) -> Function:
    """Return I & forall x'. env_safety -> moves: the states where every environment move has an answer
    (I: encoding.sys_invariant, sys_safety's conjuncts without y' forced alike)."""
    answered = ~exists_conjunction(encoding.bdd, encoding.env_safety, ~moves)
    return answered & encoding.sys_invariant


def solve_game(
    encoding: Encoding,
    *,
    lost: Callable[[Function], bool] | None = None,
    recycle: bool = True,
    sift_between: bool = True,
    watch: Watch | None = None,
) -> Fixpoint | Lost:
    """Compute Z; with `lost`, stop as soon as `lost(Z)` says an initial state is no longer winning.

    `watch` (limits.py) is told of every cpre call and raises `LimitExceeded` once a limit is passed.
    With `sift_between`, dynamic reordering (where it is on) gives way to sifting between Y steps from
    the second Z iteration on, and gets its usual threshold back before returning.
    """
    sifting = _Sifting(encoding.bdd)
    try:
        return _solve_game(encoding, lost, recycle, sifting if sift_between else None, watch)
    finally:
        sifting.restore()


def _solve_game(
    encoding: Encoding,
    lost: Callable[[Function], bool] | None,
    recycle: bool,
    sifting: _Sifting | None,
    watch: Watch | None,
) -> Fixpoint | Lost:
    bdd = encoding.bdd
    counter = _Counter(watch, len(encoding.sys_liveness))
    z = bdd.true
    previous: list[GoalIterates | None] = [None] * len(encoding.sys_liveness)
    z_iterations = 0
    while True:
        z_iterations += 1
        if sifting is not None and z_iterations == 2:
            sifting.start()
            counter.sifting = sifting
        counter.z_iteration = z_iterations
        z_old = z
        goals: list[GoalIterates] = []
        for j, goal in enumerate(encoding.sys_liveness):
            counter.goal = j
            counter.note()
            iterates = reach_goal(encoding, goal, z, previous[j] if recycle else None, counter)
            goals.append(iterates)
            z &= iterates.y[-1]
            if lost is not None and lost(z):
                return Lost(z, Statistics(z_iterations, counter.calls))
        previous = list(goals)
        if z == z_old:
            return Fixpoint(z, tuple(goals), Statistics(z_iterations, counter.calls))


def reach_goal(
    encoding: Encoding,
    goal: Function,
    z: Function,
    previous: GoalIterates | None,
    counter: _Counter,
) -> GoalIterates:
    """Return mu Y. OR_i nu X. cpre((J_j & Z') | Y' | (!A_i & X')) with its iterates.

    The iteration stops as soon as Y covers Z: the caller keeps only Z & Y, and the strategy never
    leaves Y's iterates so far (it moves down the ranks, stays in an X, or reaches J_j & Z'). A TRUE
    goal stops after one step: Y_1 already contains the winning region (the module's docstring), and
    on the last Z iteration it covers Z anyway.
    """
    bdd = encoding.bdd
    safety = goal == bdd.true
    goal_in_z = goal & encoding.prime(z)
    y = bdd.false
    ys: list[Function] = []
    xs: list[tuple[Function, ...]] = []
    r = 0
    while True:
        if counter.sifting is not None:
            counter.sifting.step()
        # the robot's moves into (J_j & Z') | Y', the same for every assumption's X and X step
        reach_moves = system_moves(encoding, goal_in_z | encoding.prime(y))
        x_rank: list[Function] = []
        y_new = y
        for i, assumption in enumerate(encoding.env_liveness):
            start = bdd.true if previous is None else previous.x[min(r, len(previous.x) - 1)][i]
            x = avoid_assumption(encoding, reach_moves, y, ~assumption, start, counter)
            x_rank.append(x)
            y_new |= x
        ys.append(y_new)
        xs.append(tuple(x_rank))
        r += 1
        if y_new == y or z <= y_new or safety:
            return GoalIterates(tuple(ys), tuple(xs))
        y = y_new


def avoid_assumption(
    encoding: Encoding,
    reach_moves: Function,
    y: Function,
    not_assumption: Function,
    start: Function,
    counter: _Counter,
) -> Function:
    """Return nu X. cpre(reach | (!A_i & X')), iterating down from `start` (an upper bound).

    `reach_moves` is exists y'. sys_safety & reach, which does not change while X does: as exists
    distributes over |, each step needs only exists y'. sys_safety & !A_i & X'. The result contains Y
    (Y' is inside `reach`), so an iterate inside Y is the result.
    """
    if not_assumption == encoding.bdd.false:
        # A_i is TRUE (no environment goal): nothing to stay in, so X is cpre(reach) in one step (the
        # loop below would compute the same step a second time to see it stable)
        counter.tick()
        x = forced(encoding, reach_moves)
        return y if x != start and x <= y else x
    x = start
    while True:
        counter.tick()
        stay_moves = system_moves(encoding, not_assumption & encoding.prime(x))
        x_new = forced(encoding, reach_moves | stay_moves)
        if x_new == x:
            return x
        if x_new <= y:
            return y
        x = x_new


def initially_winning(encoding: Encoding, z: Function, semantics: gr1.Initial) -> bool:
    """Return whether every initial state is winning under robotics or standard semantics."""
    bdd = encoding.bdd
    match semantics:
        case "robotics":
            return bool((encoding.env_init & encoding.sys_init & ~z) == bdd.false)
        case "standard":
            some_output = bdd.exist(encoding.outputs, ~encoding.env_init | (encoding.sys_init & z))
            return bool(bdd.forall(encoding.inputs, some_output) == bdd.true)
        case _:
            assert_never(semantics)
