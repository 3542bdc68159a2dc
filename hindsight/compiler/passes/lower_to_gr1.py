"""lower_to_gr1: sentences to the six GR(1) parts, with LTLMoP's tense rule for next.

In: `ir.Spec` (groups expanded, memory desugared) and the map's region names. Out: `lowered.Spec`, where
each region is still a one-hot output of kind "region" and "stay there" is the `Stay` macro; both are
removed by encode_regions. The tense rule: inside a safety, the requirement and present-tense
phrases ("you are in", "you are sensing") read the next step, past tense ("you were in", "you
sensed") the current one, and a bare name takes the tense of the phrase before it; liveness and
initial conditions never read the next step.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal, Protocol, assert_never

from hindsight.compiler import gr1, ir, lowered, walk
from hindsight.compiler import syntax as s
from hindsight.compiler.diagnostics import Diagnostics
from hindsight.compiler.errorcodes import (
    EDGE_IN_ENV,
    EDGE_OUTSIDE_SAFETY,
    ENV_READS_ROBOT_NOW,
    IFF_STAY,
    INVALID_GR1,
    MIXED_SAFETY,
    REGIONS_AT_ONCE,
    WRONG_KIND,
)
from hindsight.compiler.names import RESYNTHESIZE
from hindsight.compiler.passes.check_names import Kind, NameTable
from hindsight.compiler.passes.collect_resynthesis import resynthesizes
from hindsight.compiler.source import Source, Span

Mode = Literal["safety", "liveness", "init"]
Side = Literal["env", "sys"]
ROBOT_KINDS = frozenset({"action", "custom", "region"})


@dataclass(slots=True)
class _Tense:
    """The tense a bare name takes: that of the last phrase seen, left to right in the sentence."""

    next_step: bool = False


@dataclass(frozen=True, slots=True)
class _Context:
    mode: Mode
    side: Side
    table: NameTable
    source: Source
    diagnostics: Diagnostics
    # set/reset conditions read bare sensors at the next step and robot names now (LTLMoP)
    sensors_next: bool = False
    tense: _Tense = field(default_factory=_Tense)

    def fresh(self, next_step: bool) -> _Context:
        return _Context(
            self.mode,
            self.side,
            self.table,
            self.source,
            self.diagnostics,
            self.sensors_next,
            _Tense(next_step),
        )


@dataclass(slots=True)
class _Parts:
    env_init: list[lowered.Conjunct] = field(default_factory=list)
    env_safety: list[lowered.Conjunct] = field(default_factory=list)
    env_liveness: list[lowered.Conjunct] = field(default_factory=list)
    sys_init: list[lowered.Conjunct] = field(default_factory=list)
    sys_safety: list[lowered.Conjunct] = field(default_factory=list)
    sys_liveness: list[lowered.Conjunct] = field(default_factory=list)

    def add(self, side: Side, mode: Mode, formula: lowered.Formula, provenance: gr1.Provenance) -> None:
        part = {"init": "init", "safety": "safety", "liveness": "liveness"}[mode]
        target: list[lowered.Conjunct] = getattr(self, f"{side}_{part}")
        target.append(lowered.Conjunct(formula, provenance))


def lower_to_gr1(spec: ir.Spec, regions: tuple[str, ...], diagnostics: Diagnostics) -> lowered.Spec:
    """Translate every sentence and memory rule into GR(1) conjuncts, each with its provenance."""
    header = spec.header
    kinds: dict[str, Kind] = {name: "region" for name in regions}
    kinds.update({d.name: "sensor" for d in header.sensors})
    kinds.update({d.name: "action" for d in header.actions})
    kinds.update({d.name: "custom" for d in header.customs})
    kinds.update({m.name: ("sensor" if m.side == "env" else "custom") for m in spec.memories})
    kinds.setdefault(RESYNTHESIZE, "action")
    table = NameTable(kinds)
    parts = _Parts()
    groups: list[tuple[str, tuple[str, ...]]] = []
    resynthesize = uses_resynthesize(spec)
    for sentence in spec.sentences:
        origin: gr1.Origin = "quantifier" if sentence.instance else "sentence"
        provenance = gr1.Provenance(origin, sentence.index, sentence.span, sentence.instance)
        body = sentence.body
        if isinstance(body, s.GroupDef):
            groups.append((body.name.name, tuple(m.name for m in body.members)))
            continue
        _lower_sentence(body, provenance, table, spec, parts, diagnostics)
    for memory in spec.memories:
        _lower_memory(memory, table, spec, parts, diagnostics)
    _memory_requirements_from_the_first_step(parts, frozenset(m.name for m in spec.memories))
    variables = (
        tuple(gr1.Variable(d.name, "sensor") for d in header.sensors)
        + tuple(gr1.Variable(m.name, "env_memory") for m in spec.memories if m.side == "env")
        + tuple(gr1.Variable(d.name, "action") for d in header.actions)
        + ((gr1.Variable(RESYNTHESIZE, "resynthesize"),) if resynthesize else ())
        + tuple(gr1.Variable(d.name, "custom") for d in header.customs)
        + tuple(gr1.Variable(m.name, "memory") for m in spec.memories if m.side == "sys")
        + tuple(gr1.Variable(name, "region") for name in regions)
    )
    source = spec.source
    seen: set[int] = set()
    sentences: list[gr1.Sentence] = []
    for sentence in spec.sentences:
        if sentence.index not in seen:
            seen.add(sentence.index)
            sentences.append(
                gr1.Sentence(sentence.index, source.line_col(sentence.span.start)[0], sentence.text)
            )
    result = lowered.Spec(
        variables=variables,
        env_init=tuple(parts.env_init),
        env_safety=tuple(parts.env_safety),
        env_liveness=tuple(parts.env_liveness),
        sys_init=tuple(parts.sys_init),
        sys_safety=tuple(parts.sys_safety),
        sys_liveness=tuple(parts.sys_liveness),
        initial=header.initial,
        sentences=tuple(sentences),
        groups=tuple(groups),
    )
    if not regions and not diagnostics.has_errors:
        _report_stay_without_map(result, source, diagnostics)
    _report_regions_at_once(result, frozenset(regions), source, diagnostics)
    return result


def _report_regions_at_once(
    spec: lowered.Spec, regions: frozenset[str], source: Source, diagnostics: Diagnostics
) -> None:
    """Warn of a sentence that asks for two regions at one step (`If you are in all G`): never true."""
    reported: set[int | None] = set()
    for part in gr1.PARTS:
        for conjunct in spec.part(part):
            pair = _regions_at_once(conjunct.formula, regions)
            why = conjunct.provenance
            if pair is None or why.sentence in reported:
                continue
            reported.add(why.sentence)
            diagnostics.warning(
                REGIONS_AT_ONCE,
                f"'{pair[0]} and {pair[1]}' can never hold: the robot is in one region at a time",
                source,
                why.span,
                "for each of them at some time write 'you have visited all <group>' (or '... a and you "
                "have visited b'); for one of them write 'any <group>' or 'or'",
            )


def _regions_at_once(formula: lowered.Formula, regions: frozenset[str]) -> tuple[str, str] | None:
    """Return two regions a conjunction in the formula needs at the same step, if there are such."""
    stack = [formula]
    while stack:
        node = stack.pop()
        if isinstance(node, gr1.And):
            found: dict[bool, str] = {}
            for arg in node.args:
                primed = isinstance(arg, gr1.Next)
                atom = arg.arg if isinstance(arg, gr1.Next) else arg
                if isinstance(atom, gr1.Var) and atom.name in regions:
                    if primed in found and found[primed] != atom.name:
                        return found[primed], atom.name
                    found[primed] = atom.name
        stack.extend(lowered.children(node))
    return None


def _report_stay_without_map(spec: lowered.Spec, source: Source, diagnostics: Diagnostics) -> None:
    """Without a map no region encoding expands "stay there": report each such conjunct."""
    for part in gr1.PARTS:
        for conjunct in spec.part(part):
            if lowered.has_stay(conjunct.formula):
                diagnostics.error(
                    INVALID_GR1,
                    f"{part}: 'stay there' was not expanded in '{lowered.show(conjunct.formula)}'",
                    source,
                    conjunct.provenance.span,
                    "this is a bug in Hindsight; please report it with the spec",
                )


def uses_resynthesize(spec: ir.Spec) -> bool:
    """Tell whether any sentence names the re-synthesize action."""
    return any(
        n.name == RESYNTHESIZE
        for sentence in spec.sentences
        for e in walk.body_exprs(sentence.body)
        for n in walk.names(e)
    )


def _lower_memory(
    memory: ir.MemoryRule, table: NameTable, spec: ir.Spec, parts: _Parts, diagnostics: Diagnostics
) -> None:
    """m' <-> ((set' | m) & !reset'), and initially m <-> (set & !reset)."""
    side: Side = memory.side
    ctx = _Context("safety", side, table, spec.source, diagnostics)
    on_next = _expr(memory.set, ctx.fresh(True), True)
    off_next = None if memory.reset is None else _expr(memory.reset, ctx.fresh(True), True)
    init_ctx = _Context("init", side, table, spec.source, diagnostics)
    on_now = _expr(memory.set, init_ctx.fresh(False), False)
    off_now = None if memory.reset is None else _expr(memory.reset, init_ctx.fresh(False), False)
    m = gr1.Var(memory.name)
    update = gr1.disj((on_next, m))
    initial = on_now
    if off_next is not None and off_now is not None:
        update = gr1.conj((update, gr1.neg(off_next)))
        initial = gr1.conj((on_now, gr1.neg(off_now)))
    note = f"{memory.name} ({memory.form})"
    provenance = gr1.Provenance("memory", memory.sentence, memory.span, note)
    parts.add(side, "init", gr1.Iff(m, initial), provenance)
    parts.add(side, "safety", gr1.Iff(gr1.Next(m), update), provenance)


def _memory_requirements_from_the_first_step(parts: _Parts, memories: frozenset[str]) -> None:
    """Hold a memory's safety requirement in the initial state too: Table 5.1's `[](m -> R)`.

    The tense rule reads a safety at the next step (`m' -> R'`), which leaves the first state free; a
    memory can be set there (a robot that starts sensing truck has sensed it), so each requirement that
    reads a memory and only the next step is also read at the first step, as an initial condition.
    """
    for side in ("env", "sys"):
        for conjunct in tuple(getattr(parts, f"{side}_safety")):
            if conjunct.provenance.origin == "memory" or not _names(conjunct.formula) & memories:
                continue
            now = _at_the_first_step(conjunct.formula)
            if now is not None:
                parts.add(side, "init", now, conjunct.provenance)


def _names(formula: lowered.Formula) -> set[str]:
    stack, found = [formula], set()
    while stack:
        node = stack.pop()
        if isinstance(node, gr1.Var):
            found.add(node.name)
        stack.extend(lowered.children(node))
    return found


def _at_the_first_step(formula: lowered.Formula) -> lowered.Formula | None:
    """Return a formula of the next step only read at the current one, or None if it reads both (or Stay)."""
    match formula:
        case gr1.Next(arg):
            return arg if lowered.next_depth(arg) == 0 and not lowered.has_stay(arg) else None
        case gr1.Const():
            return formula
        case gr1.Var() | lowered.Stay():
            return None
        case _:
            operands: list[lowered.Formula] = []
            for child in lowered.children(formula):
                operand = _at_the_first_step(child)
                if operand is None:
                    return None
                operands.append(operand)
            rebuilt = iter(operands)
            return lowered.map_children(formula, lambda _child: next(rebuilt))


def _lower_sentence(
    body: ir.Body,
    provenance: gr1.Provenance,
    table: NameTable,
    spec: ir.Spec,
    parts: _Parts,
    diagnostics: Diagnostics,
) -> None:
    source = spec.source

    def context(mode: Mode, side: Side, *, sensors_next: bool = False) -> _Context:
        return _Context(mode, side, table, source, diagnostics, sensors_next)

    match body:
        case s.EnvInit(expr):
            formula = _all_of(expr, spec.header.sensors) or _expr(expr, context("init", "env"), False)
            parts.add("env", "init", formula, provenance)
        case s.RobotInit(region, actions):
            formulas: list[lowered.Formula] = []
            if region is not None:
                formulas.append(_expr(region, context("init", "sys"), False))
            if actions is not None:
                # "with false" switches off every action and custom, re-synthesize too (thesis Listing 2)
                resynthesize = s.Declared(RESYNTHESIZE) if uses_resynthesize(spec) else None
                robot = spec.header.actions + spec.header.customs + ((resynthesize,) if resynthesize else ())
                formulas.append(_all_of(actions, robot) or _expr(actions, context("init", "sys"), False))
            parts.add("sys", "init", gr1.conj(formulas), provenance)
        case s.Requirement(req):
            _lower_conditional(None, req, "if", provenance, parts, context)
        case s.IfThen(cond, req):
            _lower_conditional(cond, req, "if", provenance, parts, context)
        case s.Unless(req, cond):
            _lower_conditional(cond, req, "unless", provenance, parts, context)
        case s.IfAndOnlyIf(req, cond):
            _lower_conditional(cond, req, "iff", provenance, parts, context)
        case s.SetReset(target, set_, reset):
            ctx = context("safety", "sys", sensors_next=True)
            on = _expr(set_, ctx.fresh(False), False)
            off = _expr(reset, ctx.fresh(False), False)
            x = gr1.Var(target.name)
            for formula in (
                gr1.Implies(gr1.conj((on, gr1.neg(off))), gr1.Next(x)),
                gr1.Implies(off, gr1.Not(gr1.Next(x))),
                gr1.Implies(gr1.conj((x, gr1.neg(off))), gr1.Next(x)),
                gr1.Implies(gr1.conj((gr1.Not(x), gr1.neg(on))), gr1.Not(gr1.Next(x))),
            ):
                parts.add("sys", "safety", formula, provenance)
        case s.Toggle(target, trigger):
            ctx = context("safety", "sys")
            t = _expr(trigger, ctx.fresh(False), False)
            x = gr1.Var(target.name)
            for formula in (
                gr1.Implies(gr1.conj((x, t)), gr1.Not(gr1.Next(x))),
                gr1.Implies(gr1.conj((gr1.Not(x), t)), gr1.Next(x)),
                gr1.Implies(gr1.conj((x, gr1.neg(t))), gr1.Next(x)),
                gr1.Implies(gr1.conj((gr1.Not(x), gr1.neg(t))), gr1.Not(gr1.Next(x))),
            ):
                parts.add("sys", "safety", formula, provenance)
        case s.GroupDef():
            pass
        case _:
            assert_never(body)


Connective = Literal["if", "unless", "iff"]


def _connect(connective: Connective, cond: lowered.Formula | None, req: lowered.Formula) -> lowered.Formula:
    if cond is None:
        return req
    match connective:
        case "if":
            return gr1.Implies(cond, req)
        case "unless":
            return gr1.disj((req, cond))
        case "iff":
            return gr1.Iff(cond, req)
        case _:
            assert_never(connective)


def _lower_conditional(
    cond: ir.Expr | None,
    req: ir.Req,
    connective: Connective,
    provenance: gr1.Provenance,
    parts: _Parts,
    context: _ContextFactory,
) -> None:
    match req:
        case s.Safety(expr, side_word):
            side = _side(expr, side_word, context("safety", "sys"))
            ctx = context("safety", side)
            # A re-synthesis rule reads its sensor when the action is taken (formula 4.1, S' ->
            # resynthesize'), also a bare `If S then do re-synthesize`; `you were sensing S` reads now.
            sensor_next = resynthesizes(req)
            condition = None if cond is None else _expr(cond, ctx.fresh(sensor_next), sensor_next)
            requirement = _expr(expr, ctx.fresh(True), True)
            if side == "env":
                _check_env_requirement(expr, ctx)
            parts.add(side, "safety", _connect(connective, condition, requirement), provenance)
        case s.Liveness(expr, side_word):
            side = _side(expr, side_word, context("liveness", "sys"))
            ctx = context("liveness", side)
            condition = None if cond is None else _expr(cond, ctx.fresh(False), False)
            requirement = _expr(expr, ctx.fresh(False), False)
            parts.add(side, "liveness", _connect(connective, condition, requirement), provenance)
        case s.StayThere():
            ctx = context("safety", "sys")
            condition = None if cond is None else _expr(cond, ctx.fresh(False), False)
            parts.add("sys", "safety", _connect(connective, condition, lowered.Stay()), provenance)
        case s.GoToAndStay(expr):
            if connective == "iff":
                ctx = context("safety", "sys")
                ctx.diagnostics.error(
                    IFF_STAY,
                    "'go to ... and stay there' cannot be the requirement of 'if and only if'",
                    ctx.source,
                    req.span,
                    "write 'If <condition> then go to <region> and stay there'",
                )
                return
            sensors = [
                n for n in walk.names(expr) if context("liveness", "sys").table.kind(n.name) == "sensor"
            ]
            if sensors:
                ctx = context("liveness", "sys")
                ctx.diagnostics.error(
                    WRONG_KIND,
                    f"'{sensors[0].name}' is a sensor; 'go to ... and stay there' takes regions and actions",
                    ctx.source,
                    sensors[0].span,
                    "the robot can stay in a region, not in a sensor reading",
                )
                return
            # The goal, and a safety reading the condition and the target now (no next, as LTLMoP):
            # once the robot is in the target while the condition holds, it stays.
            live_ctx = context("liveness", "sys")
            condition = None if cond is None else _expr(cond, live_ctx.fresh(False), False)
            target = _expr(expr, live_ctx.fresh(False), False)
            stay = gr1.Implies(target, lowered.Stay())
            parts.add("sys", "safety", _connect(connective, condition, stay), provenance)
            parts.add("sys", "liveness", _connect(connective, condition, target), provenance)
        case _:
            assert_never(req)


class _ContextFactory(Protocol):
    def __call__(self, mode: Mode, side: Side, *, sensors_next: bool = False) -> _Context: ...


def _side(expr: ir.Expr, word: s.Side, ctx: _Context) -> Side:
    """Return who a requirement binds: fixed by its keyword, else by its first proposition."""
    if word != "auto":
        return word
    for name in walk.names(expr):
        kind = ctx.table.kind(name.name)
        if kind == "sensor":
            return "env"
        if kind is not None and kind != "group":
            return "sys"
    return "sys"


def _check_env_requirement(expr: ir.Expr, ctx: _Context) -> None:
    """An environment requirement constrains sensors only; a robot name there is an error."""
    for name in walk.names(expr):
        if ctx.table.kind(name.name) in ROBOT_KINDS:
            ctx.diagnostics.error(
                MIXED_SAFETY,
                f"'{name.name}' is a robot proposition in a requirement about sensors",
                ctx.source,
                name.span,
                "an environment assumption constrains sensors; put robot propositions in the condition "
                "('If you were in ... then do not <sensor>')",
            )


def _all_of(expr: ir.Expr, names: tuple[s.Declared, ...]) -> lowered.Formula | None:
    """`starts with true` / `false`: every listed proposition true or false; None for other forms."""
    if not isinstance(expr, s.Bool):
        return None
    atoms = [gr1.Var(d.name) for d in names]
    return gr1.conj(atom if expr.value else gr1.Not(atom) for atom in atoms)


def _expr(expr: ir.Expr, ctx: _Context, default_next: bool) -> lowered.Formula:
    """Translate an expression; `ctx.tense` carries the tense of the last phrase seen (mutated)."""
    match expr:
        case s.Name(name):
            next_step = ctx.tense.next_step or default_next
            if ctx.sensors_next:
                next_step = ctx.table.kind(name) == "sensor"
            return _atom(name, next_step, expr.span, ctx)
        case s.Bool(value):
            return gr1.Const(value)
        case s.Phrase(_, tense, negated, arg):
            present = tense == "present" and ctx.mode == "safety"
            ctx.tense.next_step = present
            inner = _expr(
                arg,
                _Context(ctx.mode, ctx.side, ctx.table, ctx.source, ctx.diagnostics, False, ctx.tense),
                present,
            )
            return gr1.Not(inner) if negated else inner
        case s.Edge(edge, name):
            if ctx.mode != "safety":
                ctx.diagnostics.error(
                    EDGE_OUTSIDE_SAFETY,
                    f"'{edge} of' compares two steps and can only be used in a safety",
                    ctx.source,
                    expr.span,
                    "use it in 'Always ...', 'Do ...' or the condition of such a sentence",
                )
                return gr1.FALSE
            if ctx.side == "env" and ctx.table.kind(name.name) in ROBOT_KINDS:
                ctx.diagnostics.error(
                    EDGE_IN_ENV,
                    f"an environment assumption cannot use the next value of robot proposition '{name.name}'",
                    ctx.source,
                    expr.span,
                    "use 'you were ...' (the current step) instead",
                )
                return gr1.FALSE
            x = gr1.Var(name.name)
            if edge == "start":
                return gr1.And((gr1.Not(x), gr1.Next(x)))
            return gr1.And((x, gr1.Not(gr1.Next(x))))
        case s.AddTo():
            return gr1.TRUE  # not a proposition: it tells the runtime where a new region goes
        case s.Not(arg):
            return gr1.Not(_expr(arg, ctx, default_next))
        case s.And(left, right):
            return gr1.conj((_expr(left, ctx, default_next), _expr(right, ctx, default_next)))
        case s.Or(left, right):
            return gr1.disj((_expr(left, ctx, default_next), _expr(right, ctx, default_next)))
        case s.Implies(left, right):
            return gr1.Implies(_expr(left, ctx, default_next), _expr(right, ctx, default_next))
        case s.Iff(left, right):
            return gr1.Iff(_expr(left, ctx, default_next), _expr(right, ctx, default_next))
        case _:
            assert_never(expr)


def _atom(name: str, next_step: bool, span: Span, ctx: _Context) -> lowered.Formula:
    var = gr1.Var(name)
    if not next_step or ctx.mode != "safety":
        return var
    if ctx.side == "env" and ctx.table.kind(name) in ROBOT_KINDS:
        ctx.diagnostics.warning(
            ENV_READS_ROBOT_NOW,
            f"an environment assumption reads robot proposition '{name}' at the current step",
            ctx.source,
            span,
            "write it in the past tense ('you were in', 'you were activating')",
        )
        return var
    return gr1.Next(var)
