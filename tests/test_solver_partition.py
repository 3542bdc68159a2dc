"""The partitioned safety relations (encoding.partition): conjunct order, clusters, quantification."""

from __future__ import annotations

import os
import random
import subprocess
import sys
from pathlib import Path

import pytest

from hindsight.backends.solver import engine
from hindsight.backends.solver.encoding import (
    Encoding,
    Relation,
    exists_conjunction,
    lifetime,
    partition,
    quantification_order,
    system_game,
    work,
)
from hindsight.backends.solver.fixpoint import cpre


def test_the_quantification_order_finishes_one_variable_before_the_next() -> None:
    # each of a, b, c is mentioned by three conjuncts, interleaved as cinderella's buckets are
    supports = [frozenset({name, "s"}) for _ in range(3) for name in "abc"]
    order = quantification_order(supports, frozenset("abc"))
    assert sorted(order) == list(range(9))
    names = [next(iter(supports[k] - {"s"})) for k in order]
    assert names == ["a"] * 3 + ["b"] * 3 + ["c"] * 3


def test_a_conjunct_without_quantified_variables_comes_last_and_ties_keep_the_spec_order() -> None:
    supports = [frozenset({"s", "t"}), frozenset({"a"}), frozenset({"b"})]
    assert quantification_order(supports, frozenset("ab")) == [1, 2, 0]


def _interleaved(bdd: engine.BDD) -> list[engine.Function]:
    """Conjuncts a' <-> s, b' <-> s, ... three times over, each too big to share a cluster (see below)."""
    for name in ("a'", "b'", "c'", "s", "t", "u"):
        bdd.declare(name)
    parts = []
    for other in ("s", "t", "u"):
        for name in ("a'", "b'", "c'"):
            parts.append(bdd.add_expr(f"{name} <-> {other}"))
    return parts


def test_the_choice_keeps_the_order_whose_variables_die_sooner() -> None:
    bdd = engine.BDD()
    parts = _interleaved(bdd)
    quantified = ("a'", "b'", "c'")
    # small clusters: in the spec's order, every variable lives to the last three
    plain = partition(bdd, parts, quantified, 5, ordered=False)
    ordered = partition(bdd, parts, quantified, 5, ordered=True)
    chosen = partition(bdd, parts, quantified, 5)
    assert lifetime(ordered) < lifetime(plain)
    assert work(ordered) < work(plain)
    assert chosen == ordered

    def dies(relation: Relation, name: str) -> int:
        return next(k for k, names in enumerate(relation.quantify) if name in names)

    assert dies(ordered, "a'") < dies(ordered, "b'") < dies(ordered, "c'")
    assert dies(ordered, "a'") < dies(plain, "a'")
    # the spec's order stays when it is the quantification order, and when the other lives longer
    same = [bdd.add_expr(expr) for expr in ("a' <-> s", "b' <-> t")]
    assert partition(bdd, same, quantified, 5) == partition(bdd, same, quantified, 5, ordered=False)
    longer = [bdd.add_expr(expr) for expr in ("b' <-> s", "b'", "a' -> s", "t")]
    plain = partition(bdd, longer, quantified, 3, ordered=False)
    assert work(partition(bdd, longer, quantified, 3, ordered=True)) > work(plain)
    assert partition(bdd, longer, quantified, 3) == plain


def test_every_clustering_computes_the_same_image() -> None:
    rng = random.Random(7)
    bdd = engine.BDD()
    names = ["p", "q", "r", "p'", "q'", "r'", "s'"]
    for name in names:
        bdd.declare(name)
    quantified = ("p'", "q'", "r'", "s'")

    def literal() -> str:
        name = rng.choice(names)
        return name if rng.random() < 0.5 else f"!{name}"

    for _ in range(60):
        parts = [
            bdd.add_expr(f"({literal()} | {literal()}) & ({literal()} -> {literal()})")
            for _ in range(rng.randint(1, 6))
        ]
        parts = [u for u in parts if u != bdd.true and u != bdd.false]
        target = bdd.add_expr(f"{literal()} | ({literal()} & {literal()})")
        whole = bdd.true
        for u in parts:
            whole &= u
        expected = bdd.exist(quantified, whole & target)
        for ordered in (None, True, False):
            for bound in (1, 5, 1000):
                relation: Relation = partition(bdd, parts, quantified, bound, ordered=ordered)
                assert exists_conjunction(bdd, relation, target) == expected


def test_the_conjuncts_without_next_outputs_leave_the_image_and_the_cpre_stays() -> None:
    # x, y, x', y' with inputs p, q and outputs r, s: some of sys_safety's conjuncts mention no y'
    # (r', s') and become the invariant forall x'. env_safety -> B, conjoined after the image
    rng = random.Random(11)
    bdd = engine.BDD()
    names = ["p", "p'", "q", "q'", "r", "r'", "s", "s'"]
    for name in names:
        bdd.declare(name)
    env_primed, sys_primed = ("p'", "q'"), ("r'", "s'")

    def literal(pool: list[str]) -> str:
        name = rng.choice(pool)
        return name if rng.random() < 0.5 else f"!{name}"

    def conjunct(pool: list[str]) -> engine.Function:
        return bdd.add_expr(f"({literal(pool)} | {literal(pool)}) & ({literal(pool)} -> {literal(pool)})")

    free, split = 0, 0
    for _ in range(80):
        env_parts = [conjunct(names[:6]) for _ in range(rng.randint(0, 3))]
        sys_parts = [
            conjunct(
                names if rng.random() < 0.5 else names[:6] if rng.random() < 0.5 else ["p", "q", "r", "s"]
            )
            for _ in range(rng.randint(0, 4))
        ]
        if rng.random() < 0.1:
            sys_parts.append(bdd.false)
        sys_parts = [u for u in sys_parts if u != bdd.true]
        env_safety = partition(bdd, [u for u in env_parts if u != bdd.true], env_primed, 1000)
        sys_safety = partition(bdd, sys_parts, sys_primed, 1000)
        moves, invariant = system_game(bdd, env_safety, sys_safety, sys_parts, sys_primed, 1000)
        free += invariant != bdd.true
        split += moves != sys_safety
        encoding = Encoding(
            bdd,
            ("p", "q"),
            ("r", "s"),
            bdd.true,
            bdd.true,
            env_safety,
            sys_safety,
            (bdd.true,),
            (bdd.true,),
            lambda u: bdd.let({"p": "p'", "q": "q'", "r": "r'", "s": "s'"}, u),
            moves,
            invariant,
        )
        env, sys = bdd.true, bdd.true
        for u in env_parts:
            env &= u
        for u in sys_parts:
            sys &= u
        target = conjunct(names)
        expected = bdd.forall(env_primed, ~env | bdd.exist(sys_primed, sys & target))
        assert cpre(encoding, target) == expected
    assert free > 20 and split > 20  # both cases were met


SLUGS = Path(__file__).resolve().parent.parent.parent / "shared" / "bench" / "slugs"
_CLUSTERS = """
import sys
from pathlib import Path
from hindsight.backends.slugsin import read_slugsin
from hindsight.backends.solver.encoding import encode_spec
path = sys.argv[1]
spec = read_slugsin(Path(path).read_text(encoding="utf-8"), path)
encoding = encode_spec(spec, reorder=False, static_order=False, watch=None)
for part in (encoding.sys_safety, encoding.env_safety):
    print([sorted(encoding.bdd.support(u)) for u in part.parts], part.quantify)
"""


@pytest.mark.skipif(not SLUGS.exists(), reason="../shared/bench/slugs is not beside the repository")
def test_the_clusters_do_not_follow_the_string_hash_seed() -> None:
    # the conjunct order summed 1/n over a set of names: the sum's last bit followed the set's order,
    # so cinderella 13x9's clusters (and its symbolic strategy file) changed with PYTHONHASHSEED
    path = str(SLUGS / "cinderella_stepmother_n5c3_13_by_9.slugsin")
    printed = {
        subprocess.run(
            [sys.executable, "-c", _CLUSTERS, path],
            capture_output=True,
            text=True,
            check=True,
            env={**os.environ, "PYTHONHASHSEED": seed},
        ).stdout
        for seed in ("0", "7")
    }
    assert len(printed) == 1
