"""Why a spec is unrealizable: `diagnose(spec) -> Diagnosis`, never raising; `check_assumptions(spec)`.

In: a `gr1.Spec` the solver found unrealizable. Out: the category of the failure (LTLMoP's GROneDebug
checks, computed on BDDs: init, safety, then goals 0..j in order), the minimal cores of user sentences
(`diagnosis_core`), and a run in which the environment wins (`counterplay`). `check_assumptions` finds
environment-side problems that make any spec trivially realizable (LTLMoP's "trivial automaton").
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Literal, assert_never, cast

from hindsight.backends.solver.counterplay import Playout, goal_words, play_deadlock, play_goal, play_no_start
from hindsight.backends.solver.diagnosis_core import Core, UnitKey, core_selection, find_core
from hindsight.backends.solver.diagnosis_game import (
    ConjunctBdds,
    coop,
    env_can_move,
    goals_lost,
    greatest,
    least_layers,
    lost_starts,
    safety_iterates,
    translate_conjuncts,
)
from hindsight.backends.solver.encoding import Encoding, Function
from hindsight.backends.solver.fixpoint import cpre
from hindsight.compiler import gr1

CategoryKind = Literal[
    "realizable",
    "sys-init-unsatisfiable",
    "sys-safety-unsatisfiable",
    "sys-safety-dead-end",
    "init-inconsistent-with-safety",
    "safety-violation",
    "goal-unsatisfiable",
    "goal-unreachable",
    "goal-unrealizable",
    "unknown",
]
WarningKind = Literal[
    "env-init-unsatisfiable",
    "no-start",
    "env-safety-unsatisfiable",
    "env-safety-forced",
    "env-goal-unsatisfiable",
    "env-goal-preventable",
]


@dataclass(frozen=True, slots=True)
class Category:
    """The kind of failure in one plain sentence; `goal` is the 0-based system goal for goal kinds."""

    kind: CategoryKind
    message: str
    goal: int | None = None


@dataclass(frozen=True, slots=True)
class AssumptionWarning:
    """An environment-side problem: the spec is then realizable for a reason the user did not mean."""

    kind: WarningKind
    message: str
    assumption: int | None = None  # 0-based environment goal


@dataclass(frozen=True, slots=True)
class Diagnosis:
    spec: str
    initial: gr1.Initial
    category: Category
    core: Core | None
    playout: Playout | None
    warnings: tuple[AssumptionWarning, ...]
    problems: tuple[str, ...]  # what the diagnosis itself could not do (it never raises)
    seconds: float


FURTHER_SHARE = 1.0  # the search for cores after the first may make this many times the first's checks
FURTHER_FLOOR = 200  # ... and at least this many (small specs always search to the end)


def diagnose(
    spec: gr1.Spec,
    *,
    core_calls: int = 400,
    core_seconds: float = 20.0,
    max_cores: int = 4,
    further_share: float | None = FURTHER_SHARE,
) -> Diagnosis:
    """Explain why a spec is unrealizable: its category, its cores of sentences and a losing run.

    The search for cores after the first may make `further_share` times the checks (sub-spec solves)
    the first core took, at least `FURTHER_FLOOR` (None: no such budget); the first core has only the
    overall limits. The budget counts checks, not seconds, so that the text does not depend on the
    machine's speed or load (the overall `core_seconds` still does, on specs that reach it).
    """
    started = time.perf_counter()
    problems: list[str] = []
    core: Core | None = None
    playout: Playout | None = None
    warnings: tuple[AssumptionWarning, ...] = ()
    try:
        bdds = translate_conjuncts(spec)
        encoding = bdds.encoding(bdds.everything())
        category = classify(spec, encoding, bdds)
    except Exception as error:  # the diagnosis of a user's spec must never take the command down
        category = Category("unknown", "The failure could not be classified.")
        problems.append(f"classification failed: {type(error).__name__}: {error}")
        return Diagnosis(
            spec.name, spec.initial, category, None, None, (), tuple(problems), time.perf_counter() - started
        )
    if category.kind != "realizable":
        try:
            core = find_core(
                spec,
                bdds,
                max_cores=max_cores,
                max_calls=core_calls,
                max_seconds=core_seconds,
                further_share=further_share,
                further_floor=FURTHER_FLOOR,
            )
            core = lead_with_matching_core(spec, bdds, core, category)
        except Exception as error:
            problems.append(f"core search failed: {type(error).__name__}: {error}")
        try:
            playout = make_playout(spec, bdds, encoding, category, core)
        except Exception as error:
            problems.append(f"play-out failed: {type(error).__name__}: {error}")
    try:
        warnings = assumption_warnings(spec, encoding)
    except Exception as error:
        problems.append(f"assumption checks failed: {type(error).__name__}: {error}")
    return Diagnosis(
        spec.name,
        spec.initial,
        category,
        core,
        playout,
        warnings,
        tuple(problems),
        time.perf_counter() - started,
    )


def lead_with_matching_core(spec: gr1.Spec, bdds: ConjunctBdds, core: Core, category: Category) -> Core:
    """Put first the first core whose own game fails the way the whole spec does, if the first does not.

    With several problems, the smallest core may show a different one (a goal where the spec's first
    failure is a safety violation); the run is made from the first core, so it should match the why.
    """
    cores = (core.units, *core.alternatives)
    for k, units in enumerate(cores):
        kind, _ = classify_kind(bdds.encoding(core_selection(spec, units)), spec.initial, bdds)
        if kind == category.kind:
            if k == 0:
                return core
            rest = tuple(c for m, c in enumerate(cores) if m != k)
            return replace(core, units=units, alternatives=rest)
    return core


def make_playout(
    spec: gr1.Spec, bdds: ConjunctBdds, encoding: Encoding, category: Category, core: Core | None
) -> Playout | None:
    """Return the run that shows the failure: no start, a deadlock, or a loop that avoids a goal.

    With a core, the environment plays its counter-strategy in the core's game (the core and what was
    kept fixed), so the run shows the core's sentences at work, while the robot follows every rule of
    the spec; the kind of run is then the core game's own category. Without one, the whole spec's.
    """
    if core is not None and category.kind != "sys-init-unsatisfiable":
        keep = core_selection(spec, core.units)
        game = bdds.encoding(keep)
        kind, goal = classify_kind(game, spec.initial, bdds)
        preferred = frozenset(unit.key for unit in core.units)
        playout = _play(spec, bdds, keep, game, encoding, kind, goal, preferred)
        if playout is not None:
            return playout
    return _play(spec, bdds, bdds.everything(), encoding, encoding, category.kind, category.goal, frozenset())


def _play(
    spec: gr1.Spec,
    bdds: ConjunctBdds,
    keep: dict[gr1.Part, frozenset[int]],
    game: Encoding,
    rules: Encoding,
    kind: CategoryKind,
    goal: int | None,
    preferred: frozenset[UnitKey],
) -> Playout | None:
    match kind:
        case "sys-init-unsatisfiable":
            return play_no_start(spec, bdds, rules)
        case (
            "sys-safety-unsatisfiable"
            | "sys-safety-dead-end"
            | "init-inconsistent-with-safety"
            | "safety-violation"
        ):
            return play_deadlock(spec, bdds, game, rules, preferred)
        case "goal-unsatisfiable" | "goal-unreachable" | "goal-unrealizable":
            assert goal is not None
            prefix = bdds.encoding(keep, goals=goal + 1)
            numbers = sorted(keep["sys_liveness"]) or [0]
            return play_goal(spec, bdds, prefix, goal, rules, numbers, preferred)
        case "realizable" | "unknown":
            return None
        case _:
            assert_never(kind)


# ---------------------------------------------------------------- categories


def classify(spec: gr1.Spec, encoding: Encoding, bdds: ConjunctBdds | None = None) -> Category:
    """Return the first of LTLMoP's checks, in its order, that loses the game from some start."""
    kind, goal = classify_kind(encoding, spec.initial, bdds)
    return Category(kind, category_message(spec, kind, goal), goal)


def classify_kind(
    encoding: Encoding, semantics: gr1.Initial, bdds: ConjunctBdds | None = None
) -> tuple[CategoryKind, int | None]:
    """Return the category of a game and, for goal kinds, the first goal j whose addition loses it.

    With the encoding's `ConjunctBdds`, the answer and the safety iterates are memoised there.
    """
    if bdds is None:
        return _classify_kind(encoding, semantics, None)
    cached = bdds.categories.get(id(encoding))
    if cached is None or cached[0] is not encoding:
        cached = bdds.categories[id(encoding)] = (encoding, _classify_kind(encoding, semantics, bdds))
    kind, goal = cached[1]
    return cast(CategoryKind, kind), goal


def _classify_kind(
    encoding: Encoding, semantics: gr1.Initial, bdds: ConjunctBdds | None
) -> tuple[CategoryKind, int | None]:
    bdd = encoding.bdd

    def lost(winning: Function) -> bool:
        return bool(lost_starts(encoding, winning, semantics) != bdd.false)

    if semantics == "standard" and lost(bdd.true):
        return "sys-init-unsatisfiable", None
    moves = env_can_move(encoding)
    if coop(encoding, bdd.true) == bdd.false and lost(~moves):
        return "sys-safety-unsatisfiable", None
    # each check below asks whether a fixpoint loses a start; the iterates shrink (grow) towards it
    # and losing is monotone, so the first iterate that loses (wins) answers for the fixpoint
    if _lost_below(lambda v: ~moves | coop(encoding, encoding.prime(v)), bdd.true, lost):
        return "sys-safety-dead-end", None
    if lost(cpre(encoding, bdd.true)):
        return "init-inconsistent-with-safety", None
    if bdds is not None:
        unsafe = lost(safety_iterates(bdds, encoding, until=lost)[-1])
    else:
        unsafe = _lost_below(lambda w: cpre(encoding, encoding.prime(w)), bdd.true, lost)
    if unsafe:
        return "safety-violation", None
    for j, goal in enumerate(encoding.sys_liveness):
        if not goals_lost(replace(encoding, sys_liveness=encoding.sys_liveness[: j + 1]), semantics):
            continue
        if coop(encoding, goal) == bdd.false:
            return "goal-unsatisfiable", j

        def towards(b: Function, goal: Function = goal) -> Function:
            return coop(encoding, goal) | coop(encoding, encoding.prime(b))

        if _lost_above(towards, bdd.false, lost):
            return "goal-unreachable", j
        return "goal-unrealizable", j
    return "realizable", None


def _lost_below(
    step: Callable[[Function], Function], top: Function, lost: Callable[[Function], bool]
) -> bool:
    """Return lost(nu V. step(V)), iterating down from `top` and stopping at the first iterate that loses."""
    v = top
    while True:
        if lost(v):
            return True
        v_new = step(v)
        if v_new == v:
            return False
        v = v_new


def _lost_above(
    step: Callable[[Function], Function], bottom: Function, lost: Callable[[Function], bool]
) -> bool:
    """Return lost(mu U. step(U) | U), iterating up from `bottom` and stopping at the first that wins."""
    u = bottom
    while True:
        if not lost(u):
            return False
        u_new = step(u) | u
        if u_new == u:
            return True
        u = u_new


def category_message(spec: gr1.Spec, kind: CategoryKind, goal: int | None) -> str:
    """Return a category in one plain sentence, naming the goal by its sentence."""
    j = goal if goal is not None else 0
    words = goal_words(spec, "sys_liveness", j)
    earlier = {0: "", 1: "; goal 0 alone can be met"}.get(j, f"; goals 0 to {j - 1} alone can be met")
    match kind:
        case "sys-init-unsatisfiable":
            return (
                "The robot's initial conditions cannot all hold: for some start of the sensors that the "
                "assumptions allow, no start of the robot satisfies them."
            )
        case "sys-safety-unsatisfiable":
            return "The robot's safety rules contradict each other: no move at all follows every one of them."
        case "sys-safety-dead-end":
            return (
                "The robot's safety rules cannot be followed for long: whatever the environment and the "
                "robot do, every run from the start reaches a state where no move follows them all."
            )
        case "init-inconsistent-with-safety":
            return (
                "The robot can be stuck at the very start: after some first sensor reading that the "
                "assumptions allow, no move follows every safety rule."
            )
        case "safety-violation":
            return (
                "The environment can force the robot to break a safety rule: the sensors can behave, within "
                "the assumptions, so that after a few steps the robot has no legal move."
            )
        case "goal-unsatisfiable":
            return (
                f"Robot goal {j}, {words}, can never be met: no move that follows the safety rules "
                "satisfies it."
            )
        case "goal-unreachable":
            return (
                f"Robot goal {j}, {words}, cannot be reached from the start, even if the environment "
                f"helps{earlier}."
            )
        case "goal-unrealizable" if j == 0:
            return (
                f"The environment can keep the robot from ever meeting goal {j}, {words}, while keeping "
                f"all of its own assumptions."
            )
        case "goal-unrealizable":  # found by adding goals one at a time: the env may block another one
            return (
                f"With goal {j}, {words}, the robot cannot meet all of its goals: the environment can keep "
                f"it from meeting one of them for ever, while keeping all of its own assumptions{earlier}."
            )
        case "realizable":
            return "The spec is realizable: there is nothing to explain."
        case "unknown":
            return "The failure could not be classified."
        case _:
            assert_never(kind)


# ---------------------------------------------------------------- assumptions


def check_assumptions(spec: gr1.Spec) -> tuple[AssumptionWarning, ...]:
    """Return the environment-side problems of a spec (realizable or not); never raises."""
    try:
        bdds = translate_conjuncts(spec)
        return assumption_warnings(spec, bdds.encoding(bdds.everything()))
    except Exception:  # a warning pass must not break synthesis of a spec the solver handled
        return ()


def assumption_warnings(spec: gr1.Spec, encoding: Encoding) -> tuple[AssumptionWarning, ...]:
    """Return warnings for assumptions the environment cannot keep, or that the robot can break."""
    bdd = encoding.bdd
    if encoding.env_init == bdd.false:
        return (
            AssumptionWarning(
                "env-init-unsatisfiable",
                "The environment's initial conditions cannot all hold: any controller is correct, "
                "because no run ever starts.",
            ),
        )
    starts = encoding.env_init & encoding.sys_init
    warnings: list[AssumptionWarning] = []
    if spec.initial == "robotics" and starts == bdd.false:
        warnings.append(
            AssumptionWarning(
                "no-start",
                "No start satisfies both the environment's and the robot's initial conditions: the "
                "controller has nothing to do.",
            )
        )
        return tuple(warnings)
    if env_can_move(encoding) == bdd.false:
        warnings.append(
            AssumptionWarning(
                "env-safety-unsatisfiable",
                "The environment's safety assumptions contradict each other: the sensors have no legal "
                "move at all, so any controller is correct.",
            )
        )
        return tuple(warnings)
    forced = least_layers(lambda v: cpre(encoding, encoding.prime(v)), bdd.false)[-1]
    if starts & forced != bdd.false:
        warnings.append(
            AssumptionWarning(
                "env-safety-forced",
                "The robot can force the environment to break its safety assumptions (leave the sensors no "
                "legal move); a controller may win that way instead of doing its tasks.",
            )
        )
    for i, assumption in enumerate(bdds_of(spec, encoding)):
        words = goal_words(spec, "env_liveness", i)
        if coop(encoding, assumption) == bdd.false:
            warnings.append(
                AssumptionWarning(
                    "env-goal-unsatisfiable",
                    f"Environment assumption {i}, {words}, can never hold: the robot's goals are "
                    f"then met trivially.",
                    i,
                )
            )
        elif starts & prevent_assumption(encoding, assumption) != bdd.false:
            warnings.append(
                AssumptionWarning(
                    "env-goal-preventable",
                    f"Environment assumption {i}, {words}, can be kept from ever holding again (by the "
                    f"robot's moves or by the environment's own safety assumptions); a controller may win "
                    f"that way instead of doing its tasks.",
                    i,
                )
            )
    return tuple(warnings)


def bdds_of(spec: gr1.Spec, encoding: Encoding) -> tuple[Function, ...]:
    """Return the environment goals the user wrote (the encoding adds TRUE when there are none)."""
    return encoding.env_liveness if spec.env_liveness else ()


def prevent_assumption(encoding: Encoding, assumption: Function) -> Function:
    """Return where the robot can stay legal and keep assumption A_i false forever from some time on.

    mu Y. nu X. cpre((!A_i & X') | Y'): a co-Buchi game for the robot.
    """
    bdd = encoding.bdd
    y = bdd.false
    while True:
        below = encoding.prime(y)

        def step(x: Function, below: Function = below) -> Function:
            return cpre(encoding, (~assumption & encoding.prime(x)) | below)

        y_new = greatest(step, bdd.true)
        if y_new == y:
            return y
        y = y_new
