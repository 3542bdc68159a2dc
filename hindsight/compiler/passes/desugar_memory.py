"""desugar_memory: the thesis's implicit memory (Table 5.1) becomes explicit memory propositions.

In: `expanded.Spec` (no quantifiers). Out: `ir.Spec` (no `Memory`, no `Perfect`), where each memory
sentence is replaced by plain sentences over memory propositions and each memory by a rule
`m' <-> ((set' | m) & !reset')`. "you have sensed / activated / visited X" outside a memory
sentence's own condition becomes a Type-1 memory of X; "you have visited all G" (a conjunction
once groups are expanded) is each member visited, at any times, and so are perfect-tense clauses joined
by "and" in a memory sentence's condition: one memory per clause, combined. In the memory dialect a
bare unconditional "visit X" is Type 2 (at least once). The decisions where the table is ambiguous are
written down in docs/memory.md.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Literal, assert_never

from hindsight.compiler import expanded as x
from hindsight.compiler import ir, walk
from hindsight.compiler import syntax as s
from hindsight.compiler.diagnostics import Diagnostics
from hindsight.compiler.errorcodes import MEMORY_NEEDS_PROPOSITION, PERFECT_TENSE_MISPLACED
from hindsight.compiler.source import Span

Side = Literal["env", "sys"]


@dataclass(slots=True)
class _Memories:
    """The memory rules made so far: one proposition per distinct rule, with readable unique names."""

    taken: set[str]
    sensors: frozenset[str]
    rules: list[ir.MemoryRule] = field(default_factory=list)

    def make(
        self, base: str, set_: ir.Expr, reset: ir.Expr | None, side: Side, form: str, sentence: x.Sentence
    ) -> s.Name:
        """Return the memory proposition for a rule, reusing an equal rule made before."""
        for rule in self.rules:
            if (rule.set, rule.reset, rule.side) == (set_, reset, side):
                return s.Name(rule.name, sentence.span)
        name = f"m_{base}"
        suffix = 2
        while name in self.taken:
            name, suffix = f"m_{base}_{suffix}", suffix + 1
        self.taken.add(name)
        self.rules.append(ir.MemoryRule(name, side, set_, reset, form, sentence.index, sentence.span))
        return s.Name(name, sentence.span)


def desugar_memory(spec: x.Spec, diagnostics: Diagnostics) -> ir.Spec:
    """Replace memory sentences and perfect-tense phrases by memory propositions and their rules."""
    header = spec.header
    declared = {d.name for d in header.sensors + header.actions + header.customs}
    declared.update(
        n.name for sentence in spec.sentences for e in walk.body_exprs(sentence.body) for n in walk.names(e)
    )
    memories = _Memories(declared, frozenset(d.name for d in header.sensors))
    sentences: list[ir.Sentence] = []
    for sentence in spec.sentences:
        for body in _desugar(sentence, header.dialect, memories, spec, diagnostics):
            sentences.append(
                s.Sentence(sentence.index, sentence.text, body, sentence.span, sentence.instance)
            )
    return ir.Spec(spec.source, header, tuple(sentences), tuple(memories.rules))


def _desugar(
    sentence: x.Sentence, dialect: s.Dialect, memories: _Memories, spec: x.Spec, diagnostics: Diagnostics
) -> list[ir.Body]:
    body = sentence.body

    def perfect(expr: x.Expr) -> ir.Expr:
        return _replace_perfect(expr, sentence, memories)

    def plain(expr: x.Expr) -> ir.Expr:
        return _without_perfect(expr, "an initial condition", spec, diagnostics)

    match body:
        case s.Memory():
            return _desugar_memory_sentence(body, sentence, memories, spec, diagnostics)
        case s.Requirement(s.Liveness(expr, side, "visit") as live) if dialect == "memory" and not (
            side == "env" or (side == "auto" and _first_is_sensor(live, memories.sensors))
        ):
            m = memories.make(_base(expr), perfect(expr), None, "sys", "2 at least once", sentence)
            return [s.Requirement(s.Liveness(m, live.side, live.keyword, live.span), body.span)]
        case s.EnvInit() | s.RobotInit():
            return [walk.map_body(body, plain, plain)]
        case _:
            return [walk.map_body(body, perfect, perfect)]


def _desugar_memory_sentence(
    body: s.Memory[x.Expr], sentence: x.Sentence, memories: _Memories, spec: x.Spec, diagnostics: Diagnostics
) -> list[ir.Body]:
    form, req, span = body.form, body.req, body.span
    event = None if body.cond is None else _event(body.cond)
    until = None if body.until is None else _event(body.until)
    safety = isinstance(req, s.Safety | s.StayThere)
    target = walk.req_expr(req)

    def plain(expr: x.Expr) -> ir.Expr:
        return _without_perfect(expr, "the requirement of a memory sentence", spec, diagnostics)

    def need(kind: Literal["safety", "liveness"], hint: str) -> bool:
        example = "do ..." if kind == "safety" else "visit ..."
        if safety == (kind == "safety") and target is not None:
            return True
        diagnostics.error(
            f"memory-needs-{kind}",
            f"this memory sentence needs a {kind} requirement ({example})",
            spec.source,
            req.span,
            hint,
        )
        return False

    if target is None:
        diagnostics.error(
            MEMORY_NEEDS_PROPOSITION,
            "a memory sentence remembers whether a requirement was met; 'stay there' is not one",
            spec.source,
            req.span,
            "write what the robot must do or visit ('do <action>', 'visit <region>')",
        )
        return []
    side = _side(req, event, until, memories.sensors)

    def memory(base: str, set_: ir.Expr, reset: ir.Expr | None, row: str) -> s.Name:
        return memories.make(base, set_, reset, side, row, sentence)

    if _has_perfect(target):
        _report_perfect(target, "the requirement of a memory sentence", spec, diagnostics)
        return []
    # The row's memory is set on the condition; a condition of several clauses, some in the perfect
    # tense, is set on one memory per perfect clause (with the row's reset) and the other clauses.
    resets = {"until": until, "after_each_time": plain(target)}
    cond, cond_base = event, "event" if event is None else _base(event)
    if body.cond is not None and form in _ROWS:
        cond = _combined(body.cond, resets.get(form), f"{_ROWS[form]}, one clause", memory) or event

    def react(m: s.Name) -> ir.Body:
        """Require R while the memory holds: m' -> R in a safety, []<>(m -> R) in a liveness."""
        return s.IfThen(_next(m) if safety else m, walk.map_req(req, plain), span)

    def never_again(m: s.Name, next_step: bool, who: Side = "sys") -> ir.Body:
        assert target is not None
        never = s.Safety(s.Not(plain(target), span), who, span)
        return s.IfThen(_next(m) if next_step else _now(m), never, span)

    def never_before(m: s.Name) -> ir.Body:
        assert target is not None
        return s.IfThen(s.Not(_next(m), span), s.Safety(s.Not(plain(target), span), "sys", span), span)

    match form:
        case "once_from_now_on" | "only_once_from_now_on":
            if cond is None or not need("safety", "for a goal write 'After ... then visit ... repeatedly'"):
                return []
            m = memory(cond_base, cond, None, "1 once ... from now on")
            return [react(m)] + ([never_before(m)] if form == "only_once_from_now_on" else [])
        case "after_repeatedly" | "only_after_repeatedly":
            if cond is None or not need("liveness", "for a safety write 'Once ... then do ... from now on'"):
                return []
            m = memory(cond_base, cond, None, "1 after ... repeatedly")
            return [react(m)] + ([never_before(m)] if form == "only_after_repeatedly" else [])
        case "at_least_once" | "eventually_only_once":
            hint = (
                "write 'If <condition> then do <action> only once' for an action"
                if form == "eventually_only_once"
                else "write 'Visit <region> at least once'"
            )
            # "Eventually sense X only once", "Sense X at least once": an assumption that X happens
            # (once), over an environment memory (Chapter 5: the grammar serves both sides).
            sensed = side == "env" and isinstance(req, s.Safety)
            if not sensed and not need("liveness", hint):
                return []
            m = memory(_base(target), plain(target), None, "2 at least once")
            goal = s.Requirement(s.Liveness(m, side, "repeatedly", span), span)
            return [goal] + ([never_again(m, False, side)] if form == "eventually_only_once" else [])
        case "while" | "if_eventually_only_once" | "if_only_once":
            if cond is None or target is None:
                return []
            where = "a 'while' condition" if form == "while" else "the condition of an 'only once' sentence"
            if _has_perfect(body.cond):
                _report_perfect(body.cond, where, spec, diagnostics)
                return []
            if form == "if_eventually_only_once" and not need(
                "liveness", "write 'If ... then do ... only once'"
            ):
                return []
            if form == "if_only_once" and not need(
                "safety", "write 'If ... then eventually visit ... only once'"
            ):
                return []
            both = s.And(plain(target), cond, span)
            m = memory(f"{cond_base}_{_base(target)}", both, None, "3 while ... then")
            requirement = s.Safety(m, "sys", span) if safety else s.Liveness(m, "sys", "repeatedly", span)
            done = s.IfThen(plain(body.cond) if body.cond is not None else cond, requirement, span)
            return [done] + ([never_again(m, False)] if form != "while" else [])
        case "until":
            if cond is None or until is None or target is None:
                return []
            m = memory(f"{cond_base}_{_base(until)}", cond, until, "4 after ... until")
            return [react(m)]
        case "after_each_time":
            if cond is None or target is None:
                return []
            m = memory(f"{cond_base}_{_base(target)}", cond, plain(target), "*4 after each time")
            return [react(m)]
        case "after_first_time":
            if cond is None or target is None:
                return []
            first = memory(cond_base, cond, None, "*5 after the first time")
            met = memory(
                f"{cond_base}_{_base(target)}",
                s.And(plain(target), first, span),
                None,
                "*5 after the first time",
            )
            requirement = s.Safety(met, "sys", span) if safety else s.Liveness(met, "sys", "repeatedly", span)
            return [s.IfThen(_next(first) if safety else first, requirement, span)]
        case _:
            assert_never(form)


# The Table 5.1 row of each memory sentence with a condition, as its memories are labelled.
_ROWS: dict[s.MemoryForm, str] = {
    "once_from_now_on": "1 once ... from now on",
    "only_once_from_now_on": "1 once ... from now on",
    "after_repeatedly": "1 after ... repeatedly",
    "only_after_repeatedly": "1 after ... repeatedly",
    "until": "4 after ... until",
    "after_each_time": "*4 after each time",
    "after_first_time": "*5 after the first time",
}


def _combined(
    cond: x.Expr,
    reset: ir.Expr | None,
    form: str,
    memory: Callable[[str, ir.Expr, ir.Expr | None, str], s.Name],
) -> ir.Expr | None:
    """Return what sets the memory of a condition whose clauses joined by "and" include a perfect-tense
    one: each such clause's own memory (the clauses have happened, at any times) and the other clauses;
    None for a condition of one clause or without the perfect tense (its event sets the memory)."""
    clauses = _conjuncts(_distribute_perfect(cond))
    if len(clauses) < 2 or not any(_remembered(clause) for clause in clauses):
        return None
    parts: list[ir.Expr] = []
    for clause in clauses:
        if isinstance(clause, s.Perfect) and _remembered(clause):
            event = _event(clause.arg)
            parts.append(memory(_base(event), event, reset, form))
        else:
            parts.append(_event(clause))
    return walk.balanced(s.And, parts, cond.span)


def _remembered(clause: x.Expr) -> bool:
    return isinstance(clause, s.Perfect) and not clause.negated


def _conjuncts(expr: x.Expr) -> list[x.Expr]:
    """Return the operands of a chain of "and"s, left to right (the expression itself if it is none)."""
    found: list[x.Expr] = []
    stack = [expr]
    while stack:
        node = stack.pop()
        if isinstance(node, s.And):
            stack.extend((node.right, node.left))
        else:
            found.append(node)
    return found


def _distribute_perfect(expr: x.Expr) -> x.Expr:
    """`you have visited a and b` (so `you have visited all G`) is `you have visited a and you have
    visited b`: each member has happened, at some time, not all in one step (regions never can)."""
    match expr:
        case s.Perfect(kind, negated, arg) if _splits(arg):
            split = _split_perfect(kind, arg, expr.span)
            return s.Not(split, expr.span) if negated else split
        case _:
            return walk.map_children(expr, _distribute_perfect)


def _splits(arg: x.Expr) -> bool:
    match arg:
        case s.And():
            return True
        case s.Or(left, right):
            return _splits(left) or _splits(right)
        case _:
            return False


def _split_perfect(kind: s.PhraseKind, arg: x.Expr, span: Span) -> x.Expr:
    match arg:
        case s.And(left, right):
            return s.And(_split_perfect(kind, left, span), _split_perfect(kind, right, span), arg.span)
        case s.Or(left, right) if _splits(arg):
            return s.Or(_split_perfect(kind, left, span), _split_perfect(kind, right, span), arg.span)
        case _:
            return s.Perfect(kind, False, _distribute_perfect(arg), span)


def _side(req: x.Req, cond: ir.Expr | None, until: ir.Expr | None, sensors: frozenset[str]) -> Side:
    """A memory is the environment's when it records sensor events for an environment requirement."""
    names = [
        n.name for expr in (cond, until, walk.req_expr(req)) if expr is not None for n in walk.names(expr)
    ]
    env_req = isinstance(req, s.Safety | s.Liveness) and (
        req.side == "env" or (req.side == "auto" and bool(names) and _first_is_sensor(req, sensors))
    )
    return "env" if env_req and names and all(name in sensors for name in names) else "sys"


def _first_is_sensor(req: s.Safety[x.Expr] | s.Liveness[x.Expr], sensors: frozenset[str]) -> bool:
    names = walk.names(req.expr)
    return bool(names) and names[0].name in sensors


def _now(m: s.Name) -> ir.Expr:
    return s.Phrase("action", "past", False, m, m.span)


def _next(m: s.Name) -> ir.Expr:
    return s.Phrase("action", "present", False, m, m.span)


def _map_perfect(expr: x.Expr, rewrite: Callable[[s.Perfect[x.Expr]], ir.Expr]) -> ir.Expr:
    """Rebuild an expression with each outermost perfect-tense phrase replaced by `rewrite` of it."""
    match expr:
        case s.Perfect():
            return rewrite(expr)
        case _:
            return walk.map_children(expr, lambda child: _map_perfect(child, rewrite))


def _event(expr: x.Expr) -> ir.Expr:
    """Return the event a memory sentence's condition names: perfect-tense phrases lose their tense."""

    def tenseless(perfect: s.Perfect[x.Expr]) -> ir.Expr:
        inner = _event(perfect.arg)
        return s.Not(inner, perfect.span) if perfect.negated else inner

    return _map_perfect(expr, tenseless)


def _replace_perfect(expr: x.Expr, sentence: x.Sentence, memories: _Memories) -> ir.Expr:
    """Outside a memory sentence's condition, `you have sensed X` is a Type-1 memory of X."""

    def remembered(perfect: s.Perfect[x.Expr]) -> ir.Expr:
        event = _event(perfect.arg)
        m = memories.make(_base(event), event, None, "sys", "1 perfect tense", sentence)
        return s.Phrase("action", "present", perfect.negated, m, perfect.span)

    return _map_perfect(_distribute_perfect(expr), remembered)


_PERFECT_HINTS = {
    "an initial condition": "nothing has happened before the first state: say what holds in it "
    "('Environment starts with truck', 'Robot starts in entrance')",
    "the requirement of a memory sentence": "the sentence remembers for you: write what the robot must "
    "do or visit ('do wear_tux', 'visit kitchen')",
    "a 'while' condition": "'while' reads the condition as it is now: write 'While you are sensing ...', "
    "or 'After you have sensed ... then visit ... repeatedly' for what has happened",
    "the condition of an 'only once' sentence": "write the condition as it is now ('If you are sensing "
    "...'), or remember the event with 'Once you have sensed ... then ... from now on'",
}


def _has_perfect(expr: x.Expr | None) -> bool:
    return expr is not None and any(isinstance(node, s.Perfect) for node in walk.preorder(expr))


def _without_perfect(expr: x.Expr, where: str, spec: x.Spec, diagnostics: Diagnostics) -> ir.Expr:
    """Where perfect tense has no meaning (an initial condition, a memory sentence's requirement, a
    `while` condition), report each perfect-tense phrase, with a rewording."""

    def misplaced(perfect: s.Perfect[x.Expr]) -> ir.Expr:
        diagnostics.error(
            PERFECT_TENSE_MISPLACED,
            f"perfect tense ('you have ...') has no meaning in {where}",
            spec.source,
            perfect.span,
            _PERFECT_HINTS[where],
        )
        return s.Bool(False, perfect.span)

    return _map_perfect(expr, misplaced)


def _report_perfect(expr: x.Expr | None, where: str, spec: x.Spec, diagnostics: Diagnostics) -> None:
    if expr is not None:
        _without_perfect(expr, where, spec, diagnostics)


def _base(expr: x.Expr) -> str:
    """Return a readable memory name stem for an event: its names, with `not_` for negations."""
    words: list[str] = []
    for node in walk.preorder(expr):
        match node:
            case s.Name(name):
                words.append(name)
            case s.Not() | s.Phrase(negated=True) | s.Perfect(negated=True):
                words.append("not")
            case s.Edge(edge, name):
                words.extend((edge, name.name))
            case s.Bool(value):
                words.append("true" if value else "false")
    stem = re.sub(r"_+", "_", "_".join(w.removeprefix("m_") for w in words)).strip("_")
    return stem or "event"
