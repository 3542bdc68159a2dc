"""The GR(1) traversal kit (compiler/gr1.py) and the lowered language (compiler/lowered.py).

Checked: children and map_children on every node kind; post_order visits each shared (node, primed) once,
operands first, left to right, skips what is done, and survives deep formulas; tree_size, atoms,
next_depth, prime_atoms and map_vars against direct definitions on random formulas; slugsin's `$`
buffers name exactly the nodes two parents reach; Stay is the lowered language's only addition, and
mypy keeps it out of gr1.Formula.
"""

from __future__ import annotations

import itertools
import subprocess
import sys
from collections import Counter
from collections.abc import Iterator
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hindsight.backends.slugsin import prefix
from hindsight.compiler import gr1, lowered
from hindsight.compiler.gr1 import FALSE, TRUE, And, Const, Formula, Iff, Implies, Next, Not, Or, Var
from hindsight.compiler.passes.encode_regions import encode_regions, expand_stay

ROOT = Path(__file__).resolve().parent.parent
A, B, C = Var("a"), Var("b"), Var("c")
NAMES = ("a", "b", "c")


def formulas(leaves: st.SearchStrategy[Formula], max_leaves: int = 12) -> st.SearchStrategy[Formula]:
    def extend(inner: st.SearchStrategy[Formula]) -> st.SearchStrategy[Formula]:
        return st.one_of(
            inner.map(Not),
            st.lists(inner, min_size=0, max_size=3).map(lambda xs: And(tuple(xs))),
            st.lists(inner, min_size=0, max_size=3).map(lambda xs: Or(tuple(xs))),
            st.tuples(inner, inner).map(lambda lr: Implies(*lr)),
            st.tuples(inner, inner).map(lambda lr: Iff(*lr)),
        )

    return st.recursive(leaves, extend, max_leaves=max_leaves)


ATOMS = st.sampled_from(NAMES).map(Var)
CURRENT = formulas(st.one_of(ATOMS, st.sampled_from((TRUE, FALSE))))
ONE_NEXT = formulas(st.one_of(ATOMS, ATOMS.map(Next), CURRENT.map(Next)))


def shared(formula: Formula) -> Formula:
    """Return a DAG: the formula, and the same object again under And, Or and Next."""
    return And((formula, Or((formula, Not(formula))), Next(formula)))


def steps() -> Iterator[tuple[dict[str, bool], dict[str, bool]]]:
    for values in itertools.product((False, True), repeat=2 * len(NAMES)):
        yield dict(zip(NAMES, values[:3], strict=True)), dict(zip(NAMES, values[3:], strict=True))


def tree(formula: Formula) -> Iterator[tuple[Formula, bool]]:
    """Yield every (node, primed) of a formula as a tree (repeated where the DAG shares), pre-order."""

    def walk(node: Formula, primed: bool) -> Iterator[tuple[Formula, bool]]:
        yield node, primed
        for child in gr1.children(node):
            yield from walk(child, primed or isinstance(node, Next))

    return walk(formula, False)


# ---------------------------------------------------------------- children and map_children


@pytest.mark.parametrize(
    ("node", "operands"),
    [
        (TRUE, ()),
        (A, ()),
        (Next(A), (A,)),
        (Not(A), (A,)),
        (And((A, B, C)), (A, B, C)),
        (Or(()), ()),
        (Implies(A, B), (A, B)),
        (Iff(B, A), (B, A)),
    ],
)
def test_children_are_the_operands_left_to_right(node: Formula, operands: tuple[Formula, ...]) -> None:
    assert gr1.children(node) == operands
    rebuilt = gr1.map_children(node, lambda child: child)
    assert rebuilt == node
    assert (rebuilt is node) == (not isinstance(node, Next | Not | And | Or | Implies | Iff))
    renamed = gr1.map_children(node, lambda child: Var("z"))
    assert gr1.children(renamed) == (Var("z"),) * len(operands)
    assert type(renamed) is type(node)


def test_primed_children_prime_the_operand_of_next_only() -> None:
    assert gr1.primed_children(Next(And((A, B))), False) == ((And((A, B)), True),)
    assert gr1.primed_children(Or((A, Next(B))), True) == ((A, True), (Next(B), True))
    assert gr1.primed_children(A, True) == ()


# ---------------------------------------------------------------- post_order


def test_post_order_visits_each_shared_node_once_operands_first_left_to_right() -> None:
    x = And((A, B))
    formula = Or((x, Not(x), Next(x)))
    order = [(gr1.show(node), primed) for node, primed, _ in gr1.post_order(formula)]
    assert order == [
        ("a", False),
        ("b", False),
        ("a & b", False),
        ("!(a & b)", False),
        ("a", True),
        ("b", True),
        ("a & b", True),
        ("next(a & b)", False),
        ("a & b | !(a & b) | next(a & b)", False),
    ]


@settings(max_examples=80, deadline=None)
@given(ONE_NEXT)
def test_post_order_covers_the_tree_once_per_distinct_node(formula: Formula) -> None:
    dag = shared(formula)
    visits = list(gr1.post_order(dag))
    keys = [(id(node), primed) for node, primed, _ in visits]
    assert len(keys) == len(set(keys))
    assert set(keys) == {(id(node), primed) for node, primed in tree(dag)}
    done: set[tuple[int, bool]] = set()
    for node, primed, operands in visits:
        assert operands == gr1.primed_children(node, primed)
        assert all((id(child), child_primed) in done for child, child_primed in operands)
        done.add((id(node), primed))
    assert keys[-1] == (id(dag), False)


def test_post_order_skips_what_is_done_with_everything_below() -> None:
    x = And((A, B))
    formula = Or((x, C))
    visited = [node for node, _, _ in gr1.post_order(formula, {(id(x), False)})]
    assert visited == [C, formula]


def test_post_order_and_tree_size_need_no_recursion_on_deep_formulas() -> None:
    formula: Formula = A
    for _ in range(5_000):
        formula = Not(formula)
    assert sum(1 for _ in gr1.post_order(formula)) == 5_001
    assert gr1.tree_size(formula) == 5_001


@settings(max_examples=80, deadline=None)
@given(ONE_NEXT, st.integers(min_value=0, max_value=60))
def test_tree_size_counts_the_printed_tree(formula: Formula, cap: int) -> None:
    dag = shared(formula)
    size = sum(1 for _ in tree(dag))
    assert gr1.tree_size(dag) == size
    assert gr1.tree_size(dag, cap) == min(size, cap + 1)


def test_tree_size_of_an_exponential_dag_is_quick() -> None:
    formula: Formula = A
    for _ in range(200):
        formula = And((formula, formula))
    assert gr1.tree_size(formula) == 2**201 - 1
    assert gr1.tree_size(formula, 1000) == 1001


# ---------------------------------------------------------------- the operations built on the kit


@settings(max_examples=80, deadline=None)
@given(ONE_NEXT)
def test_atoms_and_next_depth_follow_the_tree(formula: Formula) -> None:
    expected = [(node.name, primed) for node, primed in tree(formula) if isinstance(node, Var)]
    assert list(gr1.atoms(formula)) == expected

    def depth(node: Formula) -> int:
        below = max((depth(child) for child in gr1.children(node)), default=0)
        return below + (1 if isinstance(node, Next) else 0)

    assert gr1.next_depth(formula) == depth(formula)


@settings(max_examples=60, deadline=None)
@given(CURRENT)
def test_prime_atoms_and_prime_read_the_next_step(formula: Formula) -> None:
    for now, after in steps():
        assert gr1.evaluate(gr1.prime_atoms(formula), now, after) == gr1.evaluate(formula, after, after)
        assert gr1.evaluate(gr1.prime(formula), now, after) == gr1.evaluate(formula, after, after)
    assert gr1.next_depth(gr1.prime_atoms(formula)) <= 1


@settings(max_examples=60, deadline=None)
@given(ONE_NEXT, CURRENT)
def test_map_vars_substitutes_now_and_next(formula: Formula, replacement: Formula) -> None:
    result = gr1.map_vars(formula, lambda var: replacement if var.name == "a" else var)
    assert gr1.next_depth(result) <= 1 or gr1.next_depth(formula) > 1
    for now, after in steps():
        expected = gr1.evaluate(
            formula,
            {**now, "a": gr1.evaluate(replacement, now, now)},
            {**after, "a": gr1.evaluate(replacement, after, after)},
        )
        assert gr1.evaluate(result, now, after) == expected


def test_conj_disj_neg_fold_as_before() -> None:
    assert gr1.conj(()) == TRUE and gr1.disj(()) == FALSE
    assert gr1.conj((A, And((B, C)), TRUE)) == And((A, B, C))
    assert gr1.disj((Or((A, B)), FALSE)) == Or((A, B))
    assert gr1.neg(Not(A)) is A and gr1.neg(TRUE) == FALSE and gr1.neg(A) == Not(A)


# ---------------------------------------------------------------- slugsin's buffers use the kit


@settings(max_examples=80, deadline=None)
@given(CURRENT)
def test_slugsin_buffers_name_the_compound_nodes_two_parents_reach(formula: Formula) -> None:
    dag = shared(formula)
    parents: Counter[tuple[int, bool]] = Counter()
    compound = {}
    for node, primed, operands in gr1.post_order(dag):
        parents.update((id(child), child_primed) for child, child_primed in operands)
        if operands and not (isinstance(node, Next) and isinstance(node.arg, Var)):
            compound[id(node), primed] = node
    expected = sum(1 for key in compound if parents[key] > 1)
    text = prefix(dag)
    if expected:
        assert text.startswith(f"$ {expected + 1} ")
    else:
        assert not text.startswith("$")


# ---------------------------------------------------------------- the lowered language


def test_stay_belongs_to_the_lowered_language_only() -> None:
    assert not hasattr(gr1, "Stay")
    formula = Implies(A, Or((lowered.Stay(), Next(B))))
    assert lowered.show(formula) == "a -> STAY | b'"
    assert lowered.has_stay(formula) and not lowered.is_encoded(formula)
    assert lowered.children(lowered.Stay()) == ()
    assert lowered.next_depth(formula) == 1
    assert lowered.is_encoded(Implies(A, Next(B)))


def test_expand_stay_puts_one_object_for_each_stay_and_rebuilds_the_rest() -> None:
    stay = Iff(Next(Var("bit0")), Var("bit0"))
    formula = And((lowered.Stay(), Not(lowered.Stay()), A))
    expanded = expand_stay(formula, stay)
    assert gr1.show(expanded) == "(bit0' <-> bit0) & !(bit0' <-> bit0) & a"
    assert (
        isinstance(expanded, And) and expanded.args[0] is stay and gr1.children(expanded.args[1])[0] is stay
    )
    assert expanded.args[2] is A


def test_a_spec_without_a_map_keeps_its_formulas_as_they_are() -> None:
    formula = Or((And((A, B)), Next(A)))
    spec = lowered.Spec(
        (gr1.Variable("a", "sensor"), gr1.Variable("b", "action")),
        sys_safety=(lowered.Conjunct(formula, gr1.Provenance("sentence", 0)),),
    )
    encoded = encode_regions(spec, None)
    assert encoded.sys_safety[0].formula is formula and encoded.regions is None
    assert gr1.dump(encoded) == lowered.dump(spec)
    with pytest.raises(ValueError, match="needs a map"):
        encode_regions(
            lowered.Spec(
                spec.variables, sys_safety=(lowered.Conjunct(lowered.Stay(), gr1.Provenance("sentence")),)
            ),
            None,
        )


def test_mypy_keeps_stay_out_of_the_final_language(tmp_path: Path) -> None:
    snippet = tmp_path / "uses_languages.py"
    snippet.write_text(
        "from hindsight.compiler import gr1, lowered\n"
        "from hindsight.compiler.gr1 import And, Var\n"
        "up: lowered.Formula = And((Var('a'), Var('b')))\n"
        "fine: gr1.Formula = And((Var('a'), Var('b')))\n"
        "wrong: gr1.Formula = And((Var('a'), lowered.Stay()))\n"
        "gr1.evaluate(lowered.Stay(), {}, {})\n",
        encoding="utf-8",
    )
    run = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--no-error-summary", str(snippet)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=False,
    )
    errors = [line for line in run.stdout.splitlines() if "uses_languages.py" in line]
    assert [line.split(":")[1] for line in errors] == ["5", "6"], run.stdout + run.stderr


def test_const_is_shared_by_both_languages() -> None:
    assert lowered.show(Const(True)) == gr1.show(TRUE) == "true"
