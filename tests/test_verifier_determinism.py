"""The symbolic verifier's determinism check (`verifier.symbolic.ambiguous`) against its definition.

For random functions u over two chosen names and two other variables, `ambiguous(u)` must be exactly the
part of u where the other variables' valuation allows more than one valuation of the names, counted by
enumerating every assignment.
"""

from __future__ import annotations

import itertools
import random

import dd.autoref

from hindsight.backends.verifier.symbolic import ambiguous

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
