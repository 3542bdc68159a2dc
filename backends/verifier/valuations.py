"""Explicit valuations for the verifier: Kleene three-valued evaluation and model enumeration.

In: a `gr1.Formula` and a partial valuation of the current and next steps. Out: True, False or None
(undecided), and iterators over the assignments to chosen variables that make a formula true. Pruning on
undecided prefixes keeps the enumeration proportional to the number of models, not to 2^n.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from typing import assert_never

from compiler import gr1


def partial_evaluate(formula: gr1.Formula, now: Mapping[str, bool], after: Mapping[str, bool]) -> bool | None:
    """Return a formula's value on a partial pair of steps, or None when unassigned variables decide it."""
    match formula:
        case gr1.Const(value):
            return value
        case gr1.Var(name):
            return now.get(name)
        case gr1.Next(arg):
            return partial_evaluate(arg, after, after)
        case gr1.Not(arg):
            value = partial_evaluate(arg, now, after)
            return None if value is None else not value
        case gr1.And(args):
            result: bool | None = True
            for arg in args:
                value = partial_evaluate(arg, now, after)
                if value is False:
                    return False
                if value is None:
                    result = None
            return result
        case gr1.Or(args):
            result = False
            for arg in args:
                value = partial_evaluate(arg, now, after)
                if value is True:
                    return True
                if value is None:
                    result = None
            return result
        case gr1.Implies(left, right):
            return partial_evaluate(gr1.Or((gr1.Not(left), right)), now, after)
        case gr1.Iff(left, right):
            first = partial_evaluate(left, now, after)
            second = partial_evaluate(right, now, after)
            return None if first is None or second is None else first == second
        case gr1.Stay():
            raise ValueError("STAY must be expanded by encode_regions before verification")
        case _:
            assert_never(formula)


def models(
    formula: gr1.Formula,
    names: Sequence[str],
    now: Mapping[str, bool],
    after: Mapping[str, bool],
    *,
    primed: bool,
) -> Iterator[dict[str, bool]]:
    """Yield every assignment to `names` (of the next step if `primed`) that makes the formula true.

    Assignments come in lexicographic order, the first name most significant, False before True. The
    formula must be decided once `names` are assigned; a variable left free is our caller's bug.
    """
    for assignment, verdict in _candidates(formula, names, now, after, primed):
        if verdict is None:
            free = sorted({name for name, _ in gr1.atoms(formula)} - set(now) - set(names))
            raise ValueError(f"{gr1.show(formula)} depends on unassigned variables {free}")
        yield assignment


def project(formula: gr1.Formula, names: Sequence[str], hidden: Sequence[str]) -> Iterator[dict[str, bool]]:
    """Yield every assignment to `names` (current step) for which some assignment to `hidden` satisfies it."""
    for assignment, verdict in _candidates(formula, names, {}, {}, False):
        if verdict or next(models(formula, hidden, assignment, {}, primed=False), None) is not None:
            yield assignment


def _candidates(
    formula: gr1.Formula,
    names: Sequence[str],
    now: Mapping[str, bool],
    after: Mapping[str, bool],
    primed: bool,
) -> Iterator[tuple[dict[str, bool], bool | None]]:
    """Yield each assignment to `names` on which the formula is not false, with its value or None."""
    current = dict(now)
    following = dict(after)
    slot = following if primed else current

    def extend(depth: int) -> Iterator[tuple[dict[str, bool], bool | None]]:
        verdict = partial_evaluate(formula, current, following)
        if verdict is False:
            return
        if depth == len(names):
            yield {name: slot[name] for name in names}, verdict
            return
        for value in (False, True):
            slot[names[depth]] = value
            yield from extend(depth + 1)
        del slot[names[depth]]

    return extend(0)
