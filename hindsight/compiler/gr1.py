"""The GR(1) language: Boolean formulas over declared variables, sorted into the six GR(1) parts.

    formula  = Const(value) | Var(name) | Next(formula) | Not(formula)
             | And(formula*) | Or(formula*) | Implies(formula, formula) | Iff(formula, formula)
    conjunct = Conjunct(formula, provenance)
    spec     = Spec(variables, env_init, env_safety, env_liveness,
                    sys_init, sys_safety, sys_liveness, semantics, regions, sentences, ...)

What changed from the lowered language (compiler/lowered.py, the output of lower_to_gr1): `Stay` is gone
and regions are encoded; `regions` says how (binary bits, or one-hot variables with a mutex). Each
conjunct keeps its provenance (the sentence and span it came from, and why it exists).

The operators are generic in the type of their operands, so that a language extending this one (the
lowered language adds the leaf `Stay`) reuses them and this module's traversal kit: `children`,
`map_children` (rebuild one node from rewritten operands, in the manner of `ast.NodeTransformer`),
`primed_children` and `post_order` (each shared sub-formula once, by identity, with its primed-ness).
A pass writes only the cases it changes and hands the rest to the kit.

This module is past 400 lines because the formula language, its kit, its printer and the spec that
holds it are one vocabulary that every backend reads; splitting them would split one import into four.
"""

from __future__ import annotations

from collections.abc import Callable, Container, Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Generic, Literal, TypeAlias, TypeVar, assert_never, cast

if TYPE_CHECKING:  # only in annotations: reading a .slugsin does not load compiler/source.py (start-up)
    from hindsight.compiler.source import Span

# ---------------------------------------------------------------- formulas

Operand = TypeVar("Operand", covariant=True)  # what an operator's arguments are: a formula of some language
F = TypeVar("F")  # a formula of this language or of one extending it
G = TypeVar("G")


@dataclass(frozen=True, slots=True)
class Const:
    """The constant true or false."""

    value: bool


@dataclass(frozen=True, slots=True)
class Var:
    """A variable, by name (its value now)."""

    name: str


@dataclass(frozen=True, slots=True)
class Next(Generic[Operand]):
    """Its operand at the next step (x')."""

    arg: Operand


@dataclass(frozen=True, slots=True)
class Not(Generic[Operand]):
    """Negation."""

    arg: Operand


@dataclass(frozen=True, slots=True)
class And(Generic[Operand]):
    """Conjunction of its operands."""

    args: tuple[Operand, ...]


@dataclass(frozen=True, slots=True)
class Or(Generic[Operand]):
    """Disjunction of its operands."""

    args: tuple[Operand, ...]


@dataclass(frozen=True, slots=True)
class Implies(Generic[Operand]):
    """left -> right."""

    left: Operand
    right: Operand


@dataclass(frozen=True, slots=True)
class Iff(Generic[Operand]):
    """left <-> right."""

    left: Operand
    right: Operand


Atom: TypeAlias = Const | Var
Operator: TypeAlias = Next[F] | Not[F] | And[F] | Or[F] | Implies[F] | Iff[F]
Formula: TypeAlias = (
    Const
    | Var
    | Next["Formula"]
    | Not["Formula"]
    | And["Formula"]
    | Or["Formula"]
    | Implies["Formula"]
    | Iff["Formula"]
)

TRUE = Const(True)
FALSE = Const(False)


def conj(args: Iterable[F]) -> F | And[F] | Const:
    """Return the conjunction of formulas, flattening nested Ands; TRUE when empty."""
    flat: list[F] = []
    for arg in args:
        if isinstance(arg, And):
            flat.extend(arg.args)
        elif arg != TRUE:
            flat.append(arg)
    if not flat:
        return TRUE
    return flat[0] if len(flat) == 1 else And(tuple(flat))


def disj(args: Iterable[F]) -> F | Or[F] | Const:
    """Return the disjunction of formulas, flattening nested Ors; FALSE when empty."""
    flat: list[F] = []
    for arg in args:
        if isinstance(arg, Or):
            flat.extend(arg.args)
        elif arg != FALSE:
            flat.append(arg)
    if not flat:
        return FALSE
    return flat[0] if len(flat) == 1 else Or(tuple(flat))


def neg(arg: F) -> F | Not[F] | Const:
    """Return the negation of a formula, folding constants and double negation."""
    match arg:
        case Const(value):
            return Const(not value)
        case Not(inner):
            return cast(F, inner)
        case _:
            return Not(arg)


# ---------------------------------------------------------------- the traversal kit


def children(node: Atom | Operator[F]) -> tuple[F, ...]:
    """Return a node's direct operands, left to right (none for a leaf)."""
    match node:
        case Const() | Var():
            return ()
        case Next(arg) | Not(arg):
            return (arg,)
        case And(args) | Or(args):
            return args
        case Implies(left, right) | Iff(left, right):
            return (left, right)
        case _:
            assert_never(node)


def map_children(node: Atom | Operator[F], rewrite: Callable[[F], G]) -> Atom | Operator[G]:
    """Return the node rebuilt from its rewritten operands (a new node, even when nothing changed)."""
    match node:
        case Const() | Var():
            return node
        case Not(arg):
            return Not(rewrite(arg))
        case And(args):
            return And(tuple([rewrite(arg) for arg in args]))
        case Or(args):
            return Or(tuple([rewrite(arg) for arg in args]))
        case Implies(left, right):
            return Implies(rewrite(left), rewrite(right))
        case Iff(left, right):
            return Iff(rewrite(left), rewrite(right))
        case Next(arg):
            return Next(rewrite(arg))
        case _:
            assert_never(node)


Occurrence: TypeAlias = tuple[Formula, bool]  # a node, and whether it is read at the next step


def primed_children(node: Formula, primed: bool) -> tuple[Occurrence, ...]:
    """Return a node's operands with their primed-ness: the operand of Next is read at the next step."""
    if isinstance(node, Next):
        return ((node.arg, True),)
    return tuple([(child, primed) for child in children(node)])


Visit: TypeAlias = tuple[Formula, bool, tuple[Occurrence, ...]]  # node, primed, its operands


def post_order(formula: Formula, done: Container[tuple[int, bool]] = ()) -> Iterator[Visit]:
    """Yield each (node, primed, operands) under a formula once, operands first, left to right.

    Nodes are told apart by identity and primed-ness, so a sub-formula shared in a DAG is visited once,
    however often it is reached; keys `(id(node), primed)` in `done` are skipped with everything
    below them. The walk keeps its own stack: formulas read from files nest deeper than recursion can.
    """
    seen: set[tuple[int, bool]] = set()
    stack: list[tuple[Formula, bool, tuple[Occurrence, ...] | None]] = [(formula, False, None)]
    while stack:
        node, primed, operands = stack.pop()
        if operands is not None:
            yield node, primed, operands
            continue
        key = (id(node), primed)
        if key in seen or key in done:
            continue
        seen.add(key)
        # primed_children, inlined: this loop is the slugsin writer's and the encoder's hot path
        if isinstance(node, Next):
            operands = ((node.arg, True),)
        else:
            operands = tuple([(child, primed) for child in children(node)])
        stack.append((node, primed, operands))
        stack.extend([(child, child_primed, None) for child, child_primed in reversed(operands)])


def tree_size(formula: Formula, cap: int | None = None) -> int:
    """Return the number of nodes of a formula printed as a tree (at most `cap` + 1), in time of its DAG."""
    sizes: dict[tuple[int, bool], int] = {}
    for node, primed, operands in post_order(formula):
        size = 1 + sum(sizes[id(child), child_primed] for child, child_primed in operands)
        sizes[id(node), primed] = size if cap is None else min(size, cap + 1)
    return sizes[id(formula), False]


def atoms(formula: Formula) -> Iterator[tuple[str, bool]]:
    """Yield (variable name, primed) for each variable occurrence, left to right (without recursion)."""
    stack: list[Occurrence] = [(formula, False)]
    while stack:
        node, primed = stack.pop()
        if isinstance(node, Var):
            yield node.name, primed
        else:
            stack.extend(reversed(primed_children(node, primed)))


def next_depth(formula: Formula) -> int:
    """Return the deepest nesting of Next in a formula."""
    depth = max((next_depth(child) for child in children(formula)), default=0)
    return depth + 1 if isinstance(formula, Next) else depth


def prime(formula: Formula) -> Formula:
    """Return the formula with every variable read at the next step (Next pushed to the atoms)."""
    return map_vars(formula, lambda var: Next(var))


def map_vars(formula: Formula, rewrite: Callable[[Var], Formula]) -> Formula:
    """Rebuild a formula with each unprimed variable replaced by `rewrite(var)`.

    Primed variables `Next(Var)` are rebuilt as `Next(rewrite(var))` pushed down to the atoms, so a
    rewrite that returns a compound formula (a region cube) stays in the one-level-of-next fragment.
    """

    def now(node: Formula) -> Formula:
        if isinstance(node, Var):
            return rewrite(node)
        if isinstance(node, Next):
            return after(node.arg)
        return map_children(node, now)

    def after(node: Formula) -> Formula:
        if isinstance(node, Var):
            return prime_atoms(rewrite(node))
        if isinstance(node, Next):  # the fragment has one next step: a nested Next reads it too
            return after(node.arg)
        return map_children(node, after)

    return now(formula)


def prime_atoms(formula: Formula) -> Formula:
    """Return the formula with Next applied to each variable not already primed."""
    if isinstance(formula, Var):
        return Next(formula)
    if isinstance(formula, Next):
        return formula
    return map_children(formula, prime_atoms)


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
        case _:
            assert_never(formula)


# ---------------------------------------------------------------- printing

# Infix spellings, loosest binding first: <->, ->, |, &, !, atoms. `x'` is the next value of x.
PRECEDENCE = {"iff": 1, "implies": 2, "or": 3, "and": 4, "not": 5, "atom": 6}
Shown: TypeAlias = tuple[str, int]  # a formula's text and the precedence of its outermost operator


def show(formula: Formula) -> str:
    """Print a formula in Hindsight's infix syntax, with the fewest parentheses that re-parse."""
    return _show(formula)[0]


def _show(node: Formula) -> Shown:
    return show_node(node, _show)


def show_node(node: Atom | Operator[F], show_operand: Callable[[F], Shown]) -> Shown:
    """Print one node, its operands with `show_operand` (a language extending this one prints its leaves)."""
    match node:
        case Const(value):
            return ("true" if value else "false"), _ATOM
        case Var(name):
            return name, _ATOM
        case Next(arg):
            if isinstance(arg, Var):
                return f"{arg.name}'", _ATOM
            return f"next({show_operand(arg)[0]})", _ATOM
        case Not(arg):
            return f"!{_wrap(show_operand(arg), _NOT)}", _NOT
        case And(args):
            return " & ".join([_wrap(show_operand(arg), _AND + 1) for arg in args]), _AND
        case Or(args):
            return " | ".join([_wrap(show_operand(arg), _OR + 1) for arg in args]), _OR
        case Implies(left, right):
            # right-associative: a -> b -> c is a -> (b -> c)
            return (
                f"{_wrap(show_operand(left), _IMPLIES + 1)} -> {_wrap(show_operand(right), _IMPLIES)}",
                _IMPLIES,
            )
        case Iff(left, right):
            return f"{_wrap(show_operand(left), _IFF + 1)} <-> {_wrap(show_operand(right), _IFF + 1)}", _IFF
        case _:
            assert_never(node)


_IFF, _IMPLIES, _OR, _AND, _NOT, _ATOM = (
    PRECEDENCE[k] for k in ("iff", "implies", "or", "and", "not", "atom")
)


def _wrap(shown: Shown, minimum: int) -> str:
    text, level = shown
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

# A variable name every writer can write and GR(1) text (backends/gr1_text.py) reads back as one token,
# and the words that text reserves. Here, so that reading a .slugsin checks its names without loading
# the GR(1) text module (start-up, docs/solver.md); backends/gr1_text.py takes NAME from here, and its
# KEYWORDS are these words (tests/test_synth_startup.py checks that they agree).
NAME = r"[A-Za-z_][A-Za-z0-9_@.]*"
TEXT_WORDS = frozenset({"true", "false", "next", "STAY"})


@dataclass(frozen=True, slots=True)
class Provenance:
    """Why a conjunct exists: its origin, the sentence (0-based) and span it came from, a note."""

    origin: Origin
    sentence: int | None = None
    span: Span | None = None
    note: str = ""


@dataclass(frozen=True, slots=True)
class Conjunct:
    """One conjunct of a part: its formula and where it came from (not compared)."""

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

    def decode(self, values: Mapping[str, bool]) -> str | None:
        """Return the region whose code the bits hold in `values`, or None when no region has that code."""
        bits = tuple(values[bit] for bit in self.bits)
        for name, code in zip(self.regions, self.codes, strict=True):
            if code == bits:
                return name
        return None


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
    shown = {part: [(show(c.formula), c.provenance) for c in spec.part(part)] for part in PARTS}
    return dump_text(spec.initial, spec.variables, spec.regions, spec.groups, spec.resynthesis, shown)


def dump_text(
    initial: Initial,
    variables: tuple[Variable, ...],
    regions: RegionEncoding | None,
    groups: tuple[tuple[str, tuple[str, ...]], ...],
    resynthesis: tuple[Resynthesis, ...],
    parts: Mapping[Part, list[tuple[str, Provenance]]],
) -> str:
    """Print a spec's pieces, each part's conjuncts already shown (the lowered language shares this)."""
    lines = [f"initial: {initial}"]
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
        names = [v.name for v in variables if v.kind == kind]
        if names:
            lines.append(f"{kind}: {' '.join(names)}")
    if regions is not None:
        lines.append(f"regions ({regions.kind}):")
        for region, code, neighbours in zip(regions.regions, regions.codes, regions.adjacency, strict=True):
            bits = "".join("1" if bit else "0" for bit in code)
            lines.append(f"  {region} = {bits} -> {', '.join(neighbours) or '(none)'}")
    for name, members in groups:
        lines.append(f"group {name}: {', '.join(members)}")
    for rule in resynthesis:
        lines.append(f"resynthesize on {rule.sensor}" + (f" adding to {rule.group}" if rule.group else ""))
    for part in PARTS:
        lines.append(f"[{part}]")
        for text, provenance in parts[part]:
            lines.append(f"  {text}    # {describe(provenance)}")
    return "\n".join(lines) + "\n"
