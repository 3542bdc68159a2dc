"""The lowered language: GR(1) formulas plus the "stay there" macro, before regions are encoded.

    formula  = gr1's Const | Var | Next | Not | And | Or | Implies | Iff, over these formulas
             | Stay()                     -- the robot keeps its region for one step
    conjunct = Conjunct(formula, provenance)
    spec     = Spec(variables, env_init, env_safety, env_liveness,
                    sys_init, sys_safety, sys_liveness, initial, sentences, resynthesis, groups)

What changed from the IR (compiler/ir.py): sentences, conditions and memory rules are gone; only formulas
sorted into the six GR(1) parts remain, each with its provenance. Each map region is a one-hot output of
kind "region". `lower_to_gr1` produces this language and `encode_regions` turns it into `gr1.Spec`,
where `Stay` is expanded and regions are encoded: so `Stay` cannot reach a backend, by type.
The operators are gr1's (generic in their operands), and so is most of the traversal kit.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TypeAlias, TypeGuard, TypeVar

from hindsight.compiler import gr1
from hindsight.compiler.gr1 import And, Const, Iff, Implies, Next, Not, Or, Var

G = TypeVar("G")


@dataclass(frozen=True, slots=True)
class Stay:
    """The robot keeps its region for one step: a macro that encode_regions expands."""


Formula: TypeAlias = (
    Const
    | Var
    | Stay
    | Next["Formula"]
    | Not["Formula"]
    | And["Formula"]
    | Or["Formula"]
    | Implies["Formula"]
    | Iff["Formula"]
)


@dataclass(frozen=True, slots=True)
class Conjunct:
    formula: Formula
    provenance: gr1.Provenance = field(compare=False)


@dataclass(frozen=True, slots=True)
class Spec:
    """A lowered GR(1) specification: gr1.Spec's parts and names, before the region encoding."""

    variables: tuple[gr1.Variable, ...]
    env_init: tuple[Conjunct, ...] = ()
    env_safety: tuple[Conjunct, ...] = ()
    env_liveness: tuple[Conjunct, ...] = ()
    sys_init: tuple[Conjunct, ...] = ()
    sys_safety: tuple[Conjunct, ...] = ()
    sys_liveness: tuple[Conjunct, ...] = ()
    initial: gr1.Initial = "robotics"
    sentences: tuple[gr1.Sentence, ...] = ()
    resynthesis: tuple[gr1.Resynthesis, ...] = ()
    groups: tuple[tuple[str, tuple[str, ...]], ...] = ()

    def part(self, name: gr1.Part) -> tuple[Conjunct, ...]:
        """Return one of the six parts by name."""
        value: tuple[Conjunct, ...] = getattr(self, name)
        return value


# ---------------------------------------------------------------- the traversal kit (gr1's, plus Stay)


def children(node: Formula) -> tuple[Formula, ...]:
    """Return a node's direct operands, left to right."""
    return () if isinstance(node, Stay) else gr1.children(node)


def map_children(node: Formula, rewrite: Callable[[Formula], G]) -> Stay | gr1.Atom | gr1.Operator[G]:
    """Return the node rebuilt from its rewritten operands; Stay is a leaf and stays."""
    return node if isinstance(node, Stay) else gr1.map_children(node, rewrite)


def has_stay(formula: Formula) -> bool:
    """Tell whether a formula still holds the Stay macro."""
    return isinstance(formula, Stay) or any(has_stay(child) for child in children(formula))


def next_depth(formula: Formula) -> int:
    """Return the deepest nesting of Next in a formula."""
    depth = max((next_depth(child) for child in children(formula)), default=0)
    return depth + 1 if isinstance(formula, Next) else depth


def is_encoded(formula: Formula) -> TypeGuard[gr1.Formula]:
    """Tell whether a formula is already in gr1's language (it holds no Stay), keeping it as it is."""
    return not has_stay(formula)


# ---------------------------------------------------------------- printing


def show(formula: Formula) -> str:
    """Print a formula as gr1.show does, with `STAY` for the macro."""
    return _show(formula)[0]


def _show(node: Formula) -> gr1.Shown:
    if isinstance(node, Stay):
        return "STAY", gr1.PRECEDENCE["atom"]
    return gr1.show_node(node, _show)


def dump(spec: Spec) -> str:
    """Print a lowered spec for --dump-after and golden files, in gr1.dump's layout."""
    shown = {part: [(show(c.formula), c.provenance) for c in spec.part(part)] for part in gr1.PARTS}
    return gr1.dump_text(spec.initial, spec.variables, None, spec.groups, spec.resynthesis, shown)
