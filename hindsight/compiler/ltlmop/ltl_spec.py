"""LTLMoP's raw LTL specs (`parser: ltl`) to the lowered GR(1) language, every formula located.

In: the project's `Spec:` lines and the names the import knows (kinds after renames, the pieces each
region became). Out: a `lowered.Spec` (regions as one output per piece, as lower_to_gr1 gives) or None
after located diagnostics. LTLMoP's format (`SpecCompiler._writeLTLFile`): the lines above a line of
dashes are the environment's assumptions, the lines below the robot's guarantees, each line one
conjunct in JTLV's syntax (`[]`, `<>`, `next(...)`, `!`, `&`, `|`, `->`, `<->`, `TRUE`, `FALSE`,
`e.sensor`, `s.output`, region names bare or with `s.`). Each top-level conjunct is sorted as JTLV's
GROneParser does: `[]<>φ` is a goal, `[]φ` a safety, anything else an initial condition. A conjunct
outside GR(1) (`<>` alone, `U`, `W`, a temporal operator inside another, next inside next, next in an
initial condition or a goal, an assumption about the robot's next step) is `ltlmop-ltl-not-gr1` at
the operator that leaves the fragment.
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Literal

from hindsight.compiler import gr1, lowered
from hindsight.compiler.diagnostics import Diagnostics, did_you_mean
from hindsight.compiler.errorcodes import UNKNOWN_NAME, WRONG_KIND, ErrorCode
from hindsight.compiler.ltlmop import codes
from hindsight.compiler.ltlmop.sections import Line
from hindsight.compiler.source import Source, Span

Side = Literal["env", "sys"]
Mode = Literal["init", "safety", "liveness"]
_DASHES = re.compile(r"\s*-+\s*\Z")
_TOKEN = re.compile(
    r"(?P<space>\s+)|(?P<always_eventually>\[\]\s*<>)|(?P<always>\[\])|(?P<eventually><>)"
    r"|(?P<iff><->)|(?P<implies>->)|(?P<not>!|~)|(?P<and>&&?)|(?P<or>\|\|?)|(?P<open>\()|(?P<close>\))"
    r"|(?P<name>(?:[es]\.)?[A-Za-z_][A-Za-z0-9_]*)"
)
_WORDS = {"next": "next", "U": "until", "W": "weak_until", "true": "const", "false": "const"}
_UNARY = ("not", "always", "eventually", "always_eventually", "next")
_TEMPORAL = {"always": "[]", "eventually": "<>", "always_eventually": "[]<>", "until": "U", "weak_until": "W"}
OUTPUT_KINDS = frozenset({"action", "custom", "region", "obstacle"})


@dataclass(frozen=True, slots=True)
class Node:
    """A parsed LTL formula: an operator (`name`, `const`, `not`, `and`, ..., `until`) and its operands."""

    op: str
    args: tuple[Node, ...]
    span: Span
    text: str = ""  # the name or constant as written
    at: Span | None = None  # a binary temporal operator's own token (U, W), where its error points


@dataclass(frozen=True, slots=True)
class Names:
    """What the import knows about names: kinds (after renames), enabled propositions, region pieces."""

    kinds: Mapping[str, str]  # sensor, action, custom, region, obstacle, group
    enabled: frozenset[str]  # the sensors and actions LTLMoP compiles (flag 1), customs
    renames: Mapping[str, str]
    pieces: Mapping[str, tuple[str, ...]]  # a region (and 'others') -> its pieces


@dataclass(frozen=True, slots=True)
class Formula:
    """One conjunct of a raw LTL line, sorted into its GR(1) part, for the import report."""

    line: Line
    part: gr1.Part
    formula: lowered.Formula


class _Problem(Exception):
    """A located problem with a formula: raised while reading or sorting one, reported by the caller."""

    def __init__(self, code: ErrorCode, message: str, span: Span, hint: str) -> None:
        super().__init__(message)
        self.code, self.message, self.span, self.hint = code, message, span, hint


def is_dash_line(text: str) -> bool:
    """Tell whether a Spec line is the line of dashes between assumptions and guarantees."""
    return _DASHES.fullmatch(text) is not None and "-" in text


def formula_lines(lines: Sequence[Line]) -> list[tuple[Side, Line]]:
    """Return the lines that hold formulas, each with its side (comments and blank lines dropped)."""
    side: Side = "env"
    found: list[tuple[Side, Line]] = []
    for line in lines:
        body = line.text.partition("#")[0]
        if is_dash_line(body):
            side = "sys"
        elif body.strip():
            found.append((side, Line(body.rstrip(), line.start)))
    return found


def translate_ltl(
    project_source: Source,
    lines: Sequence[Line],
    names: Names,
    variables: tuple[gr1.Variable, ...],
    diagnostics: Diagnostics,
) -> tuple[lowered.Spec, tuple[Formula, ...]] | None:
    """Translate a raw LTL spec; None after an error (every line is checked, each error reported)."""
    if not any(is_dash_line(line.text.partition("#")[0]) for line in lines):
        at = lines[0].span if lines else Span(0, min(1, len(project_source.text)))
        diagnostics.error(
            codes.LTL_SYNTAX,
            "a raw LTL spec has no line of dashes between the assumptions and the guarantees",
            project_source,
            at,
            "put the environment's formulas first, then a line '--', then the robot's (LTLMoP's format)",
        )
        return None
    parts: dict[gr1.Part, list[lowered.Conjunct]] = {part: [] for part in gr1.PARTS}
    formulas: list[Formula] = []
    sentences: list[gr1.Sentence] = []
    failed = False
    for index, (side, line) in enumerate(formula_lines(lines)):
        sentences.append(gr1.Sentence(index, project_source.line_col(line.start)[0], line.text.strip()))
        try:
            tree = _Parser(line).formula()
        except _Problem as problem:
            diagnostics.error(problem.code, problem.message, project_source, problem.span, problem.hint)
            failed = True
            continue
        for conjunct in _conjuncts(tree):
            try:
                part, formula = _sort(conjunct, side, names)
            except _Problem as problem:
                diagnostics.error(problem.code, problem.message, project_source, problem.span, problem.hint)
                failed = True
                continue
            provenance = gr1.Provenance("sentence", index, conjunct.span)
            parts[part].append(lowered.Conjunct(formula, provenance))
            formulas.append(Formula(line, part, formula))
    if failed:
        return None
    spec = lowered.Spec(
        variables=variables,
        env_init=tuple(parts["env_init"]),
        env_safety=tuple(parts["env_safety"]),
        env_liveness=tuple(parts["env_liveness"]),
        sys_init=tuple(parts["sys_init"]),
        sys_safety=tuple(parts["sys_safety"]),
        sys_liveness=tuple(parts["sys_liveness"]),
        initial="robotics",
        sentences=tuple(sentences),
    )
    return spec, tuple(formulas)


# ---------------------------------------------------------------- reading


@dataclass(frozen=True, slots=True)
class _Token:
    kind: str
    text: str
    span: Span


def _tokens(line: Line) -> Iterator[_Token]:
    position = 0
    text = line.text
    while position < len(text):
        match = _TOKEN.match(text, position)
        if match is None:
            span = Span(line.start + position, line.start + position + 1)
            raise _Problem(
                codes.LTL_SYNTAX,
                f"unexpected character {text[position]!r} in an LTL formula",
                span,
                "LTLMoP's LTL has [] <> next() ! & | -> <-> TRUE FALSE, e.sensor and s.output",
            )
        kind = match.lastgroup or ""
        position = match.end()
        if kind == "space":
            continue
        word = match[0]
        if kind == "name":
            kind = _WORDS.get(word if word in ("U", "W") else word.lower(), "name")
        yield _Token(kind, word, Span(line.start + match.start(), line.start + match.end()))


class _Parser:
    """Recursive descent, loosest first: <->, -> (to the right), |, &, U and W, then the unary operators."""

    def __init__(self, line: Line) -> None:
        self.tokens = list(_tokens(line))
        self.position = 0
        self.end = Span(line.start + len(line.text), line.start + len(line.text) + 1)

    def formula(self) -> Node:
        node = self._iff()
        if self.position < len(self.tokens):
            token = self.tokens[self.position]
            raise _Problem(
                codes.LTL_SYNTAX,
                f"unexpected '{token.text}' after a complete formula",
                token.span,
                "each line is one formula; join two with '&'",
            )
        return node

    def _peek(self) -> _Token | None:
        return self.tokens[self.position] if self.position < len(self.tokens) else None

    def _take(self, *kinds: str) -> _Token | None:
        token = self._peek()
        if token is not None and token.kind in kinds:
            self.position += 1
            return token
        return None

    def _binary(self, op: str, left: Node, right: Node) -> Node:
        return Node(op, (left, right), Span(left.span.start, right.span.end))

    def _iff(self) -> Node:
        node = self._implies()
        while self._take("iff"):
            node = self._binary("iff", node, self._implies())
        return node

    def _implies(self) -> Node:
        node = self._or()
        if self._take("implies"):
            return self._binary("implies", node, self._implies())
        return node

    def _or(self) -> Node:
        node = self._and()
        while self._take("or"):
            node = self._binary("or", node, self._and())
        return node

    def _and(self) -> Node:
        node = self._until()
        while self._take("and"):
            node = self._binary("and", node, self._until())
        return node

    def _until(self) -> Node:
        node = self._unary()
        token = self._take("until", "weak_until")
        if token is not None:
            right = self._unary()
            span = Span(node.span.start, right.span.end)
            return Node(token.kind, (node, right), span, token.text, token.span)
        return node

    def _unary(self) -> Node:
        token = self._take(*_UNARY)
        if token is not None:
            operand = self._unary()
            return Node(token.kind, (operand,), Span(token.span.start, operand.span.end), token.text)
        return self._atom()

    def _atom(self) -> Node:
        token = self._peek()
        if token is None:
            raise _Problem(
                codes.LTL_SYNTAX, "the formula ends too early", self.end, "a name or '(' is missing"
            )
        self.position += 1
        if token.kind == "open":
            inner = self._iff()
            close = self._take("close")
            if close is None:
                at = self._peek()
                raise _Problem(
                    codes.LTL_SYNTAX,
                    "'(' is not closed",
                    token.span,
                    f"add ')' before '{at.text}'" if at is not None else "add ')' at the end of the line",
                )
            return Node(inner.op, inner.args, Span(token.span.start, close.span.end), inner.text)
        if token.kind in ("name", "const"):
            return Node(token.kind, (), token.span, token.text)
        raise _Problem(
            codes.LTL_SYNTAX,
            f"expected a name, TRUE, FALSE or '(' and found '{token.text}'",
            token.span,
            "LTLMoP's LTL: [] <> next() ! & | -> <-> around e.sensor, s.output and region names",
        )


# ---------------------------------------------------------------- sorting into GR(1)


def _conjuncts(node: Node) -> Iterator[Node]:
    """Split top-level conjunctions, as JTLV does with the conjuncts of an LTLSPEC."""
    if node.op == "and":
        for arg in node.args:
            yield from _conjuncts(arg)
    else:
        yield node


def _sort(node: Node, side: Side, names: Names) -> tuple[gr1.Part, lowered.Formula]:
    mode: Mode = "init"
    body = node
    if node.op == "always_eventually":
        mode, body = "liveness", node.args[0]
    elif node.op == "always" and node.args[0].op == "eventually":
        mode, body = "liveness", node.args[0].args[0]
    elif node.op == "always":
        mode, body = "safety", node.args[0]
    elif node.op == "eventually":
        raise _Problem(
            codes.LTL_NOT_GR1,
            "'<>' alone (eventually, once) is not GR(1)",
            node.span,
            "GR(1) goals hold infinitely often: write '[]<>(...)', or use a custom set once the goal is met",
        )
    return _PARTS[side, mode], _Translate(side, mode, names).formula(body)


_PARTS: dict[tuple[Side, Mode], gr1.Part] = {
    ("env", "init"): "env_init",
    ("env", "safety"): "env_safety",
    ("env", "liveness"): "env_liveness",
    ("sys", "init"): "sys_init",
    ("sys", "safety"): "sys_safety",
    ("sys", "liveness"): "sys_liveness",
}


@dataclass(frozen=True, slots=True)
class _Translate:
    side: Side
    mode: Mode
    names: Names

    def formula(self, node: Node, primed: bool = False) -> lowered.Formula:
        match node.op:
            case "name":
                return self._name(node, primed)
            case "const":
                return gr1.Const(node.text.lower() == "true")
            case "not":
                return gr1.neg(self.formula(node.args[0], primed))
            case "and":
                return gr1.conj(self.formula(arg, primed) for arg in node.args)
            case "or":
                return gr1.disj(self.formula(arg, primed) for arg in node.args)
            case "implies":
                return gr1.Implies(self.formula(node.args[0], primed), self.formula(node.args[1], primed))
            case "iff":
                return gr1.Iff(self.formula(node.args[0], primed), self.formula(node.args[1], primed))
            case "next":
                return self._next(node, primed)
        raise _Problem(codes.LTL_NOT_GR1, *self._temporal_problem(node))

    def _next(self, node: Node, primed: bool) -> lowered.Formula:
        if self.mode == "init":
            raise _Problem(
                codes.LTL_NOT_GR1,
                "an initial condition cannot read the next step",
                node.span,
                "write the formula inside '[](...)' if it is a safety",
            )
        if self.mode == "liveness":
            raise _Problem(
                codes.LTL_NOT_GR1,
                "a GR(1) goal reads the current step only",
                node.span,
                "'[]<>(next(p))' holds exactly when '[]<>(p)' does: drop next",
            )
        if primed:
            raise _Problem(
                codes.LTL_NOT_GR1, "next inside next is not GR(1)", node.span, "a safety relates two steps"
            )
        inner = self.formula(node.args[0], True)
        return inner if isinstance(inner, gr1.Const) else gr1.Next(inner)

    def _temporal_problem(self, node: Node) -> tuple[str, Span, str]:
        written = _TEMPORAL.get(node.op, node.op)
        if node.op in ("until", "weak_until"):
            return (
                f"'{written}' is not GR(1)",
                node.at or node.span,
                "GR(1) has initial conditions, safeties '[](...)' and goals '[]<>(...)'; "
                "a custom proposition set and reset by safeties can remember what 'U' waits for",
            )
        return (
            f"'{written}' inside another temporal operator is not GR(1)",
            node.span,
            "a line is an initial condition, '[](...)' over this step and next(), or '[]<>(...)' "
            "over this step",
        )

    def _name(self, node: Node, primed: bool) -> lowered.Formula:
        prefix, _, written = node.text.rpartition(".")
        name = self.names.renames.get(written, written)
        kind = self.names.kinds.get(name)
        if re.fullmatch(r"bit\d+", written) and prefix == "s":
            raise _Problem(
                codes.LTL_NOT_GR1,
                f"'{node.text}' is a bit of LTLMoP's region encoding, which Hindsight makes itself",
                node.span,
                "name the regions instead (s.kitchen); the encoding's bits follow from the map",
            )
        if written == "FOLLOW_SENSOR_CONSTRAINTS":
            raise _Problem(
                codes.LTL_NOT_GR1,
                "LTLMoP's FOLLOW_SENSOR_CONSTRAINTS macro (a copy of the map's topology on sensors sbit*) "
                "is not supported",
                node.span,
                "write the target's moves as assumptions over its sensors, one '[](...)' per region",
            )
        if kind is None or kind == "group":
            known = [n for n, k in self.names.kinds.items() if k != "group"]
            raise _Problem(
                UNKNOWN_NAME,
                f"unknown name '{written}' in an LTL formula",
                node.span,
                did_you_mean(name, known) or "raw LTL names sensors (e.x), outputs (s.x) and regions",
            )
        if kind in ("sensor", "action") and name not in self.names.enabled:
            raise _Problem(
                UNKNOWN_NAME,
                f"'{written}' is disabled in the project ({written}, 0)",
                node.span,
                f"LTLMoP compiles only enabled propositions: set '{written}, 1'",
            )
        if prefix == "e" and kind != "sensor":
            raise _Problem(
                WRONG_KIND,
                f"'{written}' is a robot proposition ({kind}); 'e.' marks sensors",
                node.span,
                f"write 's.{written}'",
            )
        if prefix == "s" and kind == "sensor":
            raise _Problem(
                WRONG_KIND,
                f"'{written}' is a sensor; 's.' marks outputs",
                node.span,
                f"write 'e.{written}'",
            )
        if primed and self.side == "env" and kind in OUTPUT_KINDS:
            raise _Problem(
                codes.LTL_NOT_GR1,
                f"an assumption cannot read the robot's next step ('{written}' in next)",
                node.span,
                "in an assumption, read outputs at the current step: move them out of next()",
            )
        if kind == "obstacle":
            return gr1.FALSE  # LTLMoP removes obstacles from the map
        if kind == "region":
            return gr1.disj(gr1.Var(piece) for piece in self.names.pieces.get(name, ()))
        return gr1.Var(name)
