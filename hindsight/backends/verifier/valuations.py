"""Explicit valuations for the verifier: Kleene three-valued evaluation and model enumeration.

In: a `gr1.Formula` and a partial valuation of the current and next steps. Out: True, False or None
(undecided), and iterators over the assignments to chosen variables that make a formula true. Pruning on
undecided prefixes keeps the enumeration proportional to the number of models, not to 2^n. For the many
evaluations on full valuations, `compile_formula` turns a formula into straight-line Python, and
`compile_next_inputs` into one that decides every next-input valuation of a state in one call.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from typing import Any, assert_never

from hindsight.compiler import gr1


def partial_evaluate(formula: gr1.Formula, now: Mapping[str, bool], after: Mapping[str, bool]) -> bool | None:
    """Return a formula's value on a partial pair of steps, or None when unassigned variables decide it."""
    memo: dict[tuple[int, bool], bool | None] = {}  # shared sub-formulas (DAGs) are evaluated once

    def walk(node: gr1.Formula, primed: bool) -> bool | None:
        key = (id(node), primed)
        if key not in memo:
            memo[key] = _kleene(node, primed, walk, after if primed else now)
        return memo[key]

    return walk(formula, False)


def _kleene(
    node: gr1.Formula,
    primed: bool,
    walk: Callable[[gr1.Formula, bool], bool | None],
    values: Mapping[str, bool],
) -> bool | None:
    value: bool | None
    match node:
        case gr1.Const(constant):
            return constant
        case gr1.Var(name):
            return values.get(name)
        case gr1.Next(arg):
            return walk(arg, True)
        case gr1.Not(arg):
            value = walk(arg, primed)
            return None if value is None else not value
        case gr1.And(args):
            result: bool | None = True
            for arg in args:
                value = walk(arg, primed)
                if value is False:
                    return False
                if value is None:
                    result = None
            return result
        case gr1.Or(args):
            result = False
            for arg in args:
                value = walk(arg, primed)
                if value is True:
                    return True
                if value is None:
                    result = None
            return result
        case gr1.Implies(left, right):
            first = walk(left, primed)
            second = walk(right, primed)
            if first is False or second is True:
                return True
            return None if first is None or second is None else False
        case gr1.Iff(left, right):
            first = walk(left, primed)
            second = walk(right, primed)
            return None if first is None or second is None else first == second
        case _:
            assert_never(node)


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


Evaluator = Callable[[Sequence[bool], Sequence[bool]], bool]


def compile_formula(formula: gr1.Formula, variables: Sequence[str]) -> Evaluator:
    """Return a function of (current values, next values), aligned with `variables`, equal to gr1.evaluate.

    The formula becomes straight-line Python, one line per distinct node, so a formula that shares
    sub-formulas (slugsin memory buffers make DAGs) costs its DAG size, not its tree size, per call.
    """
    body = _straight_line(formula, variables, _operation)
    source = "def evaluate(now, after):\n" + body
    namespace: dict[str, Evaluator] = {}
    exec(compile(source, "<compiled formula>", "exec"), namespace)
    return namespace["evaluate"]


Operation = Callable[[gr1.Formula, bool, list[str], Mapping[str, int]], str]


def _straight_line(formula: gr1.Formula, variables: Sequence[str], operation: Operation) -> str:
    """Return a function body with one line per distinct (node, step) in post order, then its return."""
    position = {name: k for k, name in enumerate(variables)}
    lines: list[str] = []
    slots: dict[tuple[int, bool], str] = {}
    keep: list[gr1.Formula] = []  # ids stay unique while the nodes are alive
    for node, primed, operands in gr1.post_order(formula):
        keep.append(node)
        values = [slots[id(child), child_primed] for child, child_primed in operands]
        slot = slots[id(node), primed] = f"v{len(slots)}"
        lines.append(f"    {slot} = {operation(node, primed, values, position)}")
    return "\n".join(lines) + f"\n    return {slots[id(formula), False]}\n"


NextInputs = Callable[[Sequence[bool]], int]


def compile_next_inputs(formula: gr1.Formula, variables: Sequence[str], inputs: Sequence[str]) -> NextInputs:
    """Return a function of a state's values giving the set of next inputs that make the formula true.

    The set is a bit mask over the 2^len(inputs) next-input valuations in lexicographic order (bit m is
    the valuation whose k-th input is bit len(inputs)-1-k of m), with every next variable that is not an
    input false. Each node is one operation on Python integers, so a state's whole set of moves costs
    one pass over the formula's DAG instead of one pass per move.
    """
    width = len(inputs)
    full = (1 << (1 << width)) - 1
    masks = [0] * len(variables)
    for k, name in enumerate(inputs):
        shift = width - 1 - k
        masks[variables.index(name)] = sum(1 << m for m in range(1 << width) if m >> shift & 1)
    body = _straight_line(formula, variables, _mask_operation)
    source = "def admitted(values):\n    now = [FULL if value else 0 for value in values]\n" + body
    namespace: dict[str, Any] = {"FULL": full, "AFTER": masks}
    exec(compile(source, "<compiled next inputs>", "exec"), namespace)
    admitted: NextInputs = namespace["admitted"]
    return admitted


def _mask_operation(node: gr1.Formula, primed: bool, values: list[str], position: Mapping[str, int]) -> str:
    match node:
        case gr1.Const(value):
            return "FULL" if value else "0"
        case gr1.Var(name):
            return f"{'AFTER' if primed else 'now'}[{position[name]}]"
        case gr1.Next():
            return values[0]
        case gr1.Not():
            return f"FULL ^ {values[0]}"
        case gr1.And():
            return " & ".join(values) if values else "FULL"
        case gr1.Or():
            return " | ".join(values) if values else "0"
        case gr1.Implies():
            return f"(FULL ^ {values[0]}) | {values[1]}"
        case gr1.Iff():
            return f"FULL ^ ({values[0]} ^ {values[1]})"
        case _:
            assert_never(node)


def _operation(node: gr1.Formula, primed: bool, values: list[str], position: Mapping[str, int]) -> str:
    match node:
        case gr1.Const(value):
            return repr(value)
        case gr1.Var(name):
            return f"{'after' if primed else 'now'}[{position[name]}]"
        case gr1.Next():
            return values[0]
        case gr1.Not():
            return f"not {values[0]}"
        case gr1.And():
            return " and ".join(values) if values else "True"
        case gr1.Or():
            return " or ".join(values) if values else "False"
        case gr1.Implies():
            return f"not {values[0]} or {values[1]}"
        case gr1.Iff():
            return f"{values[0]} == {values[1]}"
        case _:
            assert_never(node)
