"""A compiled mission's GR(1) spec in LTLMoP's raw LTL (`parser: ltl`), for what its English cannot say.

In: a `gr1.Spec`. Out: the lines of the project's `Spec:` section in the layout LTLMoP's LTL parser and
JTLV read (the format `ltl_spec.py` imports): the environment's assumptions, a line of dashes, the
robot's guarantees, one conjunct a line (`[]<>φ` a goal, `[]φ` a safety, a bare formula an initial
condition), sensors as `e.NAME`, every other variable as `s.NAME`, a whole region code as the region's
name (and "stay there", every bit keeping its value, as every region keeping its own: the same under
the encoding's valid codes, which go out too), the next step as `next(...)` around each variable, and
before each conjunct a comment with the sentence or the rule it came from. Every conjunct goes out,
the map's topology and encoding included: LTLMoP adds its own from the regions file, which says the
same. Generated names LTLMoP would drop (`_add_to_G`) get `hs` before them (`ltlmop_names`).
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import assert_never

from hindsight.compiler import gr1

_PARTS: tuple[tuple[str, gr1.Part, gr1.Part, gr1.Part], ...] = (
    ("env", "env_init", "env_safety", "env_liveness"),
    ("sys", "sys_init", "sys_safety", "sys_liveness"),
)


_LTLMOP_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*\Z")


def ltlmop_names(spec: gr1.Spec) -> dict[str, str]:
    """Return each variable's name in the export: its own, or for a name LTLMoP drops (the compiler's
    `_add_to_G`: LTLMoP declares no proposition that starts with `_`) `hs` before it, made unique."""
    taken = {v.name for v in spec.variables}
    written: dict[str, str] = {}
    for variable in spec.variables:
        name = variable.name
        if not _LTLMOP_NAME.match(name):
            base = "hs" + re.sub(r"\W", "_", name)
            name, number = base, 1
            while name in taken:
                number += 1
                name = f"{base}{number}"
            taken.add(name)
        written[variable.name] = name
    return written


class NotSayable(Exception):
    """A conjunct JTLV's GR(1) layout has no line for (a next step in a goal or an initial condition)."""


def ltl_lines(spec: gr1.Spec) -> list[str]:
    """Return the `Spec:` lines of the raw LTL project for `spec` (NotSayable when one has no line)."""
    names = _Names.of(spec)
    lines: list[str] = []
    for side, init, safety, liveness in _PARTS:
        if side == "sys":
            lines.append("----")
        for part in (init, safety, liveness):
            for conjunct in spec.part(part):
                lines.append(f"# {_origin(spec, conjunct.provenance)}")
                text = _formula(conjunct.formula, names, primed=False, allow_next=part == safety)
                lines.append({init: text, safety: f"[]({text})", liveness: f"[]<>({text})"}[part])
        if not spec.part(liveness):
            lines.append("[]<>(TRUE)")  # no goal: the one that always holds, so the part is not empty
    return lines


@dataclass(frozen=True, slots=True)
class _Names:
    """How a variable is written: sensors `e.x`, robot variables `s.x`; region bits only inside a whole
    region code, which is written as the region's name (LTLMoP, like Hindsight, makes the bits itself)."""

    inputs: frozenset[str]
    written: Mapping[str, str]
    bits: tuple[str, ...]
    regions: Mapping[tuple[bool, ...], str]

    @staticmethod
    def of(spec: gr1.Spec) -> _Names:
        encoding = spec.regions
        written = ltlmop_names(spec)
        if encoding is None or encoding.kind != "binary":
            return _Names(frozenset(spec.inputs), written, (), {})
        regions = dict(zip(encoding.codes, encoding.regions, strict=True))
        return _Names(frozenset(spec.inputs), written, encoding.bits, regions)


def _origin(spec: gr1.Spec, provenance: gr1.Provenance) -> str:
    said = gr1.describe(provenance)
    if provenance.sentence is not None and provenance.sentence < len(spec.sentences):
        sentence = spec.sentences[provenance.sentence]
        said = f"{said} (line {sentence.line}): {sentence.text}"
    return " ".join(said.split())


def _literal(node: gr1.Formula, primed: bool) -> tuple[str, bool, bool] | None:
    """Return (variable, value, read at the next step) for x, !x, x' or !x', else None."""
    match node:
        case gr1.Var(name):
            return name, True, primed
        case gr1.Next(gr1.Var(name)) if not primed:
            return name, True, True
        case gr1.Not(arg):
            found = _literal(arg, primed)
            return (found[0], False, found[2]) if found is not None and found[1] else None
    return None


def _stays(node: gr1.Formula, names: _Names) -> str | None:
    """Return the bit of `bit' <-> bit`, else None."""
    match node:
        case gr1.Iff(gr1.Next(gr1.Var(left)), gr1.Var(right)) if left == right and left in names.bits:
            return left
    return None


def _region(node: gr1.Formula, names: _Names, primed: bool) -> str | None:
    """Return a whole region code (every bit once, one step) as the region's name, else None."""
    if not names.bits:
        return None
    literals = [_literal(a, primed) for a in (node.args if isinstance(node, gr1.And) else (node,))]
    if any(found is None for found in literals):
        return None
    value = {found[0]: found[1] for found in literals if found is not None}
    steps = {found[2] for found in literals if found is not None}
    if len(literals) != len(names.bits) or set(value) != set(names.bits) or len(steps) != 1:
        return None
    name = names.regions.get(tuple(value[bit] for bit in names.bits))
    if name is None:
        return None
    return f"next({name})" if steps == {True} else name


def _formula(node: gr1.Formula, names: _Names, primed: bool, allow_next: bool) -> str:
    """Print a formula fully parenthesised, the next step pushed down to the variables."""

    def show(operand: gr1.Formula) -> str:
        return _formula(operand, names, primed, allow_next)

    region = _region(node, names, primed)
    if region is not None:
        if region.startswith("next(") and not (allow_next or primed):
            raise NotSayable(f"a next step where JTLV allows none: {gr1.show(node)}")
        return region
    match node:
        case gr1.Const(value):
            return "TRUE" if value else "FALSE"
        case gr1.Var(name):
            if name in names.bits:
                raise NotSayable(f"a region bit outside a whole region code: {gr1.show(node)}")
            written = f"{'e' if name in names.inputs else 's'}.{names.written.get(name, name)}"
            return f"next({written})" if primed else written
        case gr1.Next(arg):
            if primed or not allow_next:
                raise NotSayable(f"a next step where JTLV allows none: {gr1.show(node)}")
            return _formula(arg, names, True, allow_next)
        case gr1.Not(arg):
            atom = isinstance(arg, gr1.Var | gr1.Const) and not primed
            return f"!{show(arg)}" if atom else f"!({show(arg)})"
        case gr1.And(args):
            stay = [a for a in args if _stays(a, names) is not None]
            if {_stays(a, names) for a in stay} == set(names.bits) and len(stay) == len(names.bits):
                # every bit keeps its value ("stay there"): every region is the one it was
                kept = [f"(next({r}) <-> {r})" for r in names.regions.values()]
                args = tuple(a for a in args if a not in stay)
                return "(" + " & ".join([*kept, *(show(a) for a in args)]) + ")"
            return "(" + " & ".join(show(a) for a in args) + ")" if args else "TRUE"
        case gr1.Or(args):
            return "(" + " | ".join(show(a) for a in args) + ")" if args else "FALSE"
        case gr1.Implies(left, right):
            return f"({show(left)} -> {show(right)})"
        case gr1.Iff(left, right):
            return f"({show(left)} <-> {show(right)})"
        case _:
            assert_never(node)
