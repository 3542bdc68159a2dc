"""The initial variable order (backends/solver/order.py) and its use by the encoding."""

from __future__ import annotations

from pathlib import Path

import pytest

from hindsight.backends.slugsin import read_slugsin
from hindsight.backends.solver import solve
from hindsight.backends.solver.encoding import encode_spec, primed
from hindsight.backends.solver.order import (
    bit_vectors,
    compared_vectors,
    conjunct_supports,
    initial_order,
    part_supports,
    support_order,
    vector_order,
)
from hindsight.cli import main

# a, c, b, d are declared apart from the partners they share conjuncts with
CROSSED = """[INPUT]
a
c

[OUTPUT]
b
d

[SYS_TRANS]
| ! a' b'
| ! c' d'
| ! a b
| ! c d
"""


def test_conjunct_supports_ignore_primes_and_share_subformulas() -> None:
    spec = read_slugsin(CROSSED + "\n[SYS_LIVENESS]\n$ 2 & a c | ? 0 b\n", "crossed")
    supports = conjunct_supports(spec)
    assert frozenset({"a", "b"}) in supports
    assert frozenset({"c", "d"}) in supports
    assert frozenset({"a", "b", "c"}) in supports  # through the buffer


def test_variables_that_share_conjuncts_are_neighbours() -> None:
    spec = read_slugsin(CROSSED, "crossed")
    assert spec.inputs + spec.outputs == ("a", "c", "b", "d")
    order = support_order(spec)
    assert sorted(order) == ["a", "b", "c", "d"]
    assert abs(order.index("a") - order.index("b")) == 1
    assert abs(order.index("c") - order.index("d")) == 1
    assert support_order(spec) == order  # deterministic


def test_a_variable_in_no_conjunct_keeps_a_place() -> None:
    spec = read_slugsin("[INPUT]\nlonely\n\n[OUTPUT]\nx\ny\n\n[SYS_TRANS]\n| x' y'\n", "lonely")
    assert sorted(support_order(spec)) == ["lonely", "x", "y"]


def test_the_encoding_declares_the_support_order_with_each_primed_copy_next() -> None:
    spec = read_slugsin(CROSSED, "crossed")
    encoding = encode_spec(spec, reorder=False)
    bdd = encoding.bdd
    levels = sorted(spec.inputs + spec.outputs, key=bdd.level_of_var)
    assert tuple(levels) == support_order(spec)
    for name in levels:
        assert bdd.level_of_var(primed(name)) == bdd.level_of_var(name) + 1
    assert encoding.inputs == ("a", "c") and encoding.outputs == ("b", "d")  # the spec's own order


def test_the_order_changes_no_verdict_or_automaton() -> None:
    spec = read_slugsin(CROSSED + "\n[SYS_LIVENESS]\nb\n\n[ENV_LIVENESS]\na\n", "crossed")
    with_order = solve(spec)
    without = solve(spec, static_order=False)
    assert type(with_order) is type(without)
    assert with_order.automaton == without.automaton  # type: ignore[union-attr]


def test_declared_order_on_the_command_line_gives_the_same_verdict(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "crossed.slugsin"
    path.write_text(CROSSED + "\n[SYS_LIVENESS]\nb\n\n[ENV_LIVENESS]\na\n")
    verdicts = []
    for extra in ([], ["--declared-order"]):
        status = main(["synth", str(path), "--only-realizability", *extra])
        verdicts.append((status, capsys.readouterr().out))
    assert verdicts[0] == verdicts[1] == (0, "realizable\n")


def test_with_the_support_order_sifting_keeps_each_primed_copy_beside_its_variable() -> None:
    spec = read_slugsin(CROSSED, "crossed")
    encoding = encode_spec(spec)
    bdd = encoding.bdd
    if not hasattr(bdd, "group"):
        pytest.skip("dd.autoref has no variable groups")
    # a relation whose best order separates x from x' (a' c' b' d' before a c b d would suit it)
    u = bdd.add_expr(r"(a' <=> c) /\ (c' <=> b) /\ (b' <=> d) /\ (d' <=> a)")
    bdd.reorder()
    for name in spec.inputs + spec.outputs:
        assert abs(bdd.level_of_var(primed(name)) - bdd.level_of_var(name)) == 1
    assert u == bdd.add_expr(r"(a' <=> c) /\ (c' <=> b) /\ (b' <=> d) /\ (d' <=> a)")
    declared = encode_spec(spec, static_order=False).bdd  # the declared order keeps slugs' plain sifting
    v = declared.add_expr(r"(a' <=> c) /\ (c' <=> b) /\ (b' <=> d) /\ (d' <=> a)")
    declared.reorder()
    assert v == declared.add_expr(r"(a' <=> c) /\ (c' <=> b) /\ (b' <=> d) /\ (d' <=> a)")
    assert any(abs(declared.level_of_var(primed(name)) - declared.level_of_var(name)) > 1 for name in "abcd")


# a robot and an obstacle, each one 2-bit coordinate (0..3), declared apart; the robot's move is a
# vector of 3 bits and glitch one of 2; the collision test compares the two coordinates bit by bit
POSITIONS = """[INPUT]
obs@0.0.3
obs@1
flag
glitch@0.0.2
glitch@1

[OUTPUT]
rob@0.0.3
rob@1
mov@0.0.4
mov@1
mov@2

[ENV_TRANS]
| flag & ! ^ obs@0.0.3 obs@0.0.3' ! ^ obs@1 obs@1'

[SYS_TRANS]
| ^ obs@1' rob@1' ^ obs@0.0.3' rob@0.0.3'
& | ! mov@1 ! ^ rob@1 rob@1' | ! mov@0.0.4 ! ^ rob@0.0.3 rob@0.0.3'
"""


def test_bit_vectors_are_slugsins_integers_least_significant_bit_first() -> None:
    names = ("v@0.0.5", "w", "v@2", "v@1", "half@1", "bit0")
    assert bit_vectors(names) == {
        "v": ("v@0.0.5", "v@1", "v@2"),
        "w": ("w",),
        "half@1": ("half@1",),  # no bit 0: no vector
        "bit0": ("bit0",),
    }


def test_compared_vectors_are_those_of_one_width_tested_bit_by_bit() -> None:
    spec = read_slugsin(POSITIONS, "positions")
    vectors = bit_vectors(spec.inputs + spec.outputs)
    # mov's bit k meets rob's bit k alone too, but mov is wider
    assert compared_vectors(spec, vectors) == [["obs", "rob"]]
    wider = POSITIONS.replace("obs@1\n", "obs@1\nobs@2\n")
    spec = read_slugsin(wider, "wider")
    assert compared_vectors(spec, bit_vectors(spec.inputs + spec.outputs)) == []


def test_part_supports_split_a_conjunct_at_its_top_level_ands() -> None:
    spec = read_slugsin(POSITIONS, "positions")
    supports = part_supports(spec)
    assert frozenset({"mov@1", "rob@1"}) in supports
    assert frozenset({"mov@0.0.4", "rob@0.0.3"}) in supports
    assert frozenset({"mov@1", "rob@1", "mov@0.0.4", "rob@0.0.3"}) not in supports


def test_vector_order_interleaves_compared_vectors_most_significant_bit_first() -> None:
    spec = read_slugsin(POSITIONS, "positions")
    order = vector_order(spec)
    assert sorted(order) == sorted(spec.inputs + spec.outputs)
    start = order.index("obs@1")
    assert order[start : start + 4] == ("obs@1", "rob@1", "obs@0.0.3", "rob@0.0.3")
    assert order.index("glitch@1") + 1 == order.index("glitch@0.0.2")  # a lone vector: its bits together
    assert vector_order(spec) == order  # deterministic
    assert initial_order(spec) == order
    # the support order keeps each vector's bits together, least significant first
    support = support_order(spec)
    assert support.index("obs@0.0.3") + 1 == support.index("obs@1")


def test_without_bit_vectors_the_initial_order_is_the_support_order() -> None:
    spec = read_slugsin(CROSSED, "crossed")
    assert initial_order(spec) == support_order(spec)


def test_the_encoding_declares_the_vector_order_and_keeps_the_verdict() -> None:
    spec = read_slugsin(POSITIONS + "\n[SYS_LIVENESS]\nmov@1\n", "positions")
    encoding = encode_spec(spec, reorder=False)
    bdd = encoding.bdd
    assert tuple(sorted(spec.inputs + spec.outputs, key=bdd.level_of_var)) == vector_order(spec)
    for name in spec.inputs + spec.outputs:
        assert bdd.level_of_var(primed(name)) == bdd.level_of_var(name) + 1
    assert type(solve(spec, strategy=False)) is type(solve(spec, strategy=False, static_order=False))
