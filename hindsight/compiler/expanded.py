"""The expanded language: the surface language once groups are expanded, so without quantifiers.

    spec      = Spec(header, sentences)                -- as in `syntax`
    expr      = Name | Bool | Phrase(kind, tense, negated, expr) | Edge(edge, name)
              | Not(expr) | And(expr, expr) | Or(expr, expr) | Implies(expr, expr) | Iff(expr, expr)
              | Perfect(kind, negated, expr) | AddTo(group)
    body      = the classic sentences of `syntax` | Memory(form, cond?, req, until?)

What changed from `syntax`: `Quantified` is gone (expand_groups made it the members of its group, or
copies of the sentence). The node classes are `syntax`'s; only the unions differ.
"""

from __future__ import annotations

from typing import TypeAlias, Union

from hindsight.compiler import syntax as s

Expr: TypeAlias = Union[
    s.Name,
    s.Bool,
    "s.Phrase[Expr]",
    s.Edge,
    "s.Not[Expr]",
    "s.And[Expr]",
    "s.Or[Expr]",
    "s.Implies[Expr]",
    "s.Iff[Expr]",
    "s.Perfect[Expr]",
    s.AddTo,
]
Req: TypeAlias = s.ReqOf[Expr]
ClassicBody: TypeAlias = s.ClassicOf[Expr]
Body: TypeAlias = s.ClassicOf[Expr] | s.Memory[Expr]
Sentence: TypeAlias = s.Sentence[Body]
Spec: TypeAlias = s.Spec[Body]
