"""The memory-free IR: the expanded language with the implicit-memory phrases gone.

    spec   = Spec(source, header, sentences, memories)
    body   = EnvInit | RobotInit | Requirement | IfThen | Unless | IfAndOnlyIf | SetReset | Toggle
           | GroupDef                                  -- `syntax`'s classic sentences over IR expressions
    expr   = Name | Bool | Phrase(kind, tense, negated, expr) | Edge(edge, name)
           | Not(expr) | And(expr, expr) | Or(expr, expr) | Implies(expr, expr) | Iff(expr, expr)
           | AddTo(group)
    memory = MemoryRule(name, side, set, reset?, form, sentence, span)

What changed from `expanded`: `Memory` sentences and `Perfect` phrases are gone (desugar_memory); each
memory proposition is an explicit rule `m' <-> ((set' | m) & !reset')`, initially `m <-> (set & !reset)`,
where `set` and `reset` are IR expressions read at the next step, and the sentences refer to memories
by name. The node classes are `syntax`'s; only the unions differ.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal, TypeAlias, Union

from hindsight.compiler import syntax as s
from hindsight.compiler.source import Source, Span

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
    s.AddTo,
]
Req: TypeAlias = s.ReqOf[Expr]
Body: TypeAlias = s.ClassicOf[Expr]
Sentence: TypeAlias = s.Sentence[Body]


@dataclass(frozen=True, slots=True)
class MemoryRule:
    name: str
    side: Literal["env", "sys"]  # env memories record sensor events for environment assumptions
    set: Expr
    reset: Expr | None
    form: str  # the Table 5.1 row that made it, e.g. "*4 after each time"
    sentence: int
    span: Span = field(default=s.NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Spec:
    source: Source = field(compare=False, repr=False)
    header: s.Header
    sentences: tuple[Sentence, ...]
    memories: tuple[MemoryRule, ...] = ()


def dump(spec: Spec) -> str:
    """Print the IR without spans: the syntax dump of each sentence, then the memory rules."""
    lines = [s.dump(spec.header)]
    for sentence in spec.sentences:
        instance = f" [{sentence.instance}]" if sentence.instance else ""
        lines.append(f"Sentence {sentence.index + 1}{instance}: {sentence.text}")
        lines.append("  " + s.dump(sentence.body))
    for memory in spec.memories:
        reset = "" if memory.reset is None else f" reset on {s.dump(memory.reset)}"
        lines.append(
            f"Memory {memory.name} ({memory.side}, {memory.form}, s{memory.sentence + 1}): "
            f"set on {s.dump(memory.set)}{reset}"
        )
    return "\n".join(lines) + "\n"
