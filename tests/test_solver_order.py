"""The initial variable order (backends/solver/order.py) and its use by the encoding."""

from __future__ import annotations

from pathlib import Path

import pytest

from hindsight.backends.slugsin import read_slugsin
from hindsight.backends.solver import solve
from hindsight.backends.solver.encoding import encode_spec, primed
from hindsight.backends.solver.order import conjunct_supports, support_order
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
