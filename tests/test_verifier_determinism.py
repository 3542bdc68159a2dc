"""The symbolic verifier's determinism checks (`ambiguous`, `deterministic`) against their definition.

For random functions u over two chosen names and two other variables, `ambiguous(u)` must be exactly the
part of u where the other variables' valuation allows more than one valuation of the names, counted by
enumerating every assignment; for random functions over three names and two others (dense and sparse),
`deterministic(u)` must hold exactly when no valuation of the others allows two valuations of the names.
"""

from __future__ import annotations

import itertools
import random

import dd.autoref

from hindsight.backends.verifier.symbolic import ambiguous, deterministic

NAMES = ("a", "b")
OTHERS = ("x", "y")


def test_ambiguous_is_the_part_with_two_choices() -> None:
    bdd = dd.autoref.BDD()
    bdd.declare(*OTHERS, *NAMES)
    points = list(itertools.product((False, True), repeat=4))
    generator = random.Random(20)
    for _ in range(200):
        chosen = {point for point in points if generator.random() < 0.3}
        u = bdd.false
        for point in chosen:
            u |= bdd.cube(dict(zip((*OTHERS, *NAMES), point, strict=True)))
        expected = {
            point
            for point in chosen
            if sum(1 for other in chosen if other[:2] == point[:2]) > 1  # same x, y; another a, b
        }
        found = {
            point
            for point in points
            if bdd.let(dict(zip((*OTHERS, *NAMES), point, strict=True)), ambiguous(bdd, u, NAMES)) == bdd.true
        }
        assert found == expected, sorted(chosen)


def test_deterministic_is_at_most_one_choice() -> None:
    names = ("a", "b", "c")
    bdd = dd.autoref.BDD()
    bdd.declare(*OTHERS, *names)
    points = list(itertools.product((False, True), repeat=5))
    generator = random.Random(21)
    seen = set()
    for round_ in range(400):
        if round_ % 2:  # a function (at most one choice per x, y), often with one extra point
            pairs = itertools.product((False, True), repeat=2)
            chosen = {others + generator.choice(points)[2:] for others in pairs}
            chosen = {point for point in chosen if generator.random() < 0.8}
            if generator.random() < 0.5:
                chosen.add(generator.choice(points))
        else:
            chosen = {point for point in points if generator.random() < 0.1}
        u = bdd.false
        for point in chosen:
            u |= bdd.cube(dict(zip((*OTHERS, *names), point, strict=True)))
        expected = all(sum(1 for other in chosen if other[:2] == point[:2]) == 1 for point in chosen)
        seen.add(expected)
        assert deterministic(bdd, u, names) == expected, sorted(chosen)
        assert expected == (ambiguous(bdd, u, names) == bdd.false)
    assert seen == {False, True}
