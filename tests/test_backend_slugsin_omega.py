"""slugsin prefix text checked by an independent reader: omega's slugsin parser, compared on BDDs."""

from __future__ import annotations

from pathlib import Path

import pytest
from dd import autoref
from hypothesis import given, settings
from hypothesis import strategies as st
from omega.symbolic import bdd as omega_bdd

from hindsight.backends.slugsin import prefix, read_slugsin
from hindsight.compiler import gr1
from hindsight.compiler.gr1 import And, Iff, Implies, Next, Not, Or, Var
from tests.test_backend_gr1_text import formulas
from tests.test_backend_slugsin import BENCH, one_next
from tests.test_backend_spec import small_spec

NAMES = ("a", "b", "c_1", "fire", "radio", "m_porch", "bit0", "bit1")


def manager() -> autoref.BDD:
    bdd = autoref.BDD()
    bdd.declare(*NAMES, *(f"{name}'" for name in NAMES))
    return bdd


def to_bdd(formula: gr1.Formula, bdd: autoref.BDD, primed: bool = False) -> autoref.Function:
    """Build a formula's BDD directly from our tree, reading x' for a primed variable."""
    match formula:
        case gr1.Const(value):
            return bdd.true if value else bdd.false
        case Var(name):
            return bdd.var(f"{name}'" if primed else name)
        case Next(arg):
            return to_bdd(arg, bdd, True)
        case Not(arg):
            return ~to_bdd(arg, bdd, primed)
        case And(args):
            result = bdd.true
            for arg in args:
                result &= to_bdd(arg, bdd, primed)
            return result
        case Or(args):
            result = bdd.false
            for arg in args:
                result |= to_bdd(arg, bdd, primed)
            return result
        case Implies(left, right):
            return bdd.apply("->", to_bdd(left, bdd, primed), to_bdd(right, bdd, primed))
        case Iff(left, right):
            return bdd.apply("<->", to_bdd(left, bdd, primed), to_bdd(right, bdd, primed))
        case _:
            raise AssertionError(formula)


def test_omega_reads_every_line_we_write_for_the_small_spec() -> None:
    bdd = manager()
    spec = small_spec()
    for part in gr1.PARTS:
        for conjunct in spec.part(part):
            assert omega_bdd.add_expr(prefix(conjunct.formula), bdd) == to_bdd(conjunct.formula, bdd), part


def test_omega_agrees_on_our_buffers() -> None:
    bdd = manager()
    shared = And((Var("a"), Not(Var("b"))))
    formula = Or((Iff(shared, Var("c_1")), Next(shared), Not(shared)))
    assert prefix(formula) == "$ 2 & a ! b | ! ^ ? 0 c_1 | & a' ! b' ! ? 0"
    assert omega_bdd.add_expr(prefix(formula), bdd) == to_bdd(formula, bdd)


@settings(max_examples=150, deadline=None)
@given(st.lists(formulas().map(one_next), min_size=1, max_size=3))
def test_omega_agrees_on_random_formulas(pool: list[gr1.Formula]) -> None:
    bdd = manager()
    # reuse objects so that some lines carry `$` buffers
    formula = Or(tuple(pool + pool[:1])) if len(pool) > 1 else pool[0]
    text = prefix(formula).replace("x0@0.0.4", "bit0")
    expected = to_bdd(gr1.map_vars(formula, lambda v: Var("bit0") if v.name == "x0@0.0.4" else v), bdd)
    assert omega_bdd.add_expr(text, bdd) == expected


Memo = dict[tuple[int, bool], autoref.Function]


def dag_to_bdd(formula: gr1.Formula, bdd: autoref.BDD, memo: Memo) -> autoref.Function:
    """Build a DAG formula's BDD once per shared node (the read files share buffer formulas)."""

    def walk(node: gr1.Formula, primed: bool) -> autoref.Function:
        key = (id(node), primed)
        if key not in memo:
            match node:
                case Next(arg):
                    memo[key] = walk(arg, True)
                case Not(arg):
                    memo[key] = ~walk(arg, primed)
                case And((left, right)):
                    memo[key] = walk(left, primed) & walk(right, primed)
                case Or((left, right)):
                    memo[key] = walk(left, primed) | walk(right, primed)
                case Iff(left, right):
                    memo[key] = bdd.apply("<->", walk(left, primed), walk(right, primed))
                case _:
                    memo[key] = to_bdd(node, bdd, primed)
        return memo[key]

    return walk(formula, False)


@pytest.mark.parametrize("path", BENCH, ids=lambda path: path.name)
def test_our_reader_and_omega_agree_on_every_line_of_slugs_files(path: Path) -> None:
    # omega's lexer takes `@` and `.` as operators, so the integer-bit names are spelt with `_` for it
    text = path.read_text().replace("@", "_").replace(".", "_")
    spec = read_slugsin(text, str(path))
    lines = text.split("\n")
    bdd = autoref.BDD()
    bdd.declare(*(name for variable in spec.variables for name in (variable.name, f"{variable.name}'")))
    memo: Memo = {}
    checked = 0
    for part in gr1.PARTS:
        for conjunct in spec.part(part):
            note = conjunct.provenance.note
            if not note.startswith("line "):
                continue  # the implicit goal of a missing liveness section
            line = lines[int(note.removeprefix("line ")) - 1]
            assert omega_bdd.add_expr(line, bdd) == dag_to_bdd(conjunct.formula, bdd, memo), line[:60]
            checked += 1
    memo.clear()  # dd's manager insists that no node outlives it
    assert checked > 0
