"""Random small GR(1) games for differential tests: hypothesis strategies and a seeded generator.

In: a source of choices (a `random.Random` seed or hypothesis's `draw`) and a `Shape` saying what the
games may contain. Out: `gr1.Spec` values with 1-3 inputs, 1-4 outputs, random formulas of small depth
in each part (primed variables in safety, and in liveness when the shape allows), 0-2 env goals, 1-3
sys goals, and either initial semantics. Both sources run the same generator, so a failing seed and a
failing hypothesis example mean the same thing.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass

from hypothesis import strategies as st

from hindsight.compiler import gr1

Choose = Callable[[int, int], int]  # choose(low, high): an integer in [low, high]


@dataclass(frozen=True, slots=True)
class Shape:
    """What a random game may contain."""

    max_inputs: int = 3
    max_outputs: int = 4
    primed_liveness: bool = True  # goals over transitions (slugs-style); omega and gr1py cannot say it
    semantics: tuple[gr1.Initial, ...] = ("robotics", "standard")
    depth: int = 2


STATE_GOALS = Shape(primed_liveness=False)


def random_spec(choose: Choose, shape: Shape = Shape()) -> gr1.Spec:
    """Return one random spec; every choice is made through `choose`."""
    inputs = tuple(f"x{i}" for i in range(choose(1, shape.max_inputs)))
    outputs = tuple(f"y{i}" for i in range(choose(1, shape.max_outputs)))
    variables = tuple(gr1.Variable(name, "sensor") for name in inputs) + tuple(
        gr1.Variable(name, "action") for name in outputs
    )
    now_all = [*inputs, *outputs]
    primed_liveness = shape.primed_liveness and choose(0, 2) == 0

    def part(
        count_low: int, count_high: int, now: Sequence[str], after: Sequence[str]
    ) -> tuple[gr1.Conjunct, ...]:
        atoms = [gr1.Var(name) for name in now] + [gr1.Next(gr1.Var(name)) for name in after]
        return tuple(
            gr1.Conjunct(random_formula(choose, atoms, choose(0, shape.depth)), gr1.Provenance("gr1"))
            for _ in range(choose(count_low, count_high))
        )

    liveness_after = now_all if primed_liveness else []
    return gr1.Spec(
        variables,
        env_init=part(0, 1, inputs, []),
        env_safety=part(0, 2, now_all, inputs),
        env_liveness=part(0, 2, now_all, liveness_after),
        sys_init=part(0, 2, now_all, []),
        sys_safety=part(0, 3, now_all, now_all),
        sys_liveness=part(1, 3, now_all, liveness_after),
        initial=shape.semantics[choose(0, len(shape.semantics) - 1)],
        name="random",
    )


def random_formula(choose: Choose, atoms: Sequence[gr1.Formula], depth: int) -> gr1.Formula:
    """Return a random formula over `atoms` with at most `depth` levels of connectives."""
    if depth == 0 or choose(0, 3) == 0:
        if choose(0, 15) == 0:
            return gr1.Const(bool(choose(0, 1)))
        return atoms[choose(0, len(atoms) - 1)]
    match choose(0, 5):
        case 0:
            return gr1.Not(random_formula(choose, atoms, depth - 1))
        case 1:
            return gr1.And(
                (random_formula(choose, atoms, depth - 1), random_formula(choose, atoms, depth - 1))
            )
        case 2 | 3:
            return gr1.Or(
                (random_formula(choose, atoms, depth - 1), random_formula(choose, atoms, depth - 1))
            )
        case 4:
            return gr1.Implies(
                random_formula(choose, atoms, depth - 1), random_formula(choose, atoms, depth - 1)
            )
        case _:
            return gr1.Iff(random_formula(choose, atoms, depth - 1), random_formula(choose, atoms, depth - 1))


def seeded_specs(seed: int, count: int, shape: Shape = Shape()) -> Iterator[tuple[int, gr1.Spec]]:
    """Yield (seed of the game, game) for `count` games; `random_spec(seeded_choice(s))` rebuilds one."""
    for offset in range(count):
        yield seed + offset, random_spec(seeded_choice(seed + offset), shape)


def seeded_choice(seed: int) -> Choose:
    """Return a chooser drawing from `random.Random(seed)`."""
    return random.Random(seed).randint


@st.composite
def specs(draw: st.DrawFn, shape: Shape = Shape()) -> gr1.Spec:
    """A hypothesis strategy for random specs (shrinks towards fewer variables and shallower formulas)."""
    return random_spec(lambda low, high: draw(st.integers(low, high)), shape)
