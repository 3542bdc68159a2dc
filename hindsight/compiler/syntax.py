"""The surface language: a spec's header and its sentences, as written, with a span on every node.

    spec      = Spec(header, sentences)
    header    = Header(map, sensors, actions, customs, dialect, initial, encoding, exploration, kinds)
    sentence  = EnvInit(expr) | RobotInit(region?, actions?) | Requirement(req)
              | IfThen(cond, req) | Unless(req, cond) | IfAndOnlyIf(req, cond)
              | SetReset(target, set, reset) | Toggle(target, trigger) | GroupDef(name, members)
    req       = Safety(expr, side) | Liveness(expr, side) | StayThere() | GoToAndStay(expr)
    expr      = Name | Bool | Phrase(kind, tense, negated, expr) | Edge(edge, name)
              | Not(expr) | And(expr, expr) | Or(expr, expr) | Implies(expr, expr) | Iff(expr, expr)
              | Quantified(quantifier, group) | Perfect(kind, negated, expr) | AddTo(group)
              | GroupEdit(edit, group) | Locative(kind, regions, distance)   -- removed by expand_groups
    memory    = Memory(form, cond?, req, until?)       -- thesis Table 5.1; removed by desugar_memory

A `Phrase` is a tense phrase ("you are in", "you sensed", ...) governing the expression after it; a
bare `Name` takes the tense of the phrase before it in the sentence (LTLMoP's rule). Spans are offsets
into the spec file and are left out of equality and of `dump`.

The node classes are shared by the three front languages: each class is generic in the expression
type of its children (`Not[E]`), so `expanded.Expr` (no `Quantified`) and `ir.Expr` (no `Perfect`)
are unions over the same classes and mypy proves a pass removed what it should. An unparameterized
class (`Not`, `Safety`, `Sentence`) means the surface language. The traversal kit (`children`,
`map_children`, `postorder`, `map_req`, `map_body`) is in `compiler.walk`, next to these types.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Generic, Literal, TypeAlias, Union

from hindsight.compiler.source import Source, Span

if TYPE_CHECKING:
    # PEP 696 defaults (mypy reads them): an unparameterized node class means the surface language.
    from typing_extensions import TypeVar

    E = TypeVar("E", covariant=True, default="Expr")
    B = TypeVar("B", covariant=True, default="Body")
else:
    from typing import TypeVar

    E = TypeVar("E", covariant=True)
    B = TypeVar("B", covariant=True)

NO_SPAN = Span(0, 0)


# ---------------------------------------------------------------- expressions


@dataclass(frozen=True, slots=True)
class Name:
    name: str
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Bool:
    value: bool
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


PhraseKind = Literal["region", "sensor", "action"]
Tense = Literal["present", "past"]


@dataclass(frozen=True, slots=True)
class Phrase(Generic[E]):
    """`you are in R` (region, present), `you sensed S` (sensor, past), `you are activating A`, ..."""

    kind: PhraseKind
    tense: Tense
    negated: bool
    arg: E
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Edge:
    """`start of X` (X rises: !X & X') or `end of X` (X falls: X & !X')."""

    edge: Literal["start", "end"]
    name: Name
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Not(Generic[E]):
    arg: E
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class And(Generic[E]):
    left: E
    right: E
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Or(Generic[E]):
    left: E
    right: E
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Implies(Generic[E]):
    left: E
    right: E
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Iff(Generic[E]):
    left: E
    right: E
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Quantified:
    """`any G`, `all G` or `each G` over a group's members."""

    quantifier: Literal["any", "all", "each"]
    group: Name
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Perfect(Generic[E]):
    """`you have sensed S`, `you have activated A`, `you have visited R`: the event has happened."""

    kind: PhraseKind
    negated: bool
    arg: E
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class AddTo:
    """`add (it) to G`: the region a re-synthesis discovers joins group G (thesis Section 4.1.2)."""

    group: Name
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class GroupEdit:
    """`add to G` as a sentence, `remove from G` (LTLMoP): the robot output `_add_to_G` / `_remove_from_G`.

    LTLMoP's group editing: the output's rising edge asks the executor to change group G. expand_groups
    makes it that output, declared as a custom proposition.
    """

    edit: Literal["add", "remove"]
    group: Name
    span: Span = field(default=NO_SPAN, compare=False, repr=False)

    @property
    def output(self) -> str:
        return f"_{'add_to' if self.edit == 'add' else 'remove_from'}_{self.group.name}"


LocativeKind = Literal["near", "within", "between"]
NEAR_DISTANCE = 0.5  # metres: LTLMoP's 'near' is 50 map units, 0.5 m at the importer's 0.01 m a pixel


@dataclass(frozen=True, slots=True)
class Locative:
    """`near A`, `within D of A` (or `from A`), `between A and B`: the region a locative phrase names.

    expand_groups makes it the map regions that reach into the locative's shape (compiler/locatives.py).
    """

    kind: LocativeKind
    regions: tuple[Name, ...]
    distance: float  # metres (near: NEAR_DISTANCE); 0 for between
    span: Span = field(default=NO_SPAN, compare=False, repr=False)

    @property
    def name(self) -> str:
        """The derived region's name: near_A, within_2_of_A, within_0_5_of_A, between_A_and_B."""
        if self.kind == "between":
            return f"between_{self.regions[0].name}_and_{self.regions[1].name}"
        if self.kind == "near":
            return f"near_{self.regions[0].name}"
        distance = self.distance
        written = str(int(distance)) if distance == int(distance) else str(distance).replace(".", "_")
        return f"within_{written}_of_{self.regions[0].name}"


Expr: TypeAlias = Union[
    Name,
    Bool,
    "Phrase[Expr]",
    Edge,
    "Not[Expr]",
    "And[Expr]",
    "Or[Expr]",
    "Implies[Expr]",
    "Iff[Expr]",
    Quantified,
    "Perfect[Expr]",
    AddTo,
    GroupEdit,
    Locative,
]

# ---------------------------------------------------------------- requirements

Side = Literal["env", "sys", "auto"]  # "auto": decided by the first proposition (LTLMoP's rule)


@dataclass(frozen=True, slots=True)
class Safety(Generic[E]):
    """`Always φ`, `Do φ`, `Sense φ`: φ must hold at every next step."""

    expr: E
    side: Side
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


Keyword = Literal["visit", "repeatedly", "infinitely"]


@dataclass(frozen=True, slots=True)
class Liveness(Generic[E]):
    """`Visit φ`, `Go to φ`, `Repeatedly visit φ`, `Infinitely often (do|sense) φ`.

    `keyword` matters in the memory dialect, where a bare unconditional `visit` means at least once.
    """

    expr: E
    side: Side
    keyword: Keyword = "visit"
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class StayThere:
    """`stay there`: the robot keeps its region for the step."""

    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class GoToAndStay(Generic[E]):
    """`Go to φ and stay there`: a goal φ, and once in φ the robot stays."""

    expr: E
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


ReqOf: TypeAlias = Safety[E] | Liveness[E] | StayThere | GoToAndStay[E]
Req: TypeAlias = ReqOf[Expr]

# ---------------------------------------------------------------- sentences


@dataclass(frozen=True, slots=True)
class EnvInit(Generic[E]):
    expr: E
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class RobotInit(Generic[E]):
    region: E | None
    actions: E | None
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Requirement(Generic[E]):
    req: ReqOf[E]
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class IfThen(Generic[E]):
    cond: E
    req: ReqOf[E]
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Unless(Generic[E]):
    req: ReqOf[E]
    cond: E
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class IfAndOnlyIf(Generic[E]):
    req: ReqOf[E]
    cond: E
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class SetReset(Generic[E]):
    """`X is set on S and reset on R`."""

    target: Name
    set: E
    reset: E
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Toggle(Generic[E]):
    """`X is toggled on T` (or `when T`)."""

    target: Name
    trigger: E
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class GroupDef:
    """`Group G is a, b, c`; a member may be a locative (`Group G is near a, b`)."""

    name: Name
    members: tuple[Name | Locative, ...]
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


MemoryForm = Literal[
    "once_from_now_on",  # 1: Once C then R_safe from now on
    "after_repeatedly",  # 1: After C then R_live repeatedly
    "at_least_once",  # 2: R (at least once)
    "while",  # 3: While C then R (at least once)
    "until",  # 4: After/once C then R until U
    "only_once_from_now_on",  # *1: Only once C then R_safe from now on
    "only_after_repeatedly",  # *1: Only after C then R_live repeatedly
    "eventually_only_once",  # *2: Eventually R_live only once
    "if_eventually_only_once",  # *3: If C then eventually R_live only once
    "if_only_once",  # *3: If C then R_safe only once
    "after_each_time",  # *4: After each time C, R (at least once)
    "after_first_time",  # *5: After the first time C, R (at least once)
]


@dataclass(frozen=True, slots=True)
class Memory(Generic[E]):
    """A sentence of the thesis's implicit-memory grammar (Table 5.1)."""

    form: MemoryForm
    cond: E | None
    req: ReqOf[E]
    until: E | None
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


ClassicOf: TypeAlias = (
    EnvInit[E]
    | RobotInit[E]
    | Requirement[E]
    | IfThen[E]
    | Unless[E]
    | IfAndOnlyIf[E]
    | SetReset[E]
    | Toggle[E]
    | GroupDef
)
ClassicBody: TypeAlias = ClassicOf[Expr]
Body: TypeAlias = ClassicOf[Expr] | Memory[Expr]


@dataclass(frozen=True, slots=True)
class Sentence(Generic[B]):
    """One sentence: its 0-based index, its text (comments removed) and what it says."""

    index: int
    text: str
    body: B
    span: Span = field(default=NO_SPAN, compare=False, repr=False)
    instance: str = ""  # for a copy made by expand_groups: which members it stands for


# ---------------------------------------------------------------- the spec


@dataclass(frozen=True, slots=True)
class Declared:
    """A name declared in the header, with the span where it is declared."""

    name: str
    span: Span = field(default=NO_SPAN, compare=False, repr=False)


Dialect = Literal["memory", "classic"]
Initial = Literal["robotics", "standard"]
Encoding = Literal["binary", "one-hot"]
Exploration = Literal["depth-first", "breadth-first"]
Kinds = Literal["strict", "lenient"]  # lenient: a phrase of the wrong kind is a warning (imported specs)


@dataclass(frozen=True, slots=True)
class Header:
    map: Declared | None
    sensors: tuple[Declared, ...]
    actions: tuple[Declared, ...]
    customs: tuple[Declared, ...]
    dialect: Dialect = "memory"
    initial: Initial = "robotics"
    encoding: Encoding = "binary"
    exploration: Exploration = "depth-first"
    kinds: Kinds = "strict"
    fastslow: bool = False  # synthesize for immediate actions (compiler/passes/fastslow.py)


@dataclass(frozen=True, slots=True)
class Spec(Generic[B]):
    source: Source = field(compare=False, repr=False)
    header: Header
    sentences: tuple[Sentence[B], ...]


# ---------------------------------------------------------------- dumping


def dump(node: object, indent: int = 0) -> str:
    """Print a syntax tree without spans, one field per line, for golden files and --dump-after."""
    pad = "  " * indent
    if isinstance(node, Spec):
        parts = [f"{pad}Spec", dump(node.header, indent + 1)]
        parts.extend(dump(sentence, indent + 1) for sentence in node.sentences)
        return "\n".join(parts)
    if isinstance(node, Sentence):
        instance = f" [{node.instance}]" if node.instance else ""
        return f"{pad}Sentence {node.index + 1}{instance}: {node.text}\n{dump(node.body, indent + 1)}"
    if isinstance(node, Header):
        lines = [f"{pad}Header"]
        lines.append(f"{pad}  map: {node.map.name if node.map else None}")
        for label in ("sensors", "actions", "customs"):
            names: tuple[Declared, ...] = getattr(node, label)
            lines.append(f"{pad}  {label}: [{', '.join(d.name for d in names)}]")
        for label in ("dialect", "initial", "encoding", "exploration"):
            lines.append(f"{pad}  {label}: {getattr(node, label)}")
        if node.kinds != "strict":  # shown only when set, so the dumps of other specs stay as they were
            lines.append(f"{pad}  kinds: {node.kinds}")
        return "\n".join(lines)
    return pad + _inline(node)


def _inline(node: object) -> str:
    """One line for a node; iterative (an explicit stack), so a 100,000-term chain dumps too."""
    out: list[str] = []
    stack: list[object] = [node]  # what is still to write, last first; a str is written as it is
    while stack:
        item = stack.pop()
        match item:
            case Name(name):
                out.append(name)
            case Bool(value):
                out.append("true" if value else "false")
            case bool() | None:
                out.append(repr(item))
            case str():
                out.append(item)
            case tuple():
                stack.append("]")
                stack.extend(_separated(list(item))[::-1])
                stack.append("[")
            case _ if dataclasses.is_dataclass(item) and not isinstance(item, type):
                fields = [getattr(item, f.name) for f in dataclasses.fields(item) if f.name != "span"]
                stack.append(")")
                stack.extend(_separated(fields)[::-1])
                stack.append(f"{type(item).__name__}(")
            case _:
                out.append(repr(item))
    return "".join(out)


def _separated(items: list[object]) -> list[object]:
    """The items with ", " between them (a str on the stack is written as it is)."""
    joined: list[object] = []
    for index, item in enumerate(items):
        if index:
            joined.append(", ")
        joined.append(item)
    return joined
