"""expand_groups: region groups, quantifiers, locatives and group edits become plain names.

In: a checked `syntax.Spec` and its map. Out: an `expanded.Spec`, the same language without
`Quantified`, `Locative` and `GroupEdit`. `any G` becomes the disjunction of G's members; `all G` in a
condition or an initial condition their conjunction; `all G` in a requirement and `each G` anywhere copy
the sentence once per member, in member order (so "visit all G" gives one goal per member). Several
quantifiers in one sentence are allowed: the copies range over every combination, the first quantifier
varying slowest. A quantifier may name its group in the singular or plural (LTLMoP's `any Corner` for
`Group Corners`). A locative (`near A`, `within D of A`, `between A and B`) becomes the disjunction of
the map regions it reaches (compiler/locative_regions.py), in a sentence or as a member of a group;
LTLMoP's group edits `add to G` (a sentence) and `remove from G` become the robot outputs `_add_to_G` /
`_remove_from_G`, declared as custom propositions.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import replace

from hindsight.compiler import expanded as x
from hindsight.compiler import maps, walk
from hindsight.compiler import syntax as s
from hindsight.compiler.diagnostics import Diagnostics
from hindsight.compiler.errorcodes import EMPTY_GROUP, EMPTY_LOCATIVE
from hindsight.compiler.locative_regions import locative_regions
from hindsight.compiler.passes.check_names import group_named
from hindsight.compiler.source import Span

Rewrite = Callable[[s.Quantified, bool], x.Expr]  # (quantifier, in a requirement) -> replacement
Member = s.Name | s.Locative


def expand_groups(spec: s.Spec, diagnostics: Diagnostics, world: maps.Map | None = None) -> x.Spec:
    """Replace every quantifier by the members of its group, every locative by its regions."""
    reached = _reached_regions(spec, world, diagnostics)
    groups: dict[str, tuple[Member, ...]] = {
        sentence.body.name.name: sentence.body.members
        for sentence in spec.sentences
        if isinstance(sentence.body, s.GroupDef)
    }
    sentences: list[x.Sentence] = []
    for sentence in spec.sentences:
        sentences.extend(_expand_sentence(sentence, groups, reached, spec, diagnostics))
    return s.Spec(spec.source, _with_group_edits(spec), tuple(sentences))


def _reached_regions(
    spec: s.Spec, world: maps.Map | None, diagnostics: Diagnostics
) -> dict[str, tuple[str, ...]]:
    """Return the regions each locative of the spec reaches; a locative that reaches none is an error."""
    reached: dict[str, tuple[str, ...]] = {}
    for sentence in spec.sentences:
        for expr in walk.body_exprs(sentence.body):
            for node in walk.preorder(expr):
                if not isinstance(node, s.Locative) or node.name in reached:
                    continue
                regions = locative_regions(node, world) if world is not None else ()
                reached[node.name] = regions
                if not regions:
                    words = " and ".join(n.name for n in node.regions)
                    diagnostics.error(
                        EMPTY_LOCATIVE,
                        f"'{_said(node, spec)}' reaches no region of the map"
                        + (" (the spec names no map)" if world is None else ""),
                        spec.source,
                        node.span,
                        f"{words} leave no region between them: name the regions instead"
                        if node.kind == "between"
                        else "a larger distance reaches the neighbouring regions",
                    )
    return reached


def _said(locative: s.Locative, spec: s.Spec) -> str:
    return " ".join(spec.source.text[locative.span.start : locative.span.end].split())


def _with_group_edits(spec: s.Spec) -> s.Header:
    """Return the header with the outputs of `add to G` / `remove from G` declared as customs."""
    declared = {d.name for d in (*spec.header.sensors, *spec.header.actions, *spec.header.customs)}
    edits: dict[str, s.Declared] = {}
    for sentence in spec.sentences:
        for expr in walk.body_exprs(sentence.body):
            for node in walk.preorder(expr):
                if isinstance(node, s.GroupEdit) and node.output not in declared:
                    edits.setdefault(node.output, s.Declared(node.output, node.span))
    if not edits:
        return spec.header
    return replace(spec.header, customs=(*spec.header.customs, *edits.values()))


def _expand_sentence(
    sentence: s.Sentence,
    groups: dict[str, tuple[Member, ...]],
    reached: dict[str, tuple[str, ...]],
    spec: s.Spec,
    diagnostics: Diagnostics,
) -> list[x.Sentence]:
    found = _quantifiers(sentence.body)

    def group_of(quantified: s.Quantified) -> str:
        return group_named(quantified.group.name, groups) or quantified.group.name

    for quantified, _ in found:
        if not groups.get(group_of(quantified)):
            diagnostics.error(
                EMPTY_GROUP,
                f"'{quantified.quantifier} {quantified.group.name}' ranges over a group with no members",
                spec.source,
                quantified.span,
                f"add a member to 'Group {group_of(quantified)} is ...'",
            )
    if diagnostics.has_errors:
        return []  # the pipeline stops after this pass

    def member_expr(member: Member, span: Span) -> x.Expr:
        if isinstance(member, s.Name):
            return s.Name(member.name, span)
        return _regions_expr(reached.get(member.name, ()), span)

    # Quantifiers that copy the sentence, one key per group and quantifier, in order of appearance.
    copying: list[tuple[str, str]] = []
    for quantified, in_req in found:
        key = (quantified.quantifier, group_of(quantified))
        if (
            quantified.quantifier == "each" or (quantified.quantifier == "all" and in_req)
        ) and key not in copying:
            copying.append(key)
    choices = [groups[group] for _, group in copying]
    copies: list[x.Sentence] = []
    for members in itertools.product(*choices):
        chosen = dict(zip(copying, members, strict=True))

        def rewrite(
            quantified: s.Quantified, in_req: bool, chosen: dict[tuple[str, str], Member] = chosen
        ) -> x.Expr:
            key = (quantified.quantifier, group_of(quantified))
            if key in chosen and (quantified.quantifier == "each" or in_req):
                return member_expr(chosen[key], quantified.span)
            operands = [member_expr(m, quantified.span) for m in groups[key[1]]]
            join = s.Or if quantified.quantifier == "any" else s.And
            return walk.balanced(join, operands, quantified.span)

        instance = ", ".join(f"{q} {g} = {m.name}" for (q, g), m in chosen.items())
        body = _map_body(sentence.body, rewrite, reached)
        copies.append(s.Sentence(sentence.index, sentence.text, body, sentence.span, instance))
    return copies


def _regions_expr(regions: tuple[str, ...], span: Span) -> x.Expr:
    """The disjunction of a locative's regions (false when it reaches none: already an error)."""
    if not regions:
        return s.Bool(False, span)
    names: list[x.Expr] = [s.Name(region, span) for region in regions]
    return walk.balanced(s.Or, names, span)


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


def _map_body(body: s.Body, rewrite: Rewrite, reached: dict[str, tuple[str, ...]]) -> x.Body:
    if isinstance(body, s.GroupDef):  # a locative member becomes the regions it reaches
        if not any(isinstance(member, s.Locative) for member in body.members):
            return body
        members: list[Member] = []
        for member in body.members:
            if isinstance(member, s.Locative):
                members.extend(s.Name(region, member.span) for region in reached.get(member.name, ()))
            else:
                members.append(member)
        return replace(body, members=tuple(dict.fromkeys(members)))
    return walk.map_body(
        body,
        lambda e: _map_expr(e, lambda q: rewrite(q, False), reached),
        lambda e: _map_expr(e, lambda q: rewrite(q, True), reached),
    )


def _map_expr(
    expr: s.Expr, rewrite: Callable[[s.Quantified], x.Expr], reached: dict[str, tuple[str, ...]]
) -> x.Expr:
    match expr:
        case s.Quantified():
            return rewrite(expr)
        case s.Locative():
            return _regions_expr(reached.get(expr.name, ()), expr.span)
        case s.GroupEdit():
            return s.Name(expr.output, expr.span)
        case _:
            return walk.map_children(expr, lambda child: _map_expr(child, rewrite, reached))
