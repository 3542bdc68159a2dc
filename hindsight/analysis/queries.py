"""Questions an editor asks of an `Analysis` at an offset: completion, hover, definition, fixes, symbols.

In: an `Analysis` (analysis.document) and offsets into its text. Out: plain frozen values, free of
any protocol: `hindsight lsp` turns them into LSP messages, Studio into JSON. A hover over a sentence
shows what it means (its conjuncts part by part, regions as written) and the GR(1) it became, as
`hindsight explain` lists it; over a name, its declaration.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Literal

from hindsight.analysis.document import Analysis, Declaration, Place, SentencePlace
from hindsight.analysis.templates import templates_for
from hindsight.compiler import gr1
from hindsight.compiler.diagnostics import Diagnostic
from hindsight.compiler.header import CHOICES, HEADER_KEYS
from hindsight.compiler.lowered import show as lowered_show
from hindsight.compiler.names import RESERVED
from hindsight.compiler.pipeline import Compilation, Lowered
from hindsight.compiler.source import Span

_WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_DID_YOU_MEAN = re.compile(r"did you mean '([^']+)'\?")
_FIXABLE = re.compile(r"[A-Za-z0-9_./-]+")  # a fix replaces one word or path, never a phrase
_PART_TITLES = {part: part.replace("_", " ") for part in gr1.PARTS}
_PART_MEANINGS = {
    "env_init": "the environment's start (an assumption)",
    "env_safety": "what the environment keeps true at every step (an assumption)",
    "env_liveness": "what the environment makes true again and again (an assumption)",
    "sys_init": "the robot's start",
    "sys_safety": "what the robot keeps true at every step",
    "sys_liveness": "what the robot makes true again and again (a goal)",
}

CompletionKind = Literal[
    "region", "group", "sensor", "action", "custom", "obstacle", "keyword", "setting", "template"
]


@dataclass(frozen=True, slots=True)
class Completion:
    label: str
    kind: CompletionKind
    detail: str
    snippet: str | None = None  # LSP snippet text for a template; None: insert the label


@dataclass(frozen=True, slots=True)
class Hover:
    markdown: str
    span: Span


@dataclass(frozen=True, slots=True)
class Fix:
    """A diagnostic's hint as an edit: replace the diagnostic's span with `replacement`."""

    title: str
    diagnostic: Diagnostic
    span: Span
    replacement: str


@dataclass(frozen=True, slots=True)
class Symbol:
    name: str
    kind: Literal["header", "setting", "group", "sentence", "region", "obstacle"]
    detail: str
    span: Span
    selection: Span
    children: tuple[Symbol, ...] = ()


# ---------------------------------------------------------------- names


def word_at(text: str, offset: int) -> tuple[str, Span] | None:
    """Return the name the offset is in or just after, with its span."""
    for found in _WORD.finditer(text, max(0, offset - 200), min(len(text), offset + 200)):
        if found.start() <= offset <= found.end():
            return found.group(), Span(found.start(), found.end())
    return None


def completion_names(analysis: Analysis) -> dict[str, list[str]]:
    """Return the names to complete by kind (Studio's editor offers exactly these)."""
    return {
        "regions": analysis.of_kind("region"),
        "groups": analysis.of_kind("group"),
        "sensors": analysis.of_kind("sensor"),
        "actions": analysis.of_kind("action", "custom"),
    }


def keywords() -> list[str]:
    """Return the words of the language, sorted."""
    return sorted(RESERVED)


def _in_header(analysis: Analysis, offset: int) -> bool:
    return analysis.header is not None and offset <= analysis.header.end


def _line_prefix(text: str, offset: int) -> str:
    return text[text.rfind("\n", 0, offset) + 1 : offset]


def completions(analysis: Analysis, offset: int) -> list[Completion]:
    """Return what may be written at the offset: names, and sentence templates at a sentence's start.

    Every name is offered; those of the kinds the word before asks for come first ("do" an action or
    custom, "sensing" a sensor, "visit" or "in" a region or group)."""
    if analysis.kind == "map":
        return []
    text = analysis.source.text
    prefix = _line_prefix(text, offset)
    if analysis.kind == "spec" and _in_header(analysis, offset):
        return _header_completions(prefix)
    items = [Completion(d.name, d.kind, d.detail) for d in analysis.declarations if d.kind != "obstacle"]
    if analysis.kind == "scenario":
        return items
    expected = _expected_kinds(prefix)
    items.sort(key=lambda item: item.kind not in expected)  # stable: the kinds the words before ask first
    if re.fullmatch(r"\s*[A-Za-z_]*", prefix):  # the first word of a sentence: its forms too
        for template in templates_for(_dialect(analysis)):
            items.append(Completion(template.label, "template", "sentence", template.snippet))
    items.extend(Completion(word, "keyword", "word of the language") for word in keywords())
    return items


# the last word before the name being written, and the kinds of name that usually follow it
_FOLLOWS: tuple[tuple[frozenset[str], frozenset[str]], ...] = (
    (frozenset({"do", "activate", "activating", "activated"}), frozenset({"action", "custom"})),
    (frozenset({"sense", "sensing", "sensed", "of"}), frozenset({"sensor"})),
    (
        frozenset({"in", "visit", "visited", "to", "reach", "reached", "patrol", "all", "any", "is", "are"}),
        frozenset({"region", "group"}),
    ),
)


def _expected_kinds(prefix: str) -> frozenset[str]:
    """Return the kinds of name the words before the offset ask for ('do' an action, ...)."""
    words = re.findall(r"[A-Za-z_]\w*", prefix)
    if words and re.search(r"[A-Za-z_0-9]$", prefix):
        words = words[:-1]  # the word being written
    last = words[-1].lower() if words else ""
    if last == "not" and len(words) > 1:
        last = words[-2].lower()  # "do not X", "sense not X"
    return next((kinds for before, kinds in _FOLLOWS if last in before), frozenset())


def _header_completions(prefix: str) -> list[Completion]:
    setting = re.match(r"\s*(\w+)\s*:", prefix)
    if setting is None:
        return [Completion(key, "setting", "header setting") for key in HEADER_KEYS]
    return [Completion(value, "setting", setting.group(1)) for value in CHOICES.get(setting.group(1), ())]


def _dialect(analysis: Analysis) -> str:
    header = analysis.source.text[: analysis.header.end] if analysis.header is not None else ""
    found = re.search(r"^dialect[ \t]*:[ \t]*(\w+)", header, re.MULTILINE)
    return found.group(1) if found is not None else "memory"


# ---------------------------------------------------------------- hover and definition


def definition(analysis: Analysis, offset: int) -> Place | None:
    """Return where the name at the offset is declared: a region's polygon in its map, a group's line."""
    declaration = _declaration_at(analysis, offset)
    return declaration.place if declaration is not None else None


def _declaration_at(analysis: Analysis, offset: int) -> Declaration | None:
    found = word_at(analysis.source.text, offset)
    if found is None or (analysis.kind == "spec" and _in_header(analysis, offset) and found[0] == "map"):
        return None
    return analysis.declared(found[0])


# what each header setting does (docs/language.md, "Header settings")
SETTINGS = {
    "map": "the map file (`*.map.yaml`, relative to the spec); its region names become robot outputs",
    "sensors": "the environment's inputs",
    "actions": "robot outputs that drive actuators",
    "customs": "robot outputs with no actuator: memory the mission sets, resets or toggles",
    "dialect": "`memory`: an unconditional 'visit X' means at least once (thesis chapter 5); "
    "`classic`: 'visit X' is the patrol []<> X, as LTLMoP reads it",
    "initial": "`robotics`: every state env init and sys init allow must be winning (LTLMoP's); "
    "`standard`: for every env init there is a winning sys init",
    "encoding": "regions as the bits bit0..bitK-1 (`binary`, LTLMoP's) or one variable each (`one-hot`)",
    "exploration": "the goal order after a re-synthesis (thesis Algorithm 3)",
    "kinds": "`lenient`: a phrase of the wrong kind is a warning, not an error (for imported LTLMoP specs)",
    "fastslow": "`true`: actions take effect before the motion (LTLMoP's fast-slow synthesis)",
}


def hover(analysis: Analysis, offset: int) -> Hover | None:
    """Return what the offset points at: a name's declaration, a header setting, or a sentence's meaning."""
    found = word_at(analysis.source.text, offset)
    declaration = _declaration_at(analysis, offset)
    if found is not None and declaration is not None:
        return Hover(f"**{declaration.name}**: {declaration.detail}", found[1])
    if found is not None and analysis.kind == "spec" and _in_header(analysis, offset):
        return _setting_hover(analysis.source.text, found[1])
    sentence = sentence_at(analysis, offset)
    if sentence is None:
        return None
    lines = [f"**{sentence.text}**"]
    if analysis.compilation is None or sentence.index is None:
        lines.append("")
        lines.append("(the mission does not compile yet: its GR(1) is shown once it does)")
    else:
        lines.extend(sentence_lines(analysis.compilation, sentence.index))
    return Hover("\n".join(lines), sentence.span)


def _setting_hover(text: str, word: Span) -> Hover | None:
    """A header line's setting, hovered on its key or its value."""
    line_start = text.rfind("\n", 0, word.start) + 1
    setting = re.match(r"([A-Za-z_]\w*)[ \t]*:", text[line_start:])
    if setting is None or setting.group(1) not in SETTINGS:
        return None
    key = setting.group(1)
    choices = CHOICES.get(key, ())
    values = f" (one of {', '.join(choices)}; the first is the default)" if choices else ""
    return Hover(f"**{key}**: {SETTINGS[key]}{values}", word)


def sentence_at(analysis: Analysis, offset: int) -> SentencePlace | None:
    """Return the sentence the offset is in."""
    return next((p for p in analysis.sentences if p.span.start <= offset <= p.span.end), None)


def sentence_lines(compilation: Compilation, index: int) -> list[str]:
    """Return a sentence's hover below its text: what it means, part by part, then the GR(1) it became.

    The meaning is the sentence's conjuncts before regions are encoded (a region is a proposition
    there, as written), each part said in words, with the compiler's notes (memories, groups); the
    GR(1) is the encoded spec the solver reads, as `hindsight explain` lists it, when it differs.
    """
    lowered = next((stage.spec for stage in compilation.stages if isinstance(stage, Lowered)), None)
    encoded = gr1_lines(compilation.spec, index)
    if lowered is None:
        return encoded
    meaning: list[str] = []
    plain: list[str] = []
    for part in gr1.PARTS:
        conjuncts = [c for c in lowered.part(part) if c.provenance.sentence == index]
        if not conjuncts:
            continue
        meaning.extend(["", f"*{_PART_TITLES[part]}*: {_PART_MEANINGS[part]}", "```"])
        for conjunct in conjuncts:
            shown = lowered_show(conjunct.formula)
            meaning.append(shown + _note(conjunct.provenance))
        meaning.append("```")
        plain.append(f"{_PART_TITLES[part]}:")
        plain.extend(f"    {lowered_show(c.formula)}" for c in conjuncts)
    if not meaning:
        return encoded
    if plain == [line for line in encoded if line]:
        return meaning  # no region to encode: the GR(1) is the meaning as written
    return (
        [*meaning, "", "The GR(1) it became, regions encoded (as `hindsight explain` lists it):", "```"]
        + [line for line in encoded if line]
        + ["```"]
    )


def _note(provenance: gr1.Provenance) -> str:
    """Return the compiler's note on a conjunct as a comment ('' for a plain sentence conjunct)."""
    note = " ".join(provenance.note.split())
    origin = "" if provenance.origin == "sentence" else f"{provenance.origin}: "
    return f"    # {origin}{note}" if note or origin else ""


def gr1_lines(spec: gr1.Spec, index: int) -> list[str]:
    """Return the GR(1) conjuncts one sentence became, by part (as `hindsight explain` lists them)."""
    lines: list[str] = []
    for part in gr1.PARTS:
        formulas = [gr1.show(c.formula) for c in spec.part(part) if c.provenance.sentence == index]
        if formulas:
            lines.append("")
            lines.append(f"{_PART_TITLES[part]}:")
            lines.extend(f"    {formula}" for formula in formulas)
    if not lines:
        lines = ["", "(no GR(1) of its own: it defines names other sentences use)"]
    return lines


# ---------------------------------------------------------------- fixes


def fixes(analysis: Analysis, start: int, end: int) -> list[Fix]:
    """Return the edits the hints of the diagnostics touching [start, end] name ("did you mean X?")."""
    text = analysis.source.text
    found: list[Fix] = []
    for diagnostic in analysis.diagnostics:
        span, source = diagnostic.span, diagnostic.source
        if span is None or source is None or source.path != analysis.source.path or not diagnostic.hint:
            continue
        if span.start > end or span.end < start:
            continue
        hint = _DID_YOU_MEAN.match(diagnostic.hint)
        written = text[span.start : span.end]
        if hint is None or not _FIXABLE.fullmatch(written) or written == hint.group(1):
            continue
        replacement = hint.group(1)
        found.append(Fix(f"Change '{written}' to '{replacement}'", diagnostic, span, replacement))
    return found


# ---------------------------------------------------------------- symbols


def symbols(analysis: Analysis) -> list[Symbol]:
    """Return the outline: a spec's header (its settings), groups and sentences; a map's regions."""
    if analysis.kind == "map":
        return [_place_symbol(d) for d in analysis.declarations if d.place is not None]
    if analysis.kind != "spec":
        return []
    found: list[Symbol] = []
    if analysis.header is not None:
        found.append(_header_symbol(analysis, analysis.header))
    groups = {d.place.span.start: d for d in analysis.declarations if d.kind == "group" and d.place}
    for number, sentence in enumerate(analysis.sentences, 1):
        group = next((g for at, g in groups.items() if sentence.span.start <= at < sentence.span.end), None)
        if group is not None and group.place is not None:
            found.append(Symbol(group.name, "group", group.detail, sentence.span, group.place.span))
            continue
        found.append(Symbol(f"s{number}: {sentence.text}", "sentence", "", sentence.span, sentence.span))
    return found


def _place_symbol(declaration: Declaration) -> Symbol:
    assert declaration.place is not None
    kind: Literal["region", "obstacle"] = "obstacle" if declaration.kind == "obstacle" else "region"
    span = declaration.place.span
    return Symbol(declaration.name, kind, declaration.detail, span, span)


def _header_symbol(analysis: Analysis, header: Span) -> Symbol:
    text = analysis.source.text
    settings = []
    for found in re.finditer(r"^([A-Za-z_]\w*)[ \t]*:[ \t]*(.*)$", text[: header.end], re.MULTILINE):
        span = Span(found.start(), found.end())
        key = Span(found.start(1), found.end(1))
        settings.append(Symbol(found.group(1), "setting", found.group(2).strip(), span, key))
    start = settings[0].span.start if settings else header.start
    whole = Span(start, max(start, header.end))
    return Symbol("header", "header", "", whole, Span(start, start), tuple(settings))
