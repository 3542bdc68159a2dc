"""expand_groups: region groups and quantifiers (thesis Section 4.1.1, Algorithm 1) become plain names.

In: a checked `syntax.Spec`. Out: the same language without `Quantified`. `any G` becomes the
disjunction of G's members; `all G` in a condition or an initial condition their conjunction;
`all G` in a requirement and `each G` anywhere copy the sentence once per member, in member order
(so "visit all G" gives one goal per member). Several quantifiers in one sentence are allowed: the
copies range over every combination, the first quantifier varying slowest.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import replace
from typing import assert_never

from compiler import syntax as s
from compiler.diagnostics import Diagnostics

Rewrite = Callable[[s.Quantified, bool], s.Expr]  # (quantifier, in a requirement) -> replacement


def expand_groups(spec: s.Spec, diagnostics: Diagnostics) -> s.Spec:
    """Replace every quantifier by the members of its group."""
    groups = {
        sentence.body.name.name: tuple(m.name for m in sentence.body.members)
        for sentence in spec.sentences
        if isinstance(sentence.body, s.GroupDef)
    }
    sentences: list[s.Sentence] = []
    for sentence in spec.sentences:
        sentences.extend(_expand_sentence(sentence, groups, spec, diagnostics))
    return replace(spec, sentences=tuple(sentences))


def _expand_sentence(
    sentence: s.Sentence, groups: dict[str, tuple[str, ...]], spec: s.Spec, diagnostics: Diagnostics
) -> list[s.Sentence]:
    found: list[tuple[s.Quantified, bool]] = []
    _map_body(sentence.body, lambda q, in_req: _record(found, q, in_req))
    if not found:
        return [sentence]
    for quantified, _ in found:
        if not groups.get(quantified.group.name):
            diagnostics.error(
                "empty-group",
                f"'{quantified.quantifier} {quantified.group.name}' ranges over a group with no members",
                spec.source,
                quantified.span,
                f"add a member to 'Group {quantified.group.name} is ...'",
            )
    if diagnostics.has_errors:
        return [sentence]
    # Quantifiers that copy the sentence, one key per group and quantifier, in order of appearance.
    copying: list[tuple[str, str]] = []
    for quantified, in_req in found:
        key = (quantified.quantifier, quantified.group.name)
        if (
            quantified.quantifier == "each" or (quantified.quantifier == "all" and in_req)
        ) and key not in copying:
            copying.append(key)
    choices = [groups[group] for _, group in copying]
    copies: list[s.Sentence] = []
    for members in itertools.product(*choices):
        chosen = dict(zip(copying, members, strict=True))

        def rewrite(
            quantified: s.Quantified, in_req: bool, chosen: dict[tuple[str, str], str] = chosen
        ) -> s.Expr:
            key = (quantified.quantifier, quantified.group.name)
            if key in chosen and (quantified.quantifier == "each" or in_req):
                return s.Name(chosen[key], quantified.span)
            names = [s.Name(m, quantified.span) for m in groups[quantified.group.name]]
            join = s.Or if quantified.quantifier == "any" else s.And
            result: s.Expr = names[0]
            for name in names[1:]:
                result = join(result, name, quantified.span)
            return result

        instance = ", ".join(f"{q} {g} = {m}" for (q, g), m in chosen.items())
        copies.append(replace(sentence, body=_map_body(sentence.body, rewrite), instance=instance))
    return copies


def _record(found: list[tuple[s.Quantified, bool]], quantified: s.Quantified, in_req: bool) -> s.Expr:
    found.append((quantified, in_req))
    return quantified


def _map_body(body: s.Body, rewrite: Rewrite) -> s.Body:
    def cond(expr: s.Expr) -> s.Expr:
        return _map_expr(expr, lambda q: rewrite(q, False))

    match body:
        case s.EnvInit(expr):
            return replace(body, expr=cond(expr))
        case s.RobotInit(region, actions):
            return replace(
                body,
                region=None if region is None else cond(region),
                actions=None if actions is None else cond(actions),
            )
        case s.Requirement(req):
            return replace(body, req=_map_req(req, rewrite))
        case s.IfThen(c, req) | s.Unless(req, c) | s.IfAndOnlyIf(req, c):
            return replace(body, cond=cond(c), req=_map_req(req, rewrite))
        case s.SetReset(_, set_, reset):
            return replace(body, set=cond(set_), reset=cond(reset))
        case s.Toggle(_, trigger):
            return replace(body, trigger=cond(trigger))
        case s.Memory(_, c, req, until):
            return replace(
                body,
                cond=None if c is None else cond(c),
                req=_map_req(req, rewrite),
                until=None if until is None else cond(until),
            )
        case s.GroupDef():
            return body
        case _:
            assert_never(body)


def _map_req(req: s.Req, rewrite: Rewrite) -> s.Req:
    return s.map_req(req, lambda expr: _map_expr(expr, lambda q: rewrite(q, True)))


def _map_expr(expr: s.Expr, rewrite: Callable[[s.Quantified], s.Expr]) -> s.Expr:
    match expr:
        case s.Quantified():
            return rewrite(expr)
        case s.Name() | s.Bool() | s.Edge() | s.AddTo():
            return expr
        case s.Phrase(_, _, _, arg) | s.Perfect(_, _, arg):
            return replace(expr, arg=_map_expr(arg, rewrite))
        case s.Not(arg):
            return replace(expr, arg=_map_expr(arg, rewrite))
        case s.And(left, right) | s.Or(left, right) | s.Implies(left, right) | s.Iff(left, right):
            return replace(expr, left=_map_expr(left, rewrite), right=_map_expr(right, rewrite))
        case _:
            assert_never(expr)
