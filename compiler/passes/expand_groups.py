"""expand_groups: region groups and quantifiers (thesis Section 4.1.1, Algorithm 1) become plain names.

In: a checked `syntax.Spec`. Out: an `expanded.Spec`, the same language without `Quantified`. `any G`
becomes the disjunction of G's members; `all G` in a condition or an initial condition their conjunction;
`all G` in a requirement and `each G` anywhere copy the sentence once per member, in member order
(so "visit all G" gives one goal per member). Several quantifiers in one sentence are allowed: the
copies range over every combination, the first quantifier varying slowest.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable

from compiler import expanded as x
from compiler import syntax as s
from compiler import walk
from compiler.diagnostics import Diagnostics

Rewrite = Callable[[s.Quantified, bool], x.Expr]  # (quantifier, in a requirement) -> replacement


def expand_groups(spec: s.Spec, diagnostics: Diagnostics) -> x.Spec:
    """Replace every quantifier by the members of its group."""
    groups = {
        sentence.body.name.name: tuple(m.name for m in sentence.body.members)
        for sentence in spec.sentences
        if isinstance(sentence.body, s.GroupDef)
    }
    sentences: list[x.Sentence] = []
    for sentence in spec.sentences:
        sentences.extend(_expand_sentence(sentence, groups, spec, diagnostics))
    return s.Spec(spec.source, spec.header, tuple(sentences))


def _expand_sentence(
    sentence: s.Sentence, groups: dict[str, tuple[str, ...]], spec: s.Spec, diagnostics: Diagnostics
) -> list[x.Sentence]:
    found = _quantifiers(sentence.body)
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
        return []  # the pipeline stops after this pass
    # Quantifiers that copy the sentence, one key per group and quantifier, in order of appearance.
    copying: list[tuple[str, str]] = []
    for quantified, in_req in found:
        key = (quantified.quantifier, quantified.group.name)
        if (
            quantified.quantifier == "each" or (quantified.quantifier == "all" and in_req)
        ) and key not in copying:
            copying.append(key)
    choices = [groups[group] for _, group in copying]
    copies: list[x.Sentence] = []
    for members in itertools.product(*choices):
        chosen = dict(zip(copying, members, strict=True))

        def rewrite(
            quantified: s.Quantified, in_req: bool, chosen: dict[tuple[str, str], str] = chosen
        ) -> x.Expr:
            key = (quantified.quantifier, quantified.group.name)
            if key in chosen and (quantified.quantifier == "each" or in_req):
                return s.Name(chosen[key], quantified.span)
            names = [s.Name(m, quantified.span) for m in groups[quantified.group.name]]
            join = s.Or if quantified.quantifier == "any" else s.And
            result: x.Expr = names[0]
            for name in names[1:]:
                result = join(result, name, quantified.span)
            return result

        instance = ", ".join(f"{q} {g} = {m}" for (q, g), m in chosen.items())
        body = _map_body(sentence.body, rewrite)
        copies.append(s.Sentence(sentence.index, sentence.text, body, sentence.span, instance))
    return copies


def _quantifiers(body: s.Body) -> list[tuple[s.Quantified, bool]]:
    """Return the quantifiers of a sentence, each with whether it is in the requirement, in the order
    the body is rewritten (conditions first, each expression left to right)."""
    found: list[tuple[s.Quantified, bool]] = []

    def recorder(in_req: bool) -> Callable[[s.Expr], s.Expr]:
        def record(expr: s.Expr) -> s.Expr:
            found.extend((node, in_req) for node in walk.preorder(expr) if isinstance(node, s.Quantified))
            return expr

        return record

    walk.map_body(body, recorder(False), recorder(True))
    return found


def _map_body(body: s.Body, rewrite: Rewrite) -> x.Body:
    return walk.map_body(
        body,
        lambda e: _map_expr(e, lambda q: rewrite(q, False)),
        lambda e: _map_expr(e, lambda q: rewrite(q, True)),
    )


def _map_expr(expr: s.Expr, rewrite: Callable[[s.Quantified], x.Expr]) -> x.Expr:
    match expr:
        case s.Quantified():
            return rewrite(expr)
        case _:
            return walk.map_children(expr, lambda child: _map_expr(child, rewrite))
