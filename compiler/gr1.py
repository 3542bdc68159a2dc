"""The GR(1) language: Boolean formulas over declared variables, sorted into the six GR(1) parts.

    formula  = Const(value) | Var(name) | Next(formula) | Not(formula)
             | And(formula*) | Or(formula*) | Implies(formula, formula) | Iff(formula, formula)
             | Stay()                      -- "stay there"; only before encode_regions
    conjunct = Conjunct(formula, provenance)
    spec     = Spec(variables, env_init, env_safety, env_liveness,
                    sys_init, sys_safety, sys_liveness, semantics, regions, sentences, ...)

What changed from the IR: sentences, conditions and memory phrases are gone; only formulas remain.
Each conjunct keeps its provenance (the sentence and span it came from, and why it exists). Before
`encode_regions`, each region is a one-hot output variable of kind "region"; after it, `regions`
says how regions are encoded and region variables are gone (binary) or kept with a mutex (one-hot).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Literal, assert_never

from compiler.source import Span

# ---------------------------------------------------------------- formulas


@dataclass(frozen=True, slots=True)
class Const:
    value: bool


@dataclass(frozen=True, slots=True)
class Var:
    name: str


@dataclass(frozen=True, slots=True)
class Next:
    arg: Formula


@dataclass(frozen=True, slots=True)
class Not:
    arg: Formula


@dataclass(frozen=True, slots=True)
class And:
    args: tuple[Formula, ...]


@dataclass(frozen=True, slots=True)
class Or:
    args: tuple[Formula, ...]


@dataclass(frozen=True, slots=True)
class Implies:
    left: Formula
    right: Formula


@dataclass(frozen=True, slots=True)
class Iff:
    left: Formula
    right: Formula


@dataclass(frozen=True, slots=True)
class Stay:
    """The robot keeps its region for one step: a macro that encode_regions expands."""


Formula = Const | Var | Next | Not | And | Or | Implies | Iff | Stay

TRUE = Const(True)
FALSE = Const(False)


def conj(args: Iterable[Formula]) -> Formula:
    """Return the conjunction of formulas, flattening nested Ands; TRUE when empty."""
    flat: list[Formula] = []
    for arg in args:
        if isinstance(arg, And):
            flat.extend(arg.args)
        elif arg != TRUE:
            flat.append(arg)
    if not flat:
        return TRUE
    return flat[0] if len(flat) == 1 else And(tuple(flat))


def disj(args: Iterable[Formula]) -> Formula:
    """Return the disjunction of formulas, flattening nested Ors; FALSE when empty."""
    flat: list[Formula] = []
    for arg in args:
        if isinstance(arg, Or):
            flat.extend(arg.args)
        elif arg != FALSE:
            flat.append(arg)
    if not flat:
        return FALSE
    return flat[0] if len(flat) == 1 else Or(tuple(flat))


def neg(arg: Formula) -> Formula:
    """Return the negation of a formula, folding constants and double negation."""
    match arg:
        case Const(value):
            return Const(not value)
        case Not(inner):
            return inner
        case _:
            return Not(arg)


def prime(formula: Formula) -> Formula:
    """Return the formula with every variable read at the next step (Next pushed to the atoms)."""
    return map_vars(formula, lambda var: Next(var))


def map_vars(formula: Formula, rewrite: Callable[[Var], Formula]) -> Formula:
    """Rebuild a formula with each unprimed variable replaced by `rewrite(var)`.

    Primed variables `Next(Var)` are rebuilt as `Next(rewrite(var))` pushed down to the atoms, so a
    rewrite that returns a compound formula (a region cube) stays in the one-level-of-next fragment.
    """

    def walk(node: Formula, primed: bool) -> Formula:
        match node:
            case Const() | Stay():
                return node
            case Var():
                result = rewrite(node)
                return prime_atoms(result) if primed else result
            case Next(arg):
                return walk(arg, True)
            case Not(arg):
                return Not(walk(arg, primed))
            case And(args):
                return And(tuple(walk(arg, primed) for arg in args))
            case Or(args):
                return Or(tuple(walk(arg, primed) for arg in args))
            case Implies(left, right):
                return Implies(walk(left, primed), walk(right, primed))
            case Iff(left, right):
                return Iff(walk(left, primed), walk(right, primed))
            case _:
                assert_never(node)

    return walk(formula, False)


def prime_atoms(formula: Formula) -> Formula:
    """Return the formula with Next applied to each variable not already primed."""

    def walk(node: Formula) -> Formula:
        match node:
            case Const() | Next() | Stay():
                return node
            case Var():
                return Next(node)
            case Not(arg):
                return Not(walk(arg))
            case And(args):
                return And(tuple(walk(arg) for arg in args))
            case Or(args):
                return Or(tuple(walk(arg) for arg in args))
            case Implies(left, right):
                return Implies(walk(left), walk(right))
            case Iff(left, right):
                return Iff(walk(left), walk(right))
            case _:
                assert_never(node)

    return walk(formula)


def atoms(formula: Formula) -> Iterator[tuple[str, bool]]:
    """Yield (variable name, primed) for each variable occurrence, left to right."""

    def walk(node: Formula, primed: bool) -> Iterator[tuple[str, bool]]:
        match node:
            case Const() | Stay():
                return
            case Var(name):
                yield name, primed
            case Next(arg):
                yield from walk(arg, True)
            case Not(arg):
                yield from walk(arg, primed)
            case And(args) | Or(args):
                for arg in args:
                    yield from walk(arg, primed)
            case Implies(left, right) | Iff(left, right):
                yield from walk(left, primed)
                yield from walk(right, primed)
            case _:
                assert_never(node)

    return walk(formula, False)


def children(node: Formula) -> tuple[Formula, ...]:
    """Return a formula's direct sub-formulas, left to right."""
    match node:
        case Const() | Var() | Stay():
            return ()
        case Next(arg) | Not(arg):
            return (arg,)
        case And(args) | Or(args):
            return args
        case Implies(left, right) | Iff(left, right):
            return (left, right)
        case _:
            assert_never(node)


def next_depth(formula: Formula) -> int:
    """Return the deepest nesting of Next in a formula."""
    match formula:
        case Const() | Var() | Stay():
            return 0
        case Next(arg):
            return 1 + next_depth(arg)
        case Not(arg):
            return next_depth(arg)
        case And(args) | Or(args):
            return max((next_depth(arg) for arg in args), default=0)
        case Implies(left, right) | Iff(left, right):
            return max(next_depth(left), next_depth(right))
        case _:
            assert_never(formula)


def evaluate(formula: Formula, now: Mapping[str, bool], after: Mapping[str, bool]) -> bool:
    """Return the value of a formula on a pair of steps (current values, next values)."""
    match formula:
        case Const(value):
            return value
        case Var(name):
            return now[name]
        case Next(arg):
            return evaluate(arg, after, after)
        case Not(arg):
            return not evaluate(arg, now, after)
        case And(args):
            return all(evaluate(arg, now, after) for arg in args)
        case Or(args):
            return any(evaluate(arg, now, after) for arg in args)
        case Implies(left, right):
            return not evaluate(left, now, after) or evaluate(right, now, after)
        case Iff(left, right):
            return evaluate(left, now, after) == evaluate(right, now, after)
        case Stay():
            raise ValueError("STAY must be expanded by encode_regions before evaluation")
        case _:
            assert_never(formula)


# ---------------------------------------------------------------- printing

# Infix spellings, loosest binding first: <->, ->, |, &, !, atoms. `x'` is the next value of x.
_PRECEDENCE = {"iff": 1, "implies": 2, "or": 3, "and": 4, "not": 5, "atom": 6}


def show(formula: Formula) -> str:
    """Print a formula in Hindsight's infix syntax, with the fewest parentheses that re-parse."""
    text, _ = _show(formula)
    return text


def _show(node: Formula) -> tuple[str, int]:
    match node:
        case Const(value):
            return ("true" if value else "false"), _PRECEDENCE["atom"]
        case Stay():
            return "STAY", _PRECEDENCE["atom"]
        case Var(name):
            return name, _PRECEDENCE["atom"]
        case Next(Var(name)):
            return f"{name}'", _PRECEDENCE["atom"]
        case Next(arg):
            return f"next({show(arg)})", _PRECEDENCE["atom"]
        case Not(arg):
            return f"!{_wrap(arg, _PRECEDENCE['not'])}", _PRECEDENCE["not"]
        case And(args):
            level = _PRECEDENCE["and"]
            return " & ".join(_wrap(arg, level + 1) for arg in args), level
        case Or(args):
            level = _PRECEDENCE["or"]
            return " | ".join(_wrap(arg, level + 1) for arg in args), level
        case Implies(left, right):
            # right-associative: a -> b -> c is a -> (b -> c)
            level = _PRECEDENCE["implies"]
            return f"{_wrap(left, level + 1)} -> {_wrap(right, level)}", level
        case Iff(left, right):
            level = _PRECEDENCE["iff"]
            return f"{_wrap(left, level + 1)} <-> {_wrap(right, level + 1)}", level
        case _:
            assert_never(node)


def _wrap(node: Formula, minimum: int) -> str:
    text, level = _show(node)
    return text if level >= minimum else f"({text})"


# ---------------------------------------------------------------- specs

Origin = Literal[
    "sentence",  # a user's sentence
    "memory",  # a memory proposition's rule (desugar_memory)
    "quantifier",  # one member of a quantified sentence (expand_groups)
    "topology",  # the map: stay or move to a neighbour
    "encoding",  # valid region encoding / one-hot mutual exclusion
    "stay",  # the "stay there" macro expanded
    "resynthesis",  # the state a re-synthesis resumes from (compiler/resynthesis.py)
    "slugsin",  # a line of a slugsin file read back
    "gr1",  # a line of a GR(1) text file read back
]

VariableKind = Literal[
    "sensor", "env_memory", "action", "custom", "memory", "region", "region_bit", "resynthesize"
]
INPUT_KINDS = frozenset({"sensor", "env_memory"})


@dataclass(frozen=True, slots=True)
class Provenance:
    """Why a conjunct exists: its origin, the sentence (0-based) and span it came from, a note."""

    origin: Origin
    sentence: int | None = None
    span: Span | None = None
    note: str = ""


@dataclass(frozen=True, slots=True)
class Conjunct:
    formula: Formula
    provenance: Provenance = field(compare=False)


@dataclass(frozen=True, slots=True)
class Variable:
    """A Boolean variable; inputs (sensors) belong to the environment, all other kinds to the robot."""

    name: str
    kind: VariableKind

    @property
    def is_input(self) -> bool:
        return self.kind in INPUT_KINDS


@dataclass(frozen=True, slots=True)
class RegionEncoding:
    """How regions become variables: `codes[i]` is region i's value on `bits` (bit0 most significant)."""

    kind: Literal["binary", "one-hot"]
    regions: tuple[str, ...]
    bits: tuple[str, ...]
    codes: tuple[tuple[bool, ...], ...]
    adjacency: tuple[tuple[str, ...], ...]  # neighbours of regions[i], sorted


@dataclass(frozen=True, slots=True)
class Sentence:
    """A source sentence, kept so that outputs can show each conjunct beside its words."""

    index: int
    line: int
    text: str


@dataclass(frozen=True, slots=True)
class Resynthesis:
    """A re-synthesis rule for the runtime: when `sensor` is true, add the new region to `group`."""

    sensor: str
    group: str | None


Initial = Literal["robotics", "standard"]
Part = Literal["env_init", "env_safety", "env_liveness", "sys_init", "sys_safety", "sys_liveness"]
PARTS: tuple[Part, ...] = (
    "env_init",
    "env_safety",
    "env_liveness",
    "sys_init",
    "sys_safety",
    "sys_liveness",
)


@dataclass(frozen=True, slots=True)
class Spec:
    """A GR(1) specification: (env_init & []env_safety & []<>env_liveness) -> (the same for sys).

    `initial` says how initial states are quantified; the turn order is always Mealy with the
    environment moving first (the system sees the new inputs before it chooses its outputs).
    """

    variables: tuple[Variable, ...]
    env_init: tuple[Conjunct, ...] = ()
    env_safety: tuple[Conjunct, ...] = ()
    env_liveness: tuple[Conjunct, ...] = ()
    sys_init: tuple[Conjunct, ...] = ()
    sys_safety: tuple[Conjunct, ...] = ()
    sys_liveness: tuple[Conjunct, ...] = ()
    initial: Initial = "robotics"
    regions: RegionEncoding | None = None
    sentences: tuple[Sentence, ...] = ()
    resynthesis: tuple[Resynthesis, ...] = ()
    groups: tuple[tuple[str, tuple[str, ...]], ...] = ()
    name: str = ""

    @property
    def inputs(self) -> tuple[str, ...]:
        return tuple(v.name for v in self.variables if v.is_input)

    @property
    def outputs(self) -> tuple[str, ...]:
        return tuple(v.name for v in self.variables if not v.is_input)

    def part(self, name: Part) -> tuple[Conjunct, ...]:
        """Return one of the six parts by name."""
        value: tuple[Conjunct, ...] = getattr(self, name)
        return value


# ---------------------------------------------------------------- dumping


def describe(provenance: Provenance) -> str:
    """Return a short tag saying where a conjunct came from: `s3` (the third sentence), `topology: ...`."""
    parts = [provenance.origin if provenance.sentence is None else f"s{provenance.sentence + 1}"]
    if provenance.origin not in ("sentence",) and provenance.sentence is not None:
        parts.append(provenance.origin)
    if provenance.note:
        parts.append(provenance.note)
    return ": ".join(parts)


def dump(spec: Spec) -> str:
    """Print a spec for --dump-after and golden files: variables, then each part with provenance."""
    lines = [f"initial: {spec.initial}"]
    for kind in (
        "sensor",
        "env_memory",
        "action",
        "custom",
        "memory",
        "resynthesize",
        "region",
        "region_bit",
    ):
        names = [v.name for v in spec.variables if v.kind == kind]
        if names:
            lines.append(f"{kind}: {' '.join(names)}")
    if spec.regions is not None:
        encoding = spec.regions
        lines.append(f"regions ({encoding.kind}):")
        for region, code, neighbours in zip(
            encoding.regions, encoding.codes, encoding.adjacency, strict=True
        ):
            bits = "".join("1" if bit else "0" for bit in code)
            lines.append(f"  {region} = {bits} -> {', '.join(neighbours) or '(none)'}")
    for name, members in spec.groups:
        lines.append(f"group {name}: {', '.join(members)}")
    for rule in spec.resynthesis:
        lines.append(f"resynthesize on {rule.sensor}" + (f" adding to {rule.group}" if rule.group else ""))
    for part in PARTS:
        lines.append(f"[{part}]")
        for conjunct in spec.part(part):
            lines.append(f"  {show(conjunct.formula)}    # {describe(conjunct.provenance)}")
    return "\n".join(lines) + "\n"
