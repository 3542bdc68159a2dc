"""The traversal kit of the front languages (`syntax`, `expanded`, `ir`), next to their node classes.

In: an expression, a requirement or a sentence body of any of the three languages. Out: its children
(`children`, `preorder`, `postorder`), or the node rebuilt with each child rewritten (`map_children`,
`map_req`, `map_body`). The rebuilders are typed per node class, so rewriting the children of a
`Not[A]` with an `A -> B` gives a `Not[B]`: a pass matches only the cases it changes and hands the
rest to `map_children`, and mypy checks that what the pass removes is gone from its result.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from typing import TypeVar, assert_never, overload

from hindsight.compiler import syntax as s
from hindsight.compiler.source import Span
from hindsight.compiler.syntax import NO_SPAN

A = TypeVar("A")
B = TypeVar("B")
# The nodes without expression children, which every rebuilder returns unchanged.
Leaf = TypeVar("Leaf", s.Name, s.Bool, s.Edge, s.Quantified, s.AddTo, s.GroupEdit, s.Locative)

# ---------------------------------------------------------------- expressions


def children(expr: s.Expr) -> tuple[s.Expr, ...]:
    """Return the sub-expressions of an expression, left to right (an edge's name is not one)."""
    match expr:
        case s.Phrase(_, _, _, arg) | s.Perfect(_, _, arg) | s.Not(arg):
            return (arg,)
        case s.And(left, right) | s.Or(left, right) | s.Implies(left, right) | s.Iff(left, right):
            return (left, right)
        case _:
            return ()


def preorder(expr: s.Expr) -> Iterator[s.Expr]:
    """Yield an expression, then its sub-expressions, depth first, left to right (without recursion)."""
    stack = [expr]
    while stack:
        node = stack.pop()
        yield node
        stack.extend(reversed(children(node)))


def postorder(expr: s.Expr) -> Iterator[s.Expr]:
    """Yield the sub-expressions of an expression depth first, left to right, each before its parent."""
    stack: list[tuple[s.Expr, bool]] = [(expr, False)]
    while stack:
        node, expanded = stack.pop()
        if expanded:
            yield node
            continue
        stack.append((node, True))
        stack.extend((child, False) for child in reversed(children(node)))


def depth(expr: s.Expr) -> int:
    """Return how many levels an expression nests (a name is 1), measured without recursion."""
    deepest = 0
    stack = [(expr, 1)]
    while stack:
        node, level = stack.pop()
        deepest = max(deepest, level)
        stack.extend((child, level + 1) for child in children(node))
    return deepest


# ---------------------------------------------------------------- long and/or chains

# A chain of more `and`s or `or`s than this is rebuilt as a balanced tree, so that it nests about
# log2(n) levels instead of n and every later pass may recurse over it; a shorter chain keeps the
# left-nested shape the parser gives (so its dumps and goldens stay as they are).
CHAIN_LIMIT = 64


def balanced(join: Callable[[A, A, Span], A], operands: Sequence[A], span: Span | None = None) -> A:
    """Join operands with `join` (s.And or s.Or): left-nested up to CHAIN_LIMIT, balanced beyond.

    `span` is the span of every node made; by default a node spans its two operands.
    """
    assert operands, "a chain has at least one operand"
    if len(operands) <= CHAIN_LIMIT:
        result = operands[0]
        for operand in operands[1:]:
            result = join(result, operand, span or _joined(result, operand))
        return result
    level = list(operands)
    while len(level) > 1:
        paired = [
            join(level[i], level[i + 1], span or _joined(level[i], level[i + 1]))
            for i in range(0, len(level) - 1, 2)
        ]
        if len(level) % 2:
            paired.append(level[-1])
        level = paired
    return level[0]


def _joined(left: object, right: object) -> Span:
    first, last = getattr(left, "span", NO_SPAN), getattr(right, "span", NO_SPAN)
    return Span(min(first.start, last.start), max(first.end, last.end))


def balance_chains(expr: s.Expr) -> s.Expr:
    """Rebuild every `and`/`or` chain longer than CHAIN_LIMIT as a balanced tree, without recursion.

    A chain is what the parser nests to the left: `a or b or c` is Or(Or(a, b), c). Shorter chains,
    and chains in parentheses on the right, keep their shape.
    """
    done: dict[int, s.Expr] = {}
    stack: list[tuple[s.Expr, bool]] = [(expr, False)]
    while stack:
        node, ready = stack.pop()
        if id(node) in done:
            continue
        spine = _left_spine(node)
        if not ready:
            stack.append((node, True))
            below = spine if len(spine) > CHAIN_LIMIT else children(node)
            stack.extend((child, False) for child in below if id(child) not in done)
            continue
        if len(spine) > CHAIN_LIMIT and isinstance(node, s.And | s.Or):
            join: Callable[[s.Expr, s.Expr, Span], s.Expr] = s.And if isinstance(node, s.And) else s.Or
            done[id(node)] = balanced(join, [done[id(operand)] for operand in spine])
        else:
            done[id(node)] = map_children(node, lambda child: done[id(child)])
    return done[id(expr)]


def _left_spine(node: s.Expr) -> list[s.Expr]:
    """Return the operands of the left-nested chain of `node`'s connective, left to right.

    Only the operands are listed; a node that is no `and`/`or` is its own one-operand chain.
    """
    if not isinstance(node, s.And | s.Or):
        return [node]
    join = type(node)
    rights: list[s.Expr] = []
    current: s.Expr = node
    while isinstance(current, join):
        rights.append(current.right)
        current = current.left
    return [current, *reversed(rights)]


@overload
def map_children(expr: Leaf, rewrite: Callable[[A], B]) -> Leaf: ...
@overload
def map_children(expr: s.Phrase[A], rewrite: Callable[[A], B]) -> s.Phrase[B]: ...
@overload
def map_children(expr: s.Perfect[A], rewrite: Callable[[A], B]) -> s.Perfect[B]: ...
@overload
def map_children(expr: s.Not[A], rewrite: Callable[[A], B]) -> s.Not[B]: ...
@overload
def map_children(expr: s.And[A], rewrite: Callable[[A], B]) -> s.And[B]: ...
@overload
def map_children(expr: s.Or[A], rewrite: Callable[[A], B]) -> s.Or[B]: ...
@overload
def map_children(expr: s.Implies[A], rewrite: Callable[[A], B]) -> s.Implies[B]: ...
@overload
def map_children(expr: s.Iff[A], rewrite: Callable[[A], B]) -> s.Iff[B]: ...
def map_children(expr: object, rewrite: Callable[[A], B]) -> object:
    """Rebuild an expression with each sub-expression rewritten, left to right; a leaf comes back as is."""
    match expr:
        case s.Phrase(kind, tense, negated, arg):
            return s.Phrase(kind, tense, negated, rewrite(arg), expr.span)
        case s.Perfect(kind, negated, arg):
            return s.Perfect(kind, negated, rewrite(arg), expr.span)
        case s.Not(arg):
            return s.Not(rewrite(arg), expr.span)
        case s.And(left, right):
            return s.And(rewrite(left), rewrite(right), expr.span)
        case s.Or(left, right):
            return s.Or(rewrite(left), rewrite(right), expr.span)
        case s.Implies(left, right):
            return s.Implies(rewrite(left), rewrite(right), expr.span)
        case s.Iff(left, right):
            return s.Iff(rewrite(left), rewrite(right), expr.span)
        case s.Name() | s.Bool() | s.Edge() | s.Quantified() | s.AddTo() | s.GroupEdit() | s.Locative():
            return expr
    raise AssertionError(f"unexpected expression {expr!r}")  # `object`: the overloads are generic


def names(expr: s.Expr) -> list[s.Name]:
    """Return the proposition names of an expression, left to right (groups of quantifiers excluded)."""
    found: list[s.Name] = []
    for node in preorder(expr):
        match node:
            case s.Name():
                found.append(node)
            case s.Edge(_, name):
                found.append(name)
            case s.Locative(_, regions):
                found.extend(regions)
    return found


def added_groups(expr: s.Expr) -> list[s.AddTo]:
    """Return the `add to G` phrases of an expression, left to right."""
    return [node for node in preorder(expr) if isinstance(node, s.AddTo)]


# ---------------------------------------------------------------- requirements and sentences


def req_expr(req: s.ReqOf[A]) -> A | None:
    """Return the expression a requirement is about (None for `stay there`)."""
    match req:
        case s.Safety(expr) | s.Liveness(expr) | s.GoToAndStay(expr):
            return expr
        case s.StayThere():
            return None
    assert_never(req)


@overload
def map_req(req: s.Safety[A], rewrite: Callable[[A], B]) -> s.Safety[B]: ...
@overload
def map_req(req: s.Liveness[A], rewrite: Callable[[A], B]) -> s.Liveness[B]: ...
@overload
def map_req(req: s.GoToAndStay[A], rewrite: Callable[[A], B]) -> s.GoToAndStay[B]: ...
@overload
def map_req(req: s.StayThere, rewrite: Callable[[A], B]) -> s.StayThere: ...
def map_req(req: object, rewrite: Callable[[A], B]) -> object:
    """Rebuild a requirement with its expression rewritten (`stay there` has none)."""
    match req:
        case s.Safety(expr, side):
            return s.Safety(rewrite(expr), side, req.span)
        case s.Liveness(expr, side, keyword):
            return s.Liveness(rewrite(expr), side, keyword, req.span)
        case s.GoToAndStay(expr):
            return s.GoToAndStay(rewrite(expr), req.span)
        case s.StayThere():
            return req
    raise AssertionError(f"unexpected requirement {req!r}")  # `object`: the overloads are generic


@overload
def map_body(body: s.EnvInit[A], cond: Callable[[A], B], req: Callable[[A], B]) -> s.EnvInit[B]: ...
@overload
def map_body(body: s.RobotInit[A], cond: Callable[[A], B], req: Callable[[A], B]) -> s.RobotInit[B]: ...
@overload
def map_body(body: s.Requirement[A], cond: Callable[[A], B], req: Callable[[A], B]) -> s.Requirement[B]: ...
@overload
def map_body(body: s.IfThen[A], cond: Callable[[A], B], req: Callable[[A], B]) -> s.IfThen[B]: ...
@overload
def map_body(body: s.Unless[A], cond: Callable[[A], B], req: Callable[[A], B]) -> s.Unless[B]: ...
@overload
def map_body(body: s.IfAndOnlyIf[A], cond: Callable[[A], B], req: Callable[[A], B]) -> s.IfAndOnlyIf[B]: ...
@overload
def map_body(body: s.SetReset[A], cond: Callable[[A], B], req: Callable[[A], B]) -> s.SetReset[B]: ...
@overload
def map_body(body: s.Toggle[A], cond: Callable[[A], B], req: Callable[[A], B]) -> s.Toggle[B]: ...
@overload
def map_body(body: s.Memory[A], cond: Callable[[A], B], req: Callable[[A], B]) -> s.Memory[B]: ...
@overload
def map_body(body: s.GroupDef, cond: Callable[[A], B], req: Callable[[A], B]) -> s.GroupDef: ...
def map_body(body: object, cond: Callable[[A], B], req: Callable[[A], B]) -> object:
    """Rebuild a sentence body: `req` rewrites its requirement's expression, `cond` every other one.

    Conditions are rewritten before the requirement (a rewrite that records what it meets sees them
    in that order); set/reset and toggle targets and group members are names, kept as they are.
    """
    match body:
        case s.EnvInit(expr):
            return s.EnvInit(cond(expr), body.span)
        case s.RobotInit(region, actions):
            return s.RobotInit(_maybe(region, cond), _maybe(actions, cond), body.span)
        case s.Requirement(requirement):
            return s.Requirement(map_req(requirement, req), body.span)
        case s.IfThen(condition, requirement):
            condition = cond(condition)
            return s.IfThen(condition, map_req(requirement, req), body.span)
        case s.Unless(requirement, condition):
            condition = cond(condition)
            return s.Unless(map_req(requirement, req), condition, body.span)
        case s.IfAndOnlyIf(requirement, condition):
            condition = cond(condition)
            return s.IfAndOnlyIf(map_req(requirement, req), condition, body.span)
        case s.SetReset(target, set_, reset):
            return s.SetReset(target, cond(set_), cond(reset), body.span)
        case s.Toggle(target, trigger):
            return s.Toggle(target, cond(trigger), body.span)
        case s.Memory(form, condition, requirement, until):
            condition = _maybe(condition, cond)
            requirement = map_req(requirement, req)
            return s.Memory(form, condition, requirement, _maybe(until, cond), body.span)
        case s.GroupDef():
            return body
    raise AssertionError(f"unexpected sentence {body!r}")  # `object`: the overloads are generic


def _maybe(expr: A | None, rewrite: Callable[[A], B]) -> B | None:
    return None if expr is None else rewrite(expr)


def body_exprs(body: s.Body) -> list[s.Expr]:
    """Return every expression of a sentence, in source order (set/reset and toggle targets included)."""
    found: list[s.Expr | None]
    match body:
        case s.EnvInit(expr):
            found = [expr]
        case s.RobotInit(region, actions):
            found = [region, actions]
        case s.Requirement(req):
            found = [req_expr(req)]
        case s.IfThen(cond, req):
            found = [cond, req_expr(req)]
        case s.Unless(req, cond) | s.IfAndOnlyIf(req, cond):
            found = [req_expr(req), cond]
        case s.SetReset(target, set_, reset):
            found = [target, set_, reset]
        case s.Toggle(target, trigger):
            found = [target, trigger]
        case s.Memory(_, cond, req, until):
            found = [cond, req_expr(req), until]
        case s.GroupDef(name, members):
            found = [name, *members]
        case _:
            assert_never(body)
    return [expr for expr in found if expr is not None]
