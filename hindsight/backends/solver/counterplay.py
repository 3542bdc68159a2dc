"""Counter-strategy play-outs: a short concrete run in which the environment defeats the robot.

In: a spec, its `ConjunctBdds` and an `Encoding` of the game the environment wins. Out: a `Playout`,
steps in sensors, region and actions. The environment plays a winning counter-strategy: to a deadlock
(the attractor of states where some input leaves the robot no legal move), or, for a goal, the dual
GR(1) fixpoint (W = mu W. OR_j nu V. AND_i mu U. epre((!J_j | W') & V' & (A_i | U'))), which keeps the
robot from goal j while meeting every assumption i in turn. The robot answers with a fixed legal move
that heads for the goal (or, in a safety game, just stays legal); the run ends in a deadlock or a loop.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Literal

from hindsight.backends.solver.diagnosis_core import Unit, UnitKey, removable_units, short_formula
from hindsight.backends.solver.diagnosis_game import (
    ConjunctBdds,
    coop,
    epre,
    least_layers,
    lost_starts,
    safety_iterates,
)
from hindsight.backends.solver.encoding import BDD, Encoding, Function, primed
from hindsight.backends.solver.strategy import prefer, prefer_zero
from hindsight.compiler import gr1

MAX_STEPS = 20  # a play-out longer than this is cut: a user reads it as a table
GOAL_TEXT_LIMIT = 80  # a goal without a sentence is named by its formula up to this length

Ending = Literal["deadlock", "loop", "cut", "no-start"]


@dataclass(frozen=True, slots=True)
class Step:
    """One step of a run: the state after the environment's and then the robot's move.

    A `stuck` step holds the environment's last input only: the robot had no legal answer to it
    (its outputs are repeated from the step before, not a move).
    """

    index: int
    sensors: tuple[str, ...]  # true inputs
    region: str | None
    actions: tuple[str, ...]  # true outputs that are not region bits
    note: str
    values: tuple[tuple[str, bool], ...]  # every variable, in declaration order
    stuck: bool = False


@dataclass(frozen=True, slots=True)
class Playout:
    """A run; with a loop, the last step is the state of step `loop_start` again (and so on forever)."""

    steps: tuple[Step, ...]
    ending: Ending
    loop_start: int | None
    goal: int | None  # the robot goal kept out of reach (goal play-outs)
    summary: str


# ---------------------------------------------------------------- words


def sentence_words(spec: gr1.Spec, conjunct: gr1.Conjunct, fallback: str) -> str:
    """Return a conjunct's sentence as `"text" (line n)`, or the fallback (a formula or a name)."""
    index = conjunct.provenance.sentence
    for sentence in spec.sentences:
        if sentence.index == index:
            return f'"{sentence.text}" (line {sentence.line})'
    return fallback


def goal_words(spec: gr1.Spec, part: Literal["env_liveness", "sys_liveness"], j: int) -> str:
    """Return how to name goal j of a liveness part to a user."""
    goals = spec.part(part)
    if j >= len(goals):
        return '"always true"'
    shown = short_formula(goals[j].formula, GOAL_TEXT_LIMIT)
    if shown is None or shown.endswith("..."):
        return sentence_words(
            spec, goals[j], f"{'robot' if part == 'sys_liveness' else 'environment'} goal {j}"
        )
    return sentence_words(spec, goals[j], f'"{shown}"')


def unit_words(unit: Unit) -> str:
    """Return a unit as `"text" (line n)`."""
    return f'"{unit.text}"' + (f" (line {unit.line})" if unit.line is not None else "")


# ---------------------------------------------------------------- concrete moves


class _Board:
    """Concrete states and moves, and the sentences that forbid a set of moves.

    Two encodings of one spec: `game`, the (core) game whose counter-strategy the environment plays,
    and `encoding`, the whole spec, whose rules the robot follows. The robot's legal moves are a subset
    of the game's, so an input that forces the game forces the run.
    """

    def __init__(
        self,
        spec: gr1.Spec,
        bdds: ConjunctBdds,
        game: Encoding,
        rules: Encoding | None = None,
        preferred: frozenset[UnitKey] = frozenset(),
    ) -> None:
        self.spec = spec
        self.bdd: BDD = game.bdd
        self.game = game
        self.encoding = rules if rules is not None else game
        encoding = self.encoding
        self.preferred = preferred  # keys of the units to blame first (the core's)
        self.next_inputs = encoding.primed_inputs
        self.next_outputs = encoding.primed_outputs
        units, _ = removable_units(spec)
        positions = {k for unit in units for part, k in unit.conjuncts if part == "sys_safety"}
        safety = bdds.parts["sys_safety"]
        self.fixed_safety = tuple(u for k, u in enumerate(safety) if k not in positions)
        self.units = tuple(
            (unit, tuple(safety[k] for part, k in unit.conjuncts if part == "sys_safety"))
            for unit in units
            if any(part == "sys_safety" for part, _ in unit.conjuncts)
        )
        self.region_bits = spec.regions.bits if spec.regions is not None else ()

    def env_moves(self, now: Mapping[str, bool]) -> Function:
        """Return the legal next inputs (over x')."""
        return cofactor_all(self.bdd, self.encoding.env_safety.parts, now)

    def robot_moves(self, now: Mapping[str, bool], inputs: Mapping[str, bool]) -> Function:
        """Return the legal next outputs (over y') after the environment chose `inputs` (primed names)."""
        return cofactor_all(self.bdd, self.encoding.sys_safety.parts, {**now, **inputs})

    def forcing(self, now: Mapping[str, bool], target: Function) -> Function:
        """Return the legal inputs after which every legal robot move lands in `target` (over x', y')."""
        bdd = self.bdd
        allowed = cofactor_all(bdd, self.game.sys_safety.parts, now)
        escape = bdd.exist(self.next_outputs, allowed & ~bdd.let(now, target))
        return self.env_moves(now) & ~escape

    def pick_inputs(self, now: Mapping[str, bool], moves: Function) -> dict[str, bool]:
        """Return one input move: keep the sensors if allowed, then prefer false."""
        bdd = self.bdd
        same = bdd.cube({primed(name): now[name] for name in self.encoding.inputs})
        moves = prefer_zero(bdd, prefer(bdd, moves, same, self.next_inputs), self.next_inputs)
        return _pick(bdd, moves, self.next_inputs)

    def pick_outputs(self, now: Mapping[str, bool], moves: Function) -> dict[str, bool]:
        """Return one output move: keep every output if allowed, then the region, then prefer false."""
        bdd = self.bdd
        outputs = self.encoding.outputs
        moves = prefer(bdd, moves, bdd.cube({primed(name): now[name] for name in outputs}), self.next_outputs)
        if self.region_bits:
            same_region = bdd.cube({primed(bit): now[bit] for bit in self.region_bits})
            moves = prefer(bdd, moves, same_region, self.next_outputs)
        return _pick(bdd, prefer_zero(bdd, moves, self.next_outputs), self.next_outputs)

    def blocking(
        self, now: Mapping[str, bool], inputs: Mapping[str, bool], moves: Function
    ) -> tuple[Unit, ...]:
        """Return a minimal set of sentences whose safety rules (with the map's) forbid all of `moves`."""
        bdd = self.bdd
        given = {**now, **inputs}
        base = bdd.let(given, moves)
        for u in self.fixed_safety:
            base &= bdd.let(given, u)
        if base == bdd.false:
            return ()
        rules = [(unit, cofactor_all(bdd, parts, given)) for unit, parts in self.units]
        return minimal_blame(bdd, base, rules, self.preferred)

    def step(self, index: int, values: Mapping[str, bool], note: str, *, stuck: bool = False) -> Step:
        """Return a step of the run in words: true sensors, the region, true actions."""
        spec = self.spec
        region = spec.regions.decode(values) if spec.regions is not None else None
        bits = set(self.region_bits)
        return Step(
            index=index,
            sensors=tuple(name for name in spec.inputs if values[name]),
            region=region,
            actions=tuple(name for name in spec.outputs if values[name] and name not in bits),
            note=note,
            values=tuple((v.name, values[v.name]) for v in spec.variables),
            stuck=stuck,
        )

    def start(self, losing: Function) -> dict[str, bool] | None:
        """Return a start the environment wins from, or None when the robot has no allowed start."""
        bdd, encoding = self.bdd, self.encoding
        starts = lost_starts(self.game, ~losing, self.spec.initial)
        if starts == bdd.false:
            return None
        inputs = _pick(
            bdd, prefer_zero(bdd, bdd.exist(encoding.outputs, starts), encoding.inputs), encoding.inputs
        )
        outputs = bdd.let(
            inputs, encoding.sys_init & (starts if self.spec.initial == "robotics" else bdd.true)
        )
        if outputs == bdd.false:
            return None
        return inputs | _pick(bdd, prefer_zero(bdd, outputs, encoding.outputs), encoding.outputs)

    def after(self, inputs: Mapping[str, bool], outputs: Mapping[str, bool]) -> dict[str, bool]:
        """Return the next state from primed input and output values."""
        return {name.removesuffix("'"): value for name, value in {**inputs, **outputs}.items()}

    def holds(self, u: Function, now: Mapping[str, bool], nxt: Mapping[str, bool]) -> bool:
        """Return whether a predicate over (current, next) holds on a concrete transition."""
        values = {**now, **{primed(name): value for name, value in nxt.items()}}
        return bool(self.bdd.let(values, u) == self.bdd.true)


def cofactor_all(bdd: BDD, parts: Sequence[Function], values: Mapping[str, bool]) -> Function:
    """The conjunction of `parts` with `values` substituted, stopping at the first false."""
    result = bdd.true
    for part in parts:
        result &= bdd.let(dict(values), part)
        if result == bdd.false:
            break
    return result


def _pick(bdd: BDD, u: Function, names: Sequence[str]) -> dict[str, bool]:
    assignment = bdd.pick(u, care_vars=set(names))
    assert assignment is not None, "picked from an empty set of moves"
    return {name: bool(assignment[name]) for name in names}


def _blocked_note(units: tuple[Unit, ...], what: str) -> str:
    if not units:
        return what
    verb = "forbid" if len(units) > 1 else "forbids"
    return f"{what}: {' and '.join(unit_words(unit) for unit in units)} {verb} it"


# ---------------------------------------------------------------- no start


def play_no_start(spec: gr1.Spec, bdds: ConjunctBdds, encoding: Encoding) -> Playout:
    """Return the one-step run of an initial input for which the robot has no allowed start."""
    board = _Board(spec, bdds, encoding)
    bdd = encoding.bdd
    inputs_lost = encoding.env_init & ~bdd.exist(encoding.outputs, encoding.sys_init)
    inputs = _pick(bdd, prefer_zero(bdd, inputs_lost, encoding.inputs), encoding.inputs)
    blamed = _init_blame(spec, bdds, inputs)
    values = inputs | {name: False for name in encoding.outputs}
    note = _blocked_note(blamed, "the robot has no start that its initial condition allows")
    step = board.step(0, values, note, stuck=True)
    return Playout(
        (step,), "no-start", None, None, "The environment starts so that no start is left for the robot."
    )


def _init_blame(spec: gr1.Spec, bdds: ConjunctBdds, inputs: Mapping[str, bool]) -> tuple[Unit, ...]:
    """Return a minimal set of sentences whose initial conditions exclude every start after `inputs`."""
    bdd = bdds.bdd
    units, _ = removable_units(spec)
    positions = {k for unit in units for part, k in unit.conjuncts if part == "sys_init"}
    base = bdd.true
    for k, u in enumerate(bdds.parts["sys_init"]):
        if k not in positions:
            base &= bdd.let(dict(inputs), u)
    rules = [
        (
            unit,
            cofactor_all(
                bdd, [bdds.parts["sys_init"][k] for p, k in unit.conjuncts if p == "sys_init"], inputs
            ),
        )
        for unit in units
        if any(p == "sys_init" for p, _ in unit.conjuncts)
    ]
    return minimal_blame(bdd, base, rules)


def minimal_blame(
    bdd: BDD,
    base: Function,
    rules: Sequence[tuple[Unit, Function]],
    preferred: frozenset[UnitKey] = frozenset(),
) -> tuple[Unit, ...]:
    """Return a minimal set of the rules whose conjunction with `base` is FALSE (all of them must be).

    Deletion, one rule at a time, latest first and the preferred (the core's) last, so that among
    several explanations the earliest sentences of the core are the ones kept.
    """
    chosen = list(range(len(rules)))
    order = sorted(reversed(range(len(rules))), key=lambda k: rules[k][0].key in preferred)
    for k in order:
        rest = base
        for other in chosen:
            if other != k:
                rest &= rules[other][1]
        if rest == bdd.false:
            chosen.remove(k)
    return tuple(rules[k][0] for k in chosen)


# ---------------------------------------------------------------- deadlock


def play_deadlock(
    spec: gr1.Spec,
    bdds: ConjunctBdds,
    game: Encoding,
    rules: Encoding | None = None,
    preferred: frozenset[UnitKey] = frozenset(),
) -> Playout:
    """Return a run in which the environment drives the robot into a state with no legal move.

    The environment plays the attractor of `game`; the robot follows `rules` (default: the game's).
    """
    board = _Board(spec, bdds, game, rules, preferred)
    encoding = board.encoding
    bdd = encoding.bdd
    # mu A. epre(A') from FALSE: the complements of the safety iterates (diagnosis_game.safety_iterates)
    attractor = tuple(~w for w in safety_iterates(bdds, game))
    now = board.start(attractor[-1])
    if now is None:
        return play_no_start(spec, bdds, encoding)
    steps = [board.step(0, now, f"start: {_deadlock_distance(_rank(bdd, attractor, now))}")]
    for index in range(1, MAX_STEPS + 1):
        rank = _rank(bdd, attractor, now)
        target = encoding.prime(attractor[rank - 1]) if rank > 0 else bdd.false
        inputs = board.pick_inputs(now, board.forcing(now, target))
        allowed = board.robot_moves(now, inputs)
        if allowed == bdd.false:
            blamed = board.blocking(now, inputs, bdd.true)
            note = _blocked_note(blamed, "the robot has no legal move")
            steps.append(board.step(index, now | board.after(inputs, {}), note, stuck=True))
            summary = "The environment drives the robot into a state where every move breaks a rule."
            return Playout(tuple(steps), "deadlock", None, None, summary)
        outputs = board.pick_outputs(now, allowed)
        now = board.after(inputs, outputs)
        steps.append(board.step(index, now, _deadlock_distance(_rank(bdd, attractor, now))))
    return Playout(
        tuple(steps), "cut", None, None, "The run is cut; the environment can go on to a deadlock."
    )


def _deadlock_distance(rank: int) -> str:
    if rank == 0:
        return "the environment's next input can leave the robot without a legal move"
    return f"the environment can leave the robot without a legal move in {rank + 1} steps"


def _rank(bdd: BDD, layers: Sequence[Function], now: Mapping[str, bool]) -> int:
    """Return the first of the growing layers that holds the state."""
    for rank, layer in enumerate(layers):
        if bdd.let(dict(now), layer) == bdd.true:
            return rank
    raise AssertionError("a state outside the environment's winning region")


# ---------------------------------------------------------------- goals


@dataclass(frozen=True, slots=True)
class CounterLayer:
    """W_k of the dual fixpoint; for each goal j its V and, per assumption i, the layers of mu U."""

    w: Function
    below: Function  # W_{k-1}
    goals: tuple[tuple[Function, tuple[tuple[Function, ...], ...]], ...]


def counter_fixpoint(
    encoding: Encoding, until: Callable[[Function], bool] | None = None
) -> tuple[CounterLayer, ...]:
    """Return the iterates of the environment's winning region W (the complement of the system's Z).

    With `until`, stop after the first layer W_k for which `until(W_k)` holds (the environment wins a
    start from W_k): a play of the counter-strategy from there never leaves W_k (from W_k it keeps the
    robot in V_kj or drops to W_(k-1)), so the layers above are never read.
    """
    bdd = encoding.bdd
    layers: list[CounterLayer] = []
    below = bdd.false
    while True:
        per_goal = []
        w = bdd.false
        for goal in encoding.sys_liveness:
            avoid = ~goal | encoding.prime(below)
            v = bdd.true
            while True:
                stay = avoid & encoding.prime(v)
                us = tuple(_attract(encoding, stay, assumption) for assumption in encoding.env_liveness)
                v_new = bdd.true
                for u_layers in us:
                    v_new &= u_layers[-1]
                if v_new == v:
                    break
                v = v_new
            per_goal.append((v, us))
            w |= v
        layers.append(CounterLayer(w, below, tuple(per_goal)))
        if w == below or (until is not None and until(w)):
            return tuple(layers)
        below = w


def _attract(encoding: Encoding, stay: Function, assumption: Function) -> tuple[Function, ...]:
    """Return the layers of mu U. epre(stay & (A_i | U'))."""
    return least_layers(lambda u: epre(encoding, stay & (assumption | encoding.prime(u))), encoding.bdd.false)


def play_goal(
    spec: gr1.Spec,
    bdds: ConjunctBdds,
    game: Encoding,
    goal: int,
    rules: Encoding | None = None,
    goal_numbers: Sequence[int] | None = None,
    preferred: frozenset[UnitKey] = frozenset(),
) -> Playout:
    """Return a run in which the environment keeps the robot from goal `goal` of `game` forever.

    The robot follows `rules` (default: the game's) and heads for that goal; `goal_numbers[j]` is the
    spec's number of the game's goal j (default: the same).
    """
    board = _Board(spec, bdds, game, rules, preferred)
    encoding = board.encoding
    numbers = list(goal_numbers) if goal_numbers is not None else list(range(len(game.sys_liveness)))
    bdd = encoding.bdd
    layers = counter_fixpoint(game)
    losing = layers[-1].w
    now = board.start(losing)
    if now is None:
        return play_no_start(spec, bdds, encoding)
    safe = safety_iterates(bdds, encoding)[-1]
    goal_bdd = game.sys_liveness[goal]
    closer = least_layers(lambda b: coop(encoding, goal_bdd) | coop(encoding, encoding.prime(b)), bdd.false)
    words = goal_words(spec, "sys_liveness", numbers[goal])
    steps = [board.step(0, now, "start")]
    seen: dict[tuple[tuple[bool, ...], int, int, int], int] = {}
    memory: tuple[int, int, int] | None = None  # (k, j, i)
    for index in range(1, MAX_STEPS + 2):
        k = _rank(bdd, [layer.w for layer in layers], now)
        layer = layers[k]
        if memory is None or memory[0] != k:
            j = goal if bdd.let(now, layer.goals[goal][0]) == bdd.true else _first_goal(bdd, layer, now)
            memory = (k, j, 0)
        k, j, i = memory
        config = (tuple(now[v.name] for v in spec.variables), k, j, i)
        if config in seen:
            start = seen[config]
            last = steps[-1]
            steps[-1] = replace(last, note=f"back to step {start}: {last.note}")
            summary = _loop_summary(spec, goal_words(spec, "sys_liveness", numbers[j]), start)
            return Playout(tuple(steps), "loop", start, numbers[j], summary)
        seen[config] = len(steps) - 1
        if index > MAX_STEPS:
            break
        v, us = layer.goals[j]
        stay = (~game.sys_liveness[j] | game.prime(layer.below)) & game.prime(v)
        u_layers = us[i]
        rank = _rank(bdd, u_layers, now)
        assumption = game.env_liveness[i]
        target = stay & (assumption | (game.prime(u_layers[rank - 1]) if rank > 0 else bdd.false))
        progress = _progress(board, now, goal_bdd, closer)
        inputs = board.pick_inputs(now, _spoiling(board, now, board.forcing(now, target), progress))
        allowed = board.robot_moves(now, inputs)
        if allowed == bdd.false:
            blamed = board.blocking(now, inputs, bdd.true)
            steps.append(
                board.step(
                    index,
                    now | board.after(inputs, {}),
                    _blocked_note(blamed, "the robot has no legal move"),
                    stuck=True,
                )
            )
            summary = (
                "The environment then leaves the robot no legal move: the run cannot go on to meet "
                f"{words} again and again."
            )
            return Playout(tuple(steps), "deadlock", None, numbers[goal], summary)
        outputs, note = _head_for(board, now, inputs, allowed, goal_bdd, safe, progress, words)
        after = board.after(inputs, outputs)
        if board.holds(assumption, now, after):
            memory = (k, j, (i + 1) % len(game.env_liveness))
        now = after
        steps.append(board.step(index, now, note))
    return Playout(
        tuple(steps[: MAX_STEPS + 1]),
        "cut",
        None,
        numbers[goal],
        f"The run is cut; the environment keeps the robot from {words} for as long as it plays.",
    )


def _first_goal(bdd: BDD, layer: CounterLayer, now: Mapping[str, bool]) -> int:
    for j, (v, _) in enumerate(layer.goals):
        if bdd.let(dict(now), v) == bdd.true:
            return j
    raise AssertionError("a state in W_k outside every V_kj")


def _progress(
    board: _Board, now: Mapping[str, bool], goal: Function, closer: Sequence[Function]
) -> Function | None:
    """Return the moves (over x', y') that meet the goal or get closer to it; None if it is out of reach."""
    bdd, encoding = board.bdd, board.encoding
    here = next((r for r, layer in enumerate(closer) if bdd.let(dict(now), layer) == bdd.true), None)
    if here is None:
        return None
    nearer = bdd.let(dict(now), encoding.prime(closer[here - 1])) if here > 0 else bdd.false
    return bdd.let(dict(now), goal) | nearer


def _spoiling(
    board: _Board, now: Mapping[str, bool], forcing: Function, progress: Function | None
) -> Function:
    """Narrow the environment's winning inputs: leave the robot a legal move, then block its progress.

    A goal is lost by a loop the robot cannot leave towards the goal; a deadlock only if no such input.
    """
    bdd = board.bdd
    allowed = cofactor_all(bdd, board.encoding.sys_safety.parts, now)
    moving = forcing & bdd.exist(board.next_outputs, allowed)
    if moving != bdd.false:
        forcing = moving
    if progress is not None:
        blocking = forcing & ~bdd.exist(board.next_outputs, allowed & progress)
        if blocking != bdd.false:
            forcing = blocking
    return forcing


def _head_for(
    board: _Board,
    now: Mapping[str, bool],
    inputs: Mapping[str, bool],
    allowed: Function,
    goal: Function,
    safe: Function,
    progress: Function | None,
    words: str,
) -> tuple[dict[str, bool], str]:
    """Return the robot's move: towards the goal the shortest way the rules allow, safe moves first."""
    bdd, encoding = board.bdd, board.encoding
    given = {**now, **inputs}
    safe_next = bdd.let(given, encoding.prime(safe))

    def choose(moves: Function) -> dict[str, bool]:
        return board.pick_outputs(now, moves & safe_next if moves & safe_next != bdd.false else moves)

    if progress is None:
        return choose(allowed), f"the robot cannot reach {words} from here, whatever the environment does"
    reach = bdd.let(given, goal)
    progress = bdd.let(dict(inputs), progress)
    if allowed & progress == bdd.false:
        blamed = board.blocking(now, inputs, progress)
        if not blamed:
            return choose(allowed), f"after this input no move brings the robot closer to {words}"
        return choose(allowed), _blocked_note(blamed, f"the robot cannot get closer to {words}")
    choice = choose(allowed & progress)
    if bdd.let(choice, reach) == bdd.true:
        return choice, f"the robot meets {words}"
    if bdd.let(choice, safe_next) != bdd.true:
        return choice, "the robot heads for its goal, into a place where the environment can trap it"
    return choice, "the robot heads for its goal"


def _loop_summary(spec: gr1.Spec, words: str, start: int) -> str:
    assumptions = [goal_words(spec, "env_liveness", i) for i in range(len(spec.env_liveness))]
    kept = f", while meeting {', '.join(assumptions)}" if assumptions else ""
    return f"Then the run repeats from step {start}: the robot never meets {words}{kept}."
