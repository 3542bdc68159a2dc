"""The BDD side of diagnosis: every conjunct translated once, sub-games built from any selection of them.

In: a `gr1.Spec`. Out: `ConjunctBdds` (one manager, one BDD per conjunct of each part) whose `encoding`
builds the solver's `Encoding` for a chosen subset of conjuncts, so that the core search and the category
checks solve many related games without translating a formula twice; plus the predecessors they use:
cpre (the system forces), epre (the environment forces), coop (the two together can), and `lost_starts`.
Encodings and safety iterates are memoised per selection: the category, the core ranking and the run
ask about the same few games.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

from hindsight.backends.solver import capi, engine
from hindsight.backends.solver.encoding import (
    BDD,
    CLUSTER_NODES,
    Encoding,
    Function,
    declaration_order,
    exists_conjunction,
    partition,
    primed,
    system_game,
    translate,
)
from hindsight.backends.solver.fixpoint import Lost, cpre, solve_game
from hindsight.compiler import gr1

# Which conjuncts of each part a sub-game keeps: part name -> indices into that part.
Selection = Mapping[gr1.Part, frozenset[int]]
SelectionKey = tuple[tuple[gr1.Part, frozenset[int]], ...]


def selection_key(keep: Selection) -> SelectionKey:
    """Return a hashable form of a selection (parts in order, absent parts as empty)."""
    return tuple((part, frozenset(keep.get(part, frozenset()))) for part in gr1.PARTS)


@dataclass(frozen=True, slots=True)
class ConjunctBdds:
    """One BDD manager holding each conjunct of a spec, by part and position."""

    spec: gr1.Spec
    bdd: BDD
    parts: Mapping[gr1.Part, tuple[Function, ...]]
    primer: Callable[[Function], Function]  # every variable <-> its primed copy
    encodings: dict[tuple[SelectionKey, int | None], Encoding] = field(default_factory=dict)
    safety: dict[int, tuple[Encoding, list[Function]]] = field(default_factory=dict)  # by id(encoding)
    categories: dict[int, tuple[Encoding, tuple[str, int | None]]] = field(default_factory=dict)

    def everything(self) -> dict[gr1.Part, frozenset[int]]:
        """Return the selection that keeps every conjunct."""
        return {part: frozenset(range(len(self.parts[part]))) for part in gr1.PARTS}

    def encoding(
        self, keep: Selection, *, goals: int | None = None, memo: bool = True, within: Function | None = None
    ) -> Encoding:
        """Return the encoding of the kept conjuncts; with `goals`, only the first that many system goals.

        With `memo`, the same selection gives the same encoding (and its memoised iterates) again. With
        `within`, the robot's safety also keeps the next state inside it: when `within` holds the game's
        winning region Z, that changes nothing of Z (a winning strategy never leaves Z) and the fixpoint
        starts from below `within` instead of from TRUE.
        """
        if not memo or within is not None:
            return self._encoding(keep, goals, within)
        key = (selection_key(keep), goals)
        if key not in self.encodings:
            self.encodings[key] = self._encoding(keep, goals)
        return self.encodings[key]

    def _encoding(self, keep: Selection, goals: int | None, within: Function | None = None) -> Encoding:
        bdd = self.bdd

        def chosen(part: gr1.Part) -> list[Function]:
            return [u for k, u in enumerate(self.parts[part]) if k in keep.get(part, frozenset())]

        def conjoin(part: gr1.Part) -> Function:
            result = bdd.true
            for u in chosen(part):
                result &= u
            return result

        def safety_parts(part: gr1.Part) -> list[Function]:
            parts = chosen(part)
            if part == "sys_safety" and within is not None:
                parts.append(self.primer(within))
            if any(u == bdd.false for u in parts):
                parts = [bdd.false]
            return [u for u in parts if u != bdd.true]

        spec = self.spec
        sys_goals = tuple(chosen("sys_liveness"))
        if goals is not None:
            sys_goals = sys_goals[:goals]
        env_primed = tuple(primed(name) for name in spec.inputs)
        sys_primed = tuple(primed(name) for name in spec.outputs)
        env_safety = partition(bdd, safety_parts("env_safety"), env_primed, CLUSTER_NODES)
        sys_parts = safety_parts("sys_safety")
        sys_safety = partition(bdd, sys_parts, sys_primed, CLUSTER_NODES)
        sys_moves, sys_invariant = system_game(
            bdd, env_safety, sys_safety, sys_parts, sys_primed, CLUSTER_NODES
        )
        return Encoding(
            bdd=bdd,
            inputs=spec.inputs,
            outputs=spec.outputs,
            env_init=conjoin("env_init"),
            sys_init=conjoin("sys_init"),
            env_safety=env_safety,
            sys_safety=sys_safety,
            env_liveness=tuple(chosen("env_liveness")) or (bdd.true,),
            sys_liveness=sys_goals or (bdd.true,),
            primer=self.primer,
            sys_moves=sys_moves,
            sys_invariant=sys_invariant,
        )


def translate_conjuncts(spec: gr1.Spec, *, reorder: bool = True, static_order: bool = True) -> ConjunctBdds:
    """Translate every conjunct of a spec into one fresh manager (each variable beside its primed copy),
    declared in the solver's order (`encoding.declaration_order`); from the support order each x and x'
    form a CUDD group, as in the solver's manager (`encoding.encode_spec`: moving_obstacle 2-3x faster)."""
    bdd = engine.new_manager(len(spec.variables))
    bdd.configure(reordering=False)
    group = static_order and hasattr(bdd, "group")  # dd.autoref has no groups
    for name in declaration_order(spec, static_order):
        bdd.declare(name, primed(name))
        if group:  # x and x' sift as one block, as the solver's manager does (encoding.encode_spec)
            bdd.group({name: 2})
    memo: dict[tuple[int, bool], Function] = {}
    parts = {
        part: tuple(translate(bdd, conjunct.formula, memo) for conjunct in spec.part(part))
        for part in gr1.PARTS
    }
    if reorder:
        capi.enable_reordering(bdd)
    primer = capi.primer(bdd, {v.name: primed(v.name) for v in spec.variables})
    return ConjunctBdds(spec, bdd, parts, primer)


# ---------------------------------------------------------------- predecessors


def coop(encoding: Encoding, target: Function) -> Function:
    """Return the states with a legal move of both players into `target` (over current, next)."""
    bdd = encoding.bdd
    return exists_conjunction(bdd, encoding.env_safety, exists_conjunction(bdd, encoding.sys_safety, target))


def epre(encoding: Encoding, target: Function) -> Function:
    """Return the states where some legal input forces every legal robot move into `target`."""
    return ~cpre(encoding, ~target)


def env_can_move(encoding: Encoding) -> Function:
    """Return the states where the environment has at least one legal move."""
    return exists_conjunction(encoding.bdd, encoding.env_safety, encoding.bdd.true)


def greatest(step: Callable[[Function], Function], top: Function) -> Function:
    """Return nu V. step(V), iterating down from `top`."""
    v = top
    while True:
        v_new = step(v)
        if v_new == v:
            return v
        v = v_new


def least_layers(step: Callable[[Function], Function], bottom: Function) -> tuple[Function, ...]:
    """Return the iterates of mu U. step(U) from `bottom`: layers[r] is U after r + 1 steps (growing)."""
    layers: list[Function] = []
    u = bottom
    while True:
        u_new = step(u) | u
        layers.append(u_new)
        if u_new == u:
            return tuple(layers)
        u = u_new


def safety_winning(encoding: Encoding) -> Function:
    """Return the states from which the system can follow its safety forever: nu W. cpre(W')."""
    return greatest(lambda w: cpre(encoding, encoding.prime(w)), encoding.bdd.true)


def safety_iterates(
    bdds: ConjunctBdds, encoding: Encoding, *, until: Callable[[Function], bool] | None = None
) -> tuple[Function, ...]:
    """Return W_1, W_2, ... of nu W. cpre(W') from W_0 = TRUE, the last two equal (memoised per encoding).

    With `until`, stop at the first iterate where it holds (a later call goes on from there). The last
    is `safety_winning`. The complements are the layers of the environment's attractor to a deadlock,
    mu A. epre(A') from FALSE: A_k = !W_k, as epre(T) = !cpre(!T) and W_(k+1) <= W_k.
    """
    cached = bdds.safety.get(id(encoding))
    if cached is None or cached[0] is not encoding:
        cached = bdds.safety[id(encoding)] = (encoding, [])
    layers = cached[1]
    complete = layers[-1] == (layers[-2] if len(layers) > 1 else encoding.bdd.true) if layers else False
    if complete:
        return tuple(layers)
    w = layers[-1] if layers else encoding.bdd.true
    if until is not None and layers and until(w):
        return tuple(layers)
    while True:
        w_new = cpre(encoding, encoding.prime(w))
        layers.append(w_new)
        if w_new == w or (until is not None and until(w_new)):
            return tuple(layers)
        w = w_new


def safety_region(
    bdds: ConjunctBdds, keep: Selection, semantics: gr1.Initial, *, within: Function | None = None
) -> Function | None:
    """Return the winning region W of a sub-game's safety game (goals ignored), or None if it loses a start.

    W holds the GR(1) winning region Z of the same sub-game (a play that meets the goals keeps the
    safety rules too), so a lost safety game is a lost game, decided in one cpre per step instead of a
    whole GR(1) iteration, and a won one bounds the GR(1) fixpoint from above (`encoding(within=W)`).
    `within`, if given, must hold W (the W of a sub-game with fewer robot rules does): the iterates
    start below it. They stop at the first that loses a start, as the category's do.
    """
    encoding = bdds.encoding(keep, memo=False, within=within)
    bdd = encoding.bdd

    def lost(w: Function) -> bool:
        return bool(lost_starts(encoding, w, semantics) != bdd.false)

    w = within if within is not None else bdd.true
    while True:
        if lost(w):
            return None
        w_new = cpre(encoding, encoding.prime(w))
        if w_new == w:
            return w
        w = w_new


def lost_starts(encoding: Encoding, winning: Function, semantics: gr1.Initial) -> Function:
    """Return the starts that `winning` fails to cover: states (robotics) or inputs (standard)."""
    if semantics == "robotics":
        return encoding.env_init & encoding.sys_init & ~winning
    return encoding.env_init & ~encoding.bdd.exist(encoding.outputs, encoding.sys_init & winning)


def goals_lost(encoding: Encoding, semantics: gr1.Initial) -> bool:
    """Return whether the GR(1) game of an encoding is lost from some start (early exit as the solver)."""
    return winning_region(encoding, semantics) is None


def winning_region(encoding: Encoding, semantics: gr1.Initial) -> Function | None:
    """Return the robot's winning region Z of a game it wins from every start, or None if it loses one."""
    bdd = encoding.bdd

    def lost(z: Function) -> bool:
        return bool(lost_starts(encoding, z, semantics) != bdd.false)

    outcome = solve_game(encoding, lost=lost)
    if isinstance(outcome, Lost) or lost(outcome.z):
        return None
    z: Function = outcome.z
    return z
